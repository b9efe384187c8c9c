#!/usr/bin/env bash
# The Godot addon's ready-made example files (integrations/godot/addons/lcsn/examples/), one set per
# asset in examples/, from `lcsn pack --format godot-project`: NAME.gdshader (a ready specialised
# spatial shader, the data inside: no data file) and NAME.image.tres (the packed data for the
# generic shaders' lcsn_data_tex); and NAME.png (a 128 x 128 preview, `lcsn render --reference`
# over the view of examples/gallery.txt). ctest integrations.godot.examples_up_to_date fails when the
# committed files differ from what this writes today.
#
#   scripts/godot-examples.sh [--lcsn BINARY] [--out DIR]    (defaults: build/release/tools/lcsn, the addon)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
lcsn="$root/build/release/tools/lcsn"
out="$root/integrations/godot/addons/lcsn/examples"
while [ $# -gt 0 ]; do
  case "$1" in
    --lcsn) lcsn="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    *) echo "usage: $0 [--lcsn BINARY] [--out DIR]" >&2; exit 2 ;;
  esac
done
[ -x "$lcsn" ] || { echo "godot-examples: $lcsn is not an executable (build first: cmake --build --preset release)" >&2; exit 1; }
mkdir -p "$out"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
size=128
for asset in "$root"/examples/*.lcsn.json; do
  name="$(basename "$asset" .lcsn.json)"
  # The gallery's scale for this asset (its first value view), scaled to the preview's width.
  line="$(grep -E "^$name \|" "$root/examples/gallery.txt" | grep -v -- '--channel' | head -n 1 || true)"
  [ -n "$line" ] || { echo "godot-examples: $name has no value line in examples/gallery.txt" >&2; exit 1; }
  args="$(echo "$line" | cut -d'|' -f2)"
  gsize="$(echo "$args" | sed -nE 's/.*--size ([0-9]+)x[0-9]+.*/\1/p')"
  gscale="$(echo "$args" | sed -nE 's/.*--scale ([0-9.eE+-]+).*/\1/p')"
  scale="$(python3 -c "print(f'{$gscale * $gsize / $size:.5g}')")"
  "$lcsn" pack "$asset" -o "$tmp" --format godot-project --name "$name" > /dev/null
  mv "$tmp/$name.image.tres" "$out/$name.image.tres"
  mv "$tmp/$name.gdshader" "$out/$name.gdshader"
  "$lcsn" render "$asset" -o "$tmp/$name.png" --size "${size}x${size}" --scale "$scale" --reference > /dev/null
  mv "$tmp/$name.png" "$out/$name.png"
  echo "godot-examples: $out/$name.{gdshader,image.tres,png} (preview scale $scale)"
done
