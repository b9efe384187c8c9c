#!/usr/bin/env bash
# Fuzzing with libFuzzer (docs/reliability.md).
#
#   bash scripts/fuzz.sh --build            configure + build the fuzz targets only
#   bash scripts/fuzz.sh [TARGET|all] [SECONDS] [libFuzzer options...]
#                                           build, then run TARGET (asset, asset_full, image,
#                                           pack_read, serve; default all) for SECONDS each (default 60)
#
# Builds with Debian's clang into its own folder ($LCSN_FUZZ_BUILD, default build/fuzz), every file
# compiled with -fsanitize=fuzzer-no-link,address,undefined (UBSan fatal) and the targets linked with
# -fsanitize=fuzzer. Corpora grow in build/fuzz/corpus/TARGET, seeded from tests/fuzz/seeds/TARGET,
# tests/fuzz/regressions/TARGET and (asset) examples/. Dictionaries: tests/fuzz/TARGET.dict.
# A finding is written to build/fuzz/findings/TARGET/ and the script exits 1; add the input to
# tests/fuzz/regressions/TARGET/ once fixed (ctest fuzz.replay.TARGET replays it in every build).
# Runs single-threaded, under `nice` when $LCSN_FUZZ_NICE is set (e.g. 19). An input running longer
# than $LCSN_FUZZ_TIMEOUT seconds (wall clock, default 60: a shared machine is slow) is a finding.
# $LCSN_FUZZ_DETECT_LEAKS=0 runs without LeakSanitizer (see run() below).
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT="$PWD"
BUILD="${LCSN_FUZZ_BUILD:-$ROOT/build/fuzz}"
TARGETS=(asset asset_full image pack_read serve)

build() {
  command -v clang++ >/dev/null || { echo "fuzz.sh: clang++ not found: apt-get install clang (scripts/setup.sh installs it)" >&2; exit 1; }
  local flags="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g -O1"
  if [ ! -f "$BUILD/CMakeCache.txt" ]; then
    cmake -S "$ROOT" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
      -DLCSN_BUILD_TESTS=OFF -DLCSN_FUZZ=ON "-DCMAKE_CXX_FLAGS=$flags" ${LCSN_FUZZ_CMAKE_ARGS:-} >/dev/null
  fi
  local t=()
  for name in "${TARGETS[@]}"; do t+=(--target "lcsn_fuzz_$name"); done
  cmake --build "$BUILD" "${t[@]}"
}

# Seeds that are generated rather than committed: small images of every format (oiiotool), written
# with the extension byte fuzz_image.cpp expects.
generate_seeds() {
  local dir="$BUILD/generated-seeds/image"
  [ -d "$dir" ] && return 0
  mkdir -p "$dir.tmp"
  if command -v oiiotool >/dev/null; then
    local exts=(png tif exr bmp pnm hdr jpg tga) k=0
    for ext in "${exts[@]}"; do
      for spec in "checker:width=2:height=2 8x8 1" "noise:type=uniform 6x5 3" "fill:top=0.1:bottom=0.9 4x4 4"; do
        read -r pattern size ch <<<"$spec"
        if oiiotool --pattern "$pattern" "$size" "$ch" -o "$dir.tmp/img.$ext" >/dev/null 2>&1; then
          { printf "\\$(printf %03o "$k")"; cat "$dir.tmp/img.$ext"; } > "$dir.tmp/$ext-$ch-$size"
        fi
        rm -f "$dir.tmp/img.$ext"
      done
      k=$((k + 1))
    done
  fi
  mv "$dir.tmp" "$dir"
}

