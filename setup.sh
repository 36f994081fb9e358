#!/usr/bin/env bash
# The two set-up commands of the README:
#   ./setup.sh demo   install what is missing, build, run the main job on the bundled default clip
#   ./setup.sh test   install what is missing, build, run the whole test suite (the readers' and the
#                     fusion tests also under ASan + UBSan)
# Both are idempotent: a second run does no apt work and rebuilds nothing unchanged.
set -euo pipefail
cd "$(dirname "$0")"

PACKAGES=(build-essential cmake pkg-config git ffmpeg zlib1g-dev libpng-dev libwebp-dev
  libtorch-dev libgloo-dev libopenblas0-pthread libeigen3-dev libopencv-dev libassimp-dev
  libimgui-dev libglfw3-dev libosmesa6-dev libegl-dev libgl-dev libgl1-mesa-dri libstb-dev
  nlohmann-json3-dev libcli11-dev libspdlog-dev libnanoflann-dev libceres-dev libgoogle-glog-dev
  libgtest-dev libgmock-dev libbenchmark-dev xvfb xauth python3-numpy)

install_missing() {
  local missing=()
  for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "setup: installing ${missing[*]}"
  local sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}"
}

build() {
  if [ ! -f build/Makefile ]; then
    cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
  fi
  cmake --build build --parallel "$(nproc)"
}

# The readers' tests (npz, predictions, scenes, PLY, .splat, training configs: where hostile input
# arrives first) and the fusion library's tests once more under AddressSanitizer +
# UndefinedBehaviorSanitizer. Only that code is built with the sanitizers, in minutes; the whole suite
# under them is the longer command of docs/sanitizers-and-fuzzing.md. The one fusion test that
# runs the lfg4d binary, which this build does not make, is left out rather than skipped.
sanitized_tests() {
  if [ ! -f build-asan/Makefile ]; then
    cmake -S . -B build-asan -DLFG_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo
  fi
  cmake --build build-asan --parallel "$(nproc)" --target test_parsers test_fusion_sanitized
  export ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  build-asan/fuzz/test_parsers --gtest_brief=1
  build-asan/fuzz/test_fusion_sanitized --gtest_brief=1 \
    --gtest_filter=-FusionBadInput.PredictionOfAnotherVersionIsRefusedByTheCommandLine
}

case "${1:-}" in
  demo)
    install_missing
    build
    # The main job on the bundled default: a synthetic clip at the bundled model's input size, run
    # through the model (predict, fuse, export), then figures, a render and the scores against the
    # clip's exact ground truth, per window and over the whole clip.
    demo=out/demo
    ./build/lfg4d synth --seed 7 --frames 24 --hz 10 --frame-size 224x126 --out "$demo/clip"
    ./build/lfg4d run "$demo/clip/clip.mp4" --hz 10 --out "$demo/run"
    ./build/lfg4d figure --pred "$demo/run/prediction.npz" --ref "$demo/clip/gt.npz" --out "$demo/figure.png"
    ./build/lfg4d render --scene "$demo/run" --camera orbit:30,25,1.5x --image-size 1280x720 --out "$demo/orbit.png"
    ./build/lfg4d eval --pred "$demo/run/prediction.npz" --gt "$demo/clip/gt.npz"
    ./build/lfg4d eval --scene "$demo/run" --gt "$demo/clip/gt.npz"   # the whole clip's trajectory and cloud
    echo "demo: results in $demo/ (run/ holds the scene, splats and exports)"
    ;;
  test)
    install_missing
    build
    (cd build && ctest --output-on-failure --parallel "$(nproc)" --timeout 900)
    sanitized_tests
    ;;
  *)
    echo "usage: ./setup.sh demo | test" >&2
    exit 2
    ;;
esac
