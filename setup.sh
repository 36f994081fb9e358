#!/usr/bin/env bash
# The two set-up commands of the README:
#   ./setup.sh demo   install what is missing, build, run the main job on the bundled default clip
#   ./setup.sh test   install what is missing, build, run the whole test suite
# Both are idempotent: a second run does no apt work and rebuilds nothing unchanged.
set -euo pipefail
cd "$(dirname "$0")"

PACKAGES=(build-essential cmake pkg-config git ffmpeg zlib1g-dev
  libtorch-dev libopenblas0-pthread libeigen3-dev libopencv-dev libassimp-dev
  libimgui-dev libglfw3-dev libosmesa6-dev libegl-dev libgl-dev libstb-dev
  nlohmann-json3-dev libcli11-dev libspdlog-dev libnanoflann-dev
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
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

build() {
  if [ ! -f build/Makefile ]; then
    cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
  fi
  cmake --build build --parallel "$(nproc)"
}

case "${1:-}" in
  demo)
    install_missing
    build
    ./build/lfg4d synth --seed 1 --frames 30 --out out/demo/clip
    exec ./build/lfg4d fuse --pred out/demo/clip/gt.npz --clip out/demo/clip/clip.mp4 --out out/demo
    ;;
  test)
    install_missing
    build
    cd build
    exec ctest --output-on-failure --parallel "$(nproc)" --timeout 900
    ;;
  *)
    echo "usage: ./setup.sh demo | test" >&2
    exit 2
    ;;
esac
