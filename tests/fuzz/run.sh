#!/bin/sh
# Runs one libFuzzer target for a given time: tests/fuzz/run.sh TARGET SECONDS [BUILD_DIR]
# TARGET is npz, npy, prediction, scene, ply, splat, safetensors, train_config, trajectory or manifest; BUILD_DIR
# (default build-fuzz) was configured with -DLFG_FUZZ=ON and clang (docs/sanitizers-and-fuzzing.md).
# Seeds come from make_fuzz_seeds of the normal build (SEEDS_TOOL, default build/fuzz/make_fuzz_seeds:
# the project's writers) into BUILD_DIR/fuzz/seeds/TARGET; new inputs collect in
# BUILD_DIR/fuzz/corpus/TARGET and crashes in BUILD_DIR/fuzz/crashes/TARGET.
# Each input may use at most 2 GB of memory (-rss_limit_mb) and 10 s (-timeout): more is reported.
set -eu
[ $# -ge 2 ] || { echo "usage: $0 TARGET SECONDS [BUILD_DIR]" >&2; exit 2; }
target=$1 seconds=$2
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${3:-$root/build-fuzz}
fuzz=$build/fuzz
[ -x "$fuzz/fuzz_$target" ] || { echo "$fuzz/fuzz_$target not built: cmake --build $build --target fuzz_all" >&2; exit 2; }
seeds_tool=${SEEDS_TOOL:-$root/build/fuzz/make_fuzz_seeds}
if [ ! -d "$fuzz/seeds/$target" ]; then
  [ -x "$seeds_tool" ] || { echo "$seeds_tool not built: cmake --build build --target make_fuzz_seeds" >&2; exit 2; }
  # Written aside and moved into place, so targets started together do not write one folder at once.
  tmp=$(mktemp -d "$fuzz/seeds.XXXXXX")
  "$seeds_tool" "$tmp" >/dev/null
  cp "$root"/recon/train/configs/*.json "$tmp/train_config/"
  mv -T "$tmp" "$fuzz/seeds" 2>/dev/null || rm -rf "$tmp"  # another run moved its seeds in first
fi
mkdir -p "$fuzz/corpus/$target" "$fuzz/crashes/$target"
# UBSan stops at its first report, ASan reports leaks; either makes libFuzzer save the input.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
exec "$fuzz/fuzz_$target" -max_total_time="$seconds" -rss_limit_mb=2048 -malloc_limit_mb=2048 -timeout=10 \
  -print_final_stats=1 -artifact_prefix="$fuzz/crashes/$target/" "$fuzz/corpus/$target" "$fuzz/seeds/$target"
