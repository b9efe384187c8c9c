#!/usr/bin/env bash
# The main job: sets up, then renders every example listed in examples/gallery.txt.
#   scripts/gallery.sh            -> out/gallery/*.png (+ out/gallery/index.md)
#   scripts/gallery.sh --docs     -> docs/gallery/*.png and docs/gallery.md (what the repository shows)
# LCSN=path/to/lcsn skips the setup and uses that binary.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ -z "${LCSN:-}" ]; then
  bash scripts/setup.sh
  LCSN=build/release/tools/lcsn
fi
dest=out/gallery
page=out/gallery/index.md
imgdir=.
if [ "${1:-}" = "--docs" ]; then dest=docs/gallery; page=docs/gallery.md; imgdir=gallery; fi
mkdir -p "$dest"
tmp_page=$(mktemp)
{
  echo "# Gallery"
  echo
  echo "Every example asset in \`examples/\`, rendered by the CPU reference (the last section: the"
  echo "receding plane on the GL backend too). Regenerate with \`scripts/gallery.sh --docs\`; each"
  echo "image's command is under it. Values are the texture's output (mid 0.5, +-3 standard deviations"
  echo "over [0, 1]), 8-bit grey."
  echo
} > "$tmp_page"
n=0
while IFS='|' read -r name args caption stem; do
  trim() { sed -e 's/^[[:space:]]*//' -e 's/[[:space:]]*$//' <<< "$1"; }
  name=$(trim "$name"); args=$(trim "$args"); caption=$(trim "$caption"); stem=$(trim "${stem:-}")
  [ -z "$name" ] && continue
  case "$name" in \#*) continue ;; esac
  n=$((n + 1))
  out="$name.png"
  case "$args" in *normal*) out="$name-normal.png" ;; esac
  [ -n "$stem" ] && out="$stem.png"
  cmd="lcsn render examples/$name.lcsn.json -o $dest/$out $args"
  # shellcheck disable=SC2086
  "$LCSN" render "examples/$name.lcsn.json" -o "$dest/$out" $args
  {
    echo "## $caption"
    echo
    echo "![$caption]($imgdir/$out)"
    echo
    echo "\`$cmd\`"
    echo
  } >> "$tmp_page"
done < examples/gallery.txt

# The receding plane on the GL backend (the shader library on EGL: lcsn_eval and lcsn_eval_filtered),
# with the RMS errors of both backends against the 16 x 16 ground truth above (8-bit values in
# [0, 1], oiiotool --diff). The ground truth is CPU-only (--supersample has no GL path); it is the
# same function whichever backend renders the other two.
view="--size 128x96 --scale 0.08 --perspective 60"
rms() { oiiotool "$1" "$dest/receding-truth.png" --diff 2>&1 | sed -n 's/^ *RMS error = //p'; }
{
  echo "## Receding plane on the GL backend (--backend gl)"
  echo
  for kind in unfiltered filtered; do
    extra=""; [ "$kind" = filtered ] && extra="--filter"
    # shellcheck disable=SC2086
    "$LCSN" render examples/fig3c-regular.lcsn.json -o "$dest/receding-gl-$kind.png" --backend gl $view $extra >&2
    same="differs from"
    cmp -s "$dest/receding-gl-$kind.png" "$dest/receding-$kind.png" && same="is byte for byte"
    echo "![Receding plane, GL backend, $kind](${imgdir}/receding-gl-$kind.png)"
    echo
    echo "\`lcsn render examples/fig3c-regular.lcsn.json -o $dest/receding-gl-$kind.png --backend gl $view${extra:+ $extra}\`:"
    echo "the PNG $same the CPU one above (cmp); RMS error against the ground truth $(rms "$dest/receding-gl-$kind.png") (CPU: $(rms "$dest/receding-$kind.png"))."
    echo
  done
  echo "Ground truth: the CPU image above (\`--supersample\` is CPU-only). The filtered error is measured"
  echo "against a box average of 16 x 16 samples, so it includes the blur of the footprint Gaussian"
  echo "(sigma_f = 0.5 pixels, wider than the pixel box): see [model.md](model.md), \"Measured aliasing\","
  echo "for the comparison with the Gaussian-weighted ground truth."
  echo
} >> "$tmp_page"
mv "$tmp_page" "$page"
echo "gallery: $n images in $dest/, page $page"
