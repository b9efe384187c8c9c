#!/usr/bin/env bash
# Same work, side by side in one run: the peer shader (gn-perf, timed by PEERS/run-gnperf.sh) and lcsn
# (`lcsn bench --backend gl --asset`) on PEERS/same-work/*.lcsn.json at 32 pixels per cell
# (--scale 0.03125), SIZE x SIZE pixels, FRAMES timed frames each (the peer: FRAMES one-frame runs, see
# below; docs/benchmarks.md, "Same work"),
# lcsn once per output set: value+gradient (lcsn_eval_uv) and value (lcsn_eval_value_uv, the value
# alone, as the peer computes).
# Not a test: the numbers go to docs/benchmarks.md.
#   scripts/bench_peer.sh [PEERS (default ../shared/peers)] [SIZE (1200)] [FRAMES (3)] [SHADER (all)]
#   env LCSN (default build/release/tools/lcsn)
set -euo pipefail
cd "$(dirname "$0")/.."
peers=${1:-../shared/peers}
size=${2:-1200}
frames=${3:-3}
shader=${4:-all}
lcsn=${LCSN:-build/release/tools/lcsn}
if [ ! -x "$lcsn" ]; then
  echo "bench_peer.sh: $lcsn not found; build first (cmake --preset release && cmake --build --preset release)" >&2
  exit 1
fi
if [ ! -x "$peers/run-gnperf.sh" ] || [ ! -d "$peers/same-work" ]; then
  echo "bench_peer.sh: $peers has no run-gnperf.sh and same-work/ (the peer folder, see its README)" >&2
  exit 1
fi
echo "# $(date -u +%Y-%m-%dT%H:%MZ), $(nproc) cores, ${size}x${size}, $frames frames"
# The peer one frame per run, FRAMES runs: run-gnperf.sh times N queued draws with one glFinish, and
# llvmpipe drops a tile's queued commands when an opaque triangle covers the whole tile (lp_setup's bin
# reset, no depth buffer), so with N > 1 most draws are never shaded and the per-frame time falls with N
# (1200 x 1200, 2026-12-25: jittered 4 at 10 Mpix/s for N = 1, 23 for N = 3, 50 for N = 30). lcsn bench
# times each frame from its draw to glFinish, which N = 1 matches.
for run in $(seq "$frames"); do
  echo "# peer: $peers/run-gnperf.sh $size 1 (run $run of $frames)"
  bash "$peers/run-gnperf.sh" "$size" 1
done
for asset in "$peers"/same-work/*.lcsn.json; do
  for outputs in value+gradient value; do
    echo "# lcsn: $lcsn bench --backend gl --asset $asset --scale 0.03125 --size ${size}x${size} --repeat $frames --shader $shader --outputs $outputs --json"
    "$lcsn" bench --backend gl --asset "$asset" --scale 0.03125 --size "${size}x${size}" --repeat "$frames" \
      --shader "$shader" --outputs "$outputs" --json
  done
done
