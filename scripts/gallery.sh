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
  echo "Every example asset in \`examples/\`, rendered by the CPU reference. Regenerate with"
  echo "\`scripts/gallery.sh --docs\`; each image's command is under it. Values are the texture's"
  echo "output (mid 0.5, +-3 standard deviations over [0, 1]), 8-bit grey."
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
mv "$tmp_page" "$page"
echo "gallery: $n images in $dest/, page $page"