run() {
  local name="$1" seconds="$2"
  shift 2
  local bin="$BUILD/tests/fuzz/lcsn_fuzz_$name"
  local corpus="$BUILD/corpus/$name" findings="$BUILD/findings/$name" work="$BUILD/work/$name"
  mkdir -p "$corpus" "$findings" "$work"
  # asset_full: fuzz_asset.cpp without its bound on the models compiled; the asset seeds, dictionary
  # and corpus (read, not written) seed it.
  local kind="$name"
  [ "$name" = asset_full ] && kind=asset
  local seeds=("$ROOT/tests/fuzz/seeds/$kind")
  [ -d "$ROOT/tests/fuzz/regressions/$kind" ] && seeds+=("$ROOT/tests/fuzz/regressions/$kind")
  [ "$kind" = asset ] && seeds+=("$ROOT/examples")
  [ "$name" = asset_full ] && [ -d "$BUILD/corpus/asset" ] && seeds+=("$BUILD/corpus/asset")
  [ "$name" = image ] && seeds+=("$BUILD/generated-seeds/image")
  local dict=()
  [ -f "$ROOT/tests/fuzz/$kind.dict" ] && dict=(-dict="$ROOT/tests/fuzz/$kind.dict")
  local nice=()
  [ -n "${LCSN_FUZZ_NICE:-}" ] && nice=(nice -n "$LCSN_FUZZ_NICE")
  # Scratch files ($TMPDIR; fuzz_image rewrites its input file for every input): in a folder of its own
  # on a tmpfs (/dev/shm) where there is one, removed afterwards.
  local tmp="$work"
  if [ -d /dev/shm ] && [ -w /dev/shm ]; then
    tmp=$(mktemp -d /dev/shm/lcsn-fuzz-$name.XXXXXX)
    trap 'rm -rf "'"$tmp"'"' EXIT
  fi
  # Leaks inside third-party libraries only (tests/sanitizers/lsan.supp, as in test.sh's ASan run): the
  # image target reaches OpenImageIO 2.4's PNG leak on truncated files (libpng longjmps out of its read
  # callback). OpenImageIO has no frame pointers, so the suppression matches only with the slow unwinder,
  # which halves that target's rate; the other targets keep the fast one.
  # LCSN_FUZZ_DETECT_LEAKS=0 turns leak detection off (ASan and UBSan stay on) and keeps the fast
  # unwinder everywhere: 7 to 8 times the image target's rate, for long runs that hunt crashes; the
  # ctest runs and short runs keep it on.
  local leaks="${LCSN_FUZZ_DETECT_LEAKS:-1}"
  local lsan="suppressions=$ROOT/tests/sanitizers/lsan.supp"
  [ "$name" = image ] && [ "$leaks" = 1 ] && lsan="$lsan:fast_unwind_on_malloc=0"
  echo "fuzz.sh: $name for ${seconds} s (corpus $corpus)"
  # An empty working folder: relative density-image paths in fuzzed assets resolve there.
  local rc=0
  (cd "$work" && TMPDIR="$tmp" ASAN_OPTIONS="detect_leaks=$leaks:abort_on_error=1:symbolize=1" LSAN_OPTIONS="$lsan" \
     UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1" \
     "${nice[@]}" "$bin" "$corpus" "${seeds[@]}" "${dict[@]}" -max_total_time="$seconds" -timeout="${LCSN_FUZZ_TIMEOUT:-60}" \
       -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 -artifact_prefix="$findings/" "$@") || rc=$?
  [ "$tmp" = "$work" ] || { rm -rf "$tmp"; trap - EXIT; }
  return $rc
}

if [ "${1:-}" = "--build" ]; then
  build
  generate_seeds
  exit 0
fi
target="${1:-all}"
seconds="${2:-60}"
shift $(( $# > 2 ? 2 : $# )) || true
build >/dev/null
generate_seeds
if [ "$target" = all ]; then
  for name in "${TARGETS[@]}"; do run "$name" "$seconds" "$@"; done
else
  printf '%s\n' "${TARGETS[@]}" | grep -qx "$target" || { echo "fuzz.sh: unknown target $target (${TARGETS[*]} or all)" >&2; exit 2; }
  run "$target" "$seconds" "$@"
fi
