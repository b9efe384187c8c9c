#!/usr/bin/env bash
# Sets up (scripts/setup.sh) and runs every test. Used by .ci/run.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
ctest --preset release
