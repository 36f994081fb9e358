#!/usr/bin/env bash
# The GPU check in one go (docs/gpus-and-distributed.md, "tools/gpu-check.sh"). On a GPU
# machine with CUDA, CMake, ninja and a PyTorch 2.x wheel but no Debian -dev packages and no network:
# builds lfg4d against the wheel's LibTorch, runs the parity fixtures on CUDA, `bench model --full
# --device cuda`, a short training run and the two-rank distributed test, and prints one table.
#
#   tools/gpu-check.sh --debs DIR            the GPU run; DIR holds the .deb files made by --pack
#   tools/gpu-check.sh --pack DIR            on Debian 12 with apt: download those .deb files into DIR
#   tools/gpu-check.sh --cpu --build DIR     the same checks on the CPU with an existing build (tested in CI)
#   --dry-run                                print what would run, run nothing (with any of the above)
#   --shared DIR                             the fixtures' shared/ folder (default: ../shared, else ./shared)
#   --out DIR                                logs and outputs (default: build-gpu-check/)
#
# How the libraries get there: --pack lists the Debian packages of the project's libraries (setup.sh's
# -dev packages, less LibTorch, compilers and tools) with everything they depend on, less the
# packages every Debian/Ubuntu system has (priority required/important), and downloads them with
# apt-get download. On the GPU machine each file is unpacked with `dpkg-deb -x` into a prefix (no root,
# no dpkg database), and CMake, pkg-config and the loader are pointed there. The unpacked libraries
# need a glibc at least as new as the packing machine's (Debian 12: 2.36); the script checks.
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"

mode=gpu dry=0 debs="" build="" out="" shared="" pack_dir=""
while [ $# -gt 0 ]; do
  case "$1" in
    --cpu) mode=cpu ;;
    --dry-run) dry=1 ;;
    --debs) debs="$2"; shift ;;
    --build) build="$2"; shift ;;
    --out) out="$2"; shift ;;
    --shared) shared="$2"; shift ;;
    --pack) mode=pack; pack_dir="$2"; shift ;;
    -h|--help) sed -n '2,21p' "$0"; exit 0 ;;
    *) echo "gpu-check: unknown argument '$1' (--help lists them)" >&2; exit 2 ;;
  esac
  shift
done

say() { echo "gpu-check: $*" >&2; }
die() { echo "gpu-check: error: $*" >&2; exit 1; }
# Runs a command, or with --dry-run prints it.
run() {
  if [ "$dry" = 1 ]; then printf '+'; printf ' %q' "$@"; printf '\n'; else "$@"; fi
}

