#!/usr/bin/env bash
# Every relative Markdown link in README.md, docs/*.md and assets/README.md must point at a file or
# folder that exists, relative to the file that holds it, and a link with #anchor at a heading of its
# target (GitHub's heading slugs). Links inside code fences and http(s) links are not checked.
# Usage: tools/check-doc-links.sh [REPO_ROOT]; exit status 1 names every broken link.
set -uo pipefail
cd "${1:-$(dirname "$0")/..}"
slug() { tr 'A-Z' 'a-z' | sed -e 's/[^a-z0-9 _-]//g' -e 's/ /-/g'; }
outside_fences() { awk '/^[[:space:]]*```/ { fence = !fence; next } !fence' "$1"; }
broken=0
for f in README.md docs/*.md assets/README.md; do
  [ -f "$f" ] || continue
  dir=$(dirname "$f")
  while read -r link; do
    case "$link" in http://* | https://* | mailto:*) continue ;; esac
    target=${link%%#*}
    anchor=""
    [[ "$link" == *"#"* ]] && anchor=${link#*#}
    if [ -z "$target" ]; then path=$f; else path=$dir/$target; fi
    if [ ! -e "$path" ]; then
      echo "$f: broken link: $link"; broken=1; continue
    fi
    if [ -n "$anchor" ] && ! outside_fences "$path" | grep -E '^#+ ' | sed -E 's/^#+ //' | slug | grep -qxF -- "$anchor"; then
      echo "$f: no heading for anchor: $link"; broken=1
    fi
  done < <(outside_fences "$f" | grep -o '](\([^)]*\))' | sed -e 's/^](//' -e 's/)$//')
done
[ "$broken" -eq 0 ] && echo "check-doc-links: every relative link resolves"
exit "$broken"
