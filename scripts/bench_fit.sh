#!/usr/bin/env bash
# Benchmark of `lcsn fit` (docs/by-example.md section 7): mean block PSNR of lm and ellipse at J = 8 on the
# generated test set (256 x 256, 4 x 4 blocks of 64 px, 3 seeds) for r = 0.2 (the default), 0.5 and 1, and
# the fit time of 512 x 512 examples with 8 x 8 blocks and J = 8 (lm; the slowest class, best of 2 runs).
# Not a test: the numbers go to docs/benchmarks.md.
#   scripts/bench_fit.sh [BUILD_DIR] [--json]      (BUILD_DIR default: build/release, else build)
set -euo pipefail
cd "$(dirname "$0")/.."
build=""
if [ $# -gt 0 ] && [ "${1#--}" = "$1" ]; then build="$1"; shift; fi
if [ -z "$build" ]; then
  if [ -x build/release/tools/lcsn ]; then build=build/release; else build=build; fi
fi
lcsn="$build/tools/lcsn"
if [ ! -x "$lcsn" ]; then
  echo "bench_fit.sh: $lcsn not found; build first (cmake --preset release && cmake --build --preset release)" >&2
  exit 1
fi
echo "# $(nproc) cores; $lcsn fit --bench --ratio R $*" >&2
for r in 0.2 0.5 1; do
  "$lcsn" fit --bench --ratio "$r" "$@"
done