# ---------------------------------------------------------------------------------------------
# --pack: the .deb files of the libraries, on a Debian 12 machine that reaches its package mirror.
pack_packages() {
  # setup.sh's list, less what the GPU machine has or must not take from Debian: LibTorch (the wheel's),
  # compilers and build tools, the test-only display and Python. libgloo-dev stays: the wheel has no
  # Gloo headers, and c10d's headers take only type names from them (Gloo's code is the wheel's own).
  sed -n '/^PACKAGES=(/,/)/p' "$ROOT/setup.sh" | tr -d '()' | sed 's/PACKAGES=//' | tr ' ' '\n' | grep -v '^$' |
    grep -Ev '^(build-essential|cmake|pkg-config|git|ffmpeg|libtorch-dev|libopenblas0-pthread|xvfb|xauth|python3-numpy)$'
}
pack() {
  local roots closure
  roots=$(pack_packages | tr '\n' ' ')
  # Everything they need at build and run time, as apt resolves it on this machine.
  # apt lists every provider of a virtual package (three OpenBLAS builds for libblas.so.3): keep the
  # ones installed here, where the project builds and passes its tests.
  closure=$(comm -12 <(apt-cache depends --recurse --no-recommends --no-suggests --no-conflicts --no-breaks \
    --no-replaces --no-enhances $roots | grep -E '^[a-z0-9]' | sort -u) \
    <(dpkg-query -W -f='${db:Status-Abbrev} ${Package}\n' | awk '$1 == "ii" {print $2}' | sort -u))
  # One look-up for all of them: name, priority and size of each; the base system (priority
  # required/important), the toolchain, interpreters and documentation are the GPU machine's own.
  local table keep=() skipped bytes
  table=$(apt-cache show --no-all-versions $closure 2>/dev/null | awk '
    /^Package: /  { name = $2 }
    /^Priority: / { prio = $2 }
    /^Size: /     { size = $2 }
    /^$/          { if (name != "") print name, prio, size; name = ""; prio = ""; size = 0 }
    END           { if (name != "") print name, prio, size }')
  local base='^(gcc|g[+][+]|cpp|binutils|libc6-dev|libc-dev-bin|linux-libc-dev|libstdc[+][+]-[0-9]+-dev|libgcc-[0-9]+-dev|python3|perl|cmake|pkgconf|pkg-config|dpkg|debconf|tzdata)|-doc$'
  mapfile -t keep < <(echo "$table" | awk -v base="$base" '$2 != "required" && $2 != "important" && $1 !~ base {print $1}')
  bytes=$(echo "$table" | awk -v base="$base" '$2 != "required" && $2 != "important" && $1 !~ base {s += $3} END {print s + 0}')
  skipped=$(( $(echo "$table" | wc -l) - ${#keep[@]} ))
  say "${#keep[@]} packages to carry ($((bytes / 1048576)) MiB of .deb files), $skipped left to the GPU machine"
  run mkdir -p "$pack_dir"
  if [ "$dry" = 1 ]; then printf '%s\n' "${keep[@]}"; return; fi
  (cd "$pack_dir" && apt-get download "${keep[@]}")
  ldd --version | head -1 | awk '{print $NF}' > "$pack_dir/GLIBC_VERSION"
  say "wrote $pack_dir (glibc $(cat "$pack_dir/GLIBC_VERSION") needed on the GPU machine)"
}

if [ "$mode" = pack ]; then
  [ -n "$pack_dir" ] || die "--pack needs a folder"
  pack
  exit 0
fi

# ---------------------------------------------------------------------------------------------
# The checks. Each row of the table: check, device, result, figure.
out="${out:-$ROOT/build-gpu-check}"
if [ -z "$shared" ]; then
  if [ -d "$ROOT/../shared/fixtures" ]; then shared="$ROOT/../shared"; else shared="$ROOT/shared"; fi
fi
device=cuda
[ "$mode" = cpu ] && device=cpu
run mkdir -p "$out"
rows=()
failed=0
row() { rows+=("$1|$2|$3|$4"); [ "$3" = ok ] || [ "$3" = dry-run ] || failed=1; }

# Runs "$@" with output in $out/NAME.log; sets $status (ok / FAILED) and $seconds.
check() {
  local name="$1"
  shift
  local log="$out/$name.log" start
  start=$(date +%s.%N)
  if [ "$dry" = 1 ]; then run "$@"; status=dry-run; seconds=0; return; fi
  if "$@" > "$log" 2>&1; then status=ok; else status=FAILED; say "$name failed: see $log"; fi
  seconds=$(echo "$(date +%s.%N) $start" | awk '{printf "%.1f", $1 - $2}')
}

if [ "$mode" = gpu ]; then
  py="${PYTHON:-python3}"
  if [ "$dry" = 1 ]; then
    torch_prefix="TORCH_PREFIX" torch_version="2.x" torch_cuda="12.x" nccl_include=""
  else
    command -v nvidia-smi > /dev/null || die "no nvidia-smi: this is not a GPU machine (use --cpu)"
    command -v cmake > /dev/null && command -v ninja > /dev/null || die "needs cmake and ninja"
    info=$("$py" -c '
import os, torch
nccl = ""
try:
    import nvidia.nccl
    nccl = os.path.join(list(nvidia.nccl.__path__)[0], "include")
except Exception:
    pass
print(torch.__version__, torch.version.cuda or "none", int(torch._C._GLIBCXX_USE_CXX11_ABI),
      int(torch.cuda.is_available()), torch.utils.cmake_prefix_path, nccl or "-")') ||
      die "$py cannot import torch (set PYTHON to the interpreter that has the wheel)"
    read -r torch_version torch_cuda abi gpu torch_prefix nccl_include <<< "$info"
    [ "$nccl_include" = - ] && nccl_include=""
    [ "$torch_cuda" != none ] || die "torch $torch_version is a CPU wheel"
    [ "$gpu" = 1 ] || die "torch $torch_version sees no GPU"
    [ "$abi" = 1 ] || die "torch $torch_version uses the pre-C++11 string ABI, which Debian's libraries cannot link with"
  fi
  build="${build:-$ROOT/build-gpu}"
  prefix="$build/prefix"
  cmake_args=(-S "$ROOT" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DLFG_TORCH=official
              "-DLFG_SHARED_DIR=$shared")
  prefix_path="$torch_prefix"
  if [ -n "$debs" ]; then
    if [ "$dry" = 0 ]; then
      [ -d "$debs" ] || die "--debs $debs: no such folder"
      need=$(cat "$debs/GLIBC_VERSION" 2>/dev/null || echo 0)
      have=$(ldd --version | head -1 | awk '{print $NF}')
      [ "$(printf '%s\n%s\n' "$need" "$have" | sort -V | head -1)" = "$need" ] ||
        die "the .deb files need glibc $need, this machine has $have"
    fi
    run mkdir -p "$prefix"
    for deb in "$debs"/*.deb; do run dpkg-deb -x "$deb" "$prefix"; done
    lib="$prefix/usr/lib/x86_64-linux-gnu"
    # BLAS and LAPACK are reached through /etc/alternatives links that only dpkg's scripts make.
    for so in libblas.so.3 liblapack.so.3; do
      for impl in "$lib/openblas-pthread/$so" "$lib/blas/$so" "$lib/lapack/$so"; do
        if [ -e "$impl" ] || [ "$dry" = 1 ]; then run ln -sf "$impl" "$lib/$so"; break; fi
      done
    done
    prefix_path="$torch_prefix;$prefix/usr"
    export PKG_CONFIG_SYSROOT_DIR="$prefix" PKG_CONFIG_LIBDIR="$lib/pkgconfig:$prefix/usr/share/pkgconfig"
    export LD_LIBRARY_PATH="$lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
    cmake_args+=("-DCMAKE_EXE_LINKER_FLAGS=-Wl,-rpath-link,$lib" "-DCMAKE_SHARED_LINKER_FLAGS=-Wl,-rpath-link,$lib")
  fi
  cmake_args+=("-DCMAKE_PREFIX_PATH=$prefix_path")
  [ -n "$nccl_include" ] && cmake_args+=("-DNCCL_INCLUDE_DIR=$nccl_include")
  check configure cmake "${cmake_args[@]}"
  configure_status=$status
  [ "$status" = FAILED ] || check build cmake --build "$build" --target lfg4d test_model test_train train_worker
  row build "-" "$status" "LibTorch $torch_version, CUDA $torch_cuda, ${seconds} s (configure: $configure_status)"
  [ "$status" = FAILED ] && failed=1
else
  [ -n "$build" ] || die "--cpu needs --build DIR (a configured and built build folder)"
  [ -x "$build/lfg4d" ] || [ "$dry" = 1 ] || die "$build/lfg4d: not built"
fi

lfg4d="$build/lfg4d"
if [ "$failed" = 0 ]; then
  check doctor "$lfg4d" doctor
  row doctor "$device" "$status" "$(grep -h '^CUDA:' "$out/doctor.log" 2>/dev/null | sed 's/  */ /g' || true)"

  check parity env "LFG_TEST_DEVICE=$device" "LFG_SHARED_DIR=$shared" "$build/tests/test_model" '--gtest_filter=ModelParity.*'
  worst=$(grep -ho 'ratio [0-9.e+-]*' "$out/parity.log" 2>/dev/null | awk '{if ($2 > m) m = $2} END {if (NR) printf "%.2e", m}' || true)
  row "parity fixtures" "$device" "$status" "worst max|err|/max|ref| ${worst:-?} (bound: 1e-5 cpu, 1e-4 cuda)"

  if [ "$device" = cuda ]; then
    bench=(bench model --full --device cuda) bench_label="bench model --full (small + full pi3)"
  else
    bench=(bench model --device cpu --repeats 1 --size 224x126) bench_label="bench model (small, 224x126)"
  fi
  check bench "$lfg4d" "${bench[@]}"
  figure=$(grep -h 's per window' "$out/bench.log" 2>/dev/null | sed 's/^ *//; s/,.*//' | paste -sd ';' - || true)
  row "$bench_label" "$device" "$status" "${figure:-?}"

  steps=50
  [ "$device" = cpu ] && steps=2
  check train "$lfg4d" train --config "$ROOT/recon/train/configs/lfg-small.json" --out "$out/train/w.safetensors" \
    --stop-after "$steps" --device "$device" -q
  last=$(tail -1 "$out/train/w.safetensors.train/losses.csv" 2>/dev/null | cut -d, -f1-6 || true)
  row "train $steps steps (lfg-small)" "$device" "$status" "${seconds} s in all; last losses.csv row: ${last:-?}"

  check distributed env "LFG_SHARED_DIR=$shared" "$build/tests/test_train" '--gtest_filter=TrainDistributed*'
  row "distributed, 2 ranks (Gloo)" cpu "$status" "$(grep -h 'max|dw|' "$out/distributed.log" 2>/dev/null | head -1 || true)"
fi

printf '\n%-38s %-6s %-8s %s\n' check device result figure
for r in "${rows[@]}"; do
  IFS='|' read -r name dev result figure <<< "$r"
  printf '%-38s %-6s %-8s %s\n' "$name" "$dev" "$result" "$figure"
done
exit "$failed"
