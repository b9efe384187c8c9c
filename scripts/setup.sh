#!/usr/bin/env bash
# Installs the Debian packages lcsn builds and tests with, then configures and builds.
# Idempotent: when every package is present it skips apt entirely and only rebuilds.
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(
  cmake ninja-build g++ pkg-config python3 python3-venv
  libglm-dev nlohmann-json3-dev libcli11-dev libgtest-dev
  libopenimageio-dev openimageio-tools libopencv-dev
  glslang-tools spirv-cross
  libegl-dev libgl-dev libgles-dev libegl1-mesa-dev libgl1-mesa-dri
  libglfw3-dev xvfb xauth
  libcpp-httplib-dev                 # lcsn serve (the web editor's local server)
  nodejs chromium godot3             # web editor build and tests, Godot 4 (web export) and Godot 3 tests
  fonts-dejavu-core
  gimp-data                          # by-example development set: the patterns (tests/common/devset.hpp)
  clang libclang-rt-14-dev           # scripts/fuzz.sh: libFuzzer and the sanitizer runtimes (ctest label fuzz;
                                     # only recommended by clang, and setup installs no recommends)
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

# npm packages of the web editor and the Godot 4 test, from their lockfiles. Re-installed only when
# the lockfile changed (a stamp beside node_modules), so a second run costs nothing.
for dir in integrations/web tests/integrations/godot4; do
  [ -f "$dir/package-lock.json" ] || continue
  stamp="$dir/node_modules/.lcsn-lock.sha256"
  want="$(sha256sum "$dir/package-lock.json" | cut -d' ' -f1)"
  if [ ! -f "$stamp" ] || [ "$(cat "$stamp")" != "$want" ]; then
    echo "setup: npm ci in $dir"
    (cd "$dir" && npm ci --no-audit --no-fund --loglevel=error)
    echo "$want" > "$stamp"
  fi
done

# Python tools of the Godot file checks (gdtoolkit, godot-parser; pinned in the requirements file),
# in a virtual environment under build/ (Debian 12's pip refuses the system Python). Re-installed
# only when the requirements changed.
req=tests/integrations/godot/requirements.txt
venv=build/pyvenv
want="$(sha256sum "$req" | cut -d' ' -f1)"
if [ ! -x "$venv/bin/python" ] || [ "$(cat "$venv/.lcsn-req.sha256" 2>/dev/null)" != "$want" ]; then
  echo "setup: Python tools into $venv"
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet --disable-pip-version-check -r "$req"
  echo "$want" > "$venv/.lcsn-req.sha256"
fi

cmake --preset release >/dev/null
cmake --build --preset release
# The web editor's static files, so that `lcsn serve` works right after setup.
cmake --build --preset release --target lcsn_web >/dev/null
