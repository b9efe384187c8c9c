#!/usr/bin/env bash
# Installs the Debian packages lcsn builds and tests with, then configures and builds.
# Idempotent: when every package is present it skips apt entirely and only rebuilds.
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(
  cmake ninja-build g++ pkg-config python3
  libglm-dev nlohmann-json3-dev libcli11-dev libgtest-dev
  libopenimageio-dev openimageio-tools libopencv-dev
  glslang-tools spirv-cross
  libegl-dev libgl-dev libgles-dev libegl1-mesa-dev libgl1-mesa-dri
  libglfw3-dev xvfb xauth
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "setup: all ${#PACKAGES[@]} packages present"
fi

cmake --preset release >/dev/null
cmake --build --preset release
