#!/usr/bin/env bash
# Sets up (scripts/setup.sh) and runs every test. Used by .ci/run.
#   1. the whole release suite under a fresh, empty HOME (no XDG_* variables): every test must pass
#      there, as on a fresh machine, and must leave that HOME empty (tests that start Godot,
#      Chromium, Xvfb or npm give them their own temporary HOME: tests/common/hermetic.sh);
#   2. the unit tests again under AddressSanitizer + UBSan (the `debug` preset, only the unit test
#      binary and the lcsn it runs are built).
# LCSN_TEST_SKIP_SANITIZERS=1 skips step 2.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh

fresh_home="$(mktemp -d "${TMPDIR:-/tmp}/lcsn-empty-home-XXXXXX")"
echo "test.sh: the release suite with HOME=$fresh_home (empty)"
env -u XDG_CONFIG_HOME -u XDG_DATA_HOME -u XDG_CACHE_HOME -u XDG_STATE_HOME -u XDG_RUNTIME_DIR \
  HOME="$fresh_home" ctest --preset release
left="$(find "$fresh_home" -mindepth 1 -maxdepth 3 | head -20)"
if [ -n "$left" ]; then
  echo "test.sh: FAIL: the tests wrote into HOME (each test must use its own temporary HOME):" >&2
  echo "$left" >&2
  exit 1
fi
rmdir "$fresh_home"

if [ "${LCSN_TEST_SKIP_SANITIZERS:-}" != 1 ]; then
  echo "test.sh: the unit tests under ASan + UBSan (debug preset)"
  cmake --preset debug >/dev/null
  cmake --build --preset debug --target lcsn_unit_tests
  # Leaks inside third-party libraries only, each with its reason: tests/sanitizers/lsan.supp.
  ASAN_OPTIONS="detect_leaks=1:abort_on_error=1" UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1" \
  LSAN_OPTIONS="suppressions=$PWD/tests/sanitizers/lsan.supp:fast_unwind_on_malloc=0" \
    ctest --preset debug -L '^unit$'
fi
