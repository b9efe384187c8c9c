#!/usr/bin/env bash
# Builds the Godot Asset Library zip of the Godot 4 addon: OUT_DIR/lcsn-godot-addon-VERSION.zip with
# one top folder holding addons/lcsn/ exactly as integrations/godot/addons/lcsn/ (the shaders, the
# scripts, the shipped examples, LICENSE, README.md, icon.svg, plugin.cfg with the version) and
# nothing else: no demo, no tests, no editor caches (.import, .uid, dot files), no raw packed data.
# VERSION is plugin.cfg's version, which must equal the project's (CMakeLists.txt).
# File times are fixed (1980-01-01) and names sorted, so the same tree gives the same zip.
#   scripts/package-godot-addon.sh [OUT_DIR]     (default: build/package)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:-$root/build/package}"
addon="$root/integrations/godot/addons/lcsn"
version="$(sed -nE 's/^version="([^"]+)"/\1/p' "$addon/plugin.cfg")"
project="$(sed -nE 's/^project\(lcsn VERSION ([0-9.]+).*/\1/p' "$root/CMakeLists.txt")"
if [ -z "$version" ] || [ "$version" != "$project" ]; then
  echo "package-godot-addon: $addon/plugin.cfg version '$version' differs from CMakeLists.txt's '$project'" >&2
  exit 1
fi
for f in LICENSE README.md icon.svg plugin.cfg; do
  [ -f "$addon/$f" ] || { echo "package-godot-addon: $addon/$f missing" >&2; exit 1; }
done
mkdir -p "$out"
zip="$out/lcsn-godot-addon-$version.zip"
python3 - "$addon" "$zip" "lcsn-godot-addon-$version/addons/lcsn" <<'PY'
import os, sys, zipfile
addon, zip_path, prefix = sys.argv[1:]
skip_ext = (".import", ".uid", ".tex.f32", ".tex.exr", ".ubo.bin", ".tmp")
entries = []
for d, dirs, files in os.walk(addon):
    dirs[:] = sorted(x for x in dirs if not x.startswith("."))
    for f in sorted(files):
        if f.startswith(".") or f.endswith(skip_ext):
            continue
        p = os.path.join(d, f)
        entries.append((os.path.relpath(p, addon), p))
tmp = zip_path + ".tmp"
with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
    for rel, p in sorted(entries):
        info = zipfile.ZipInfo(f"{prefix}/{rel}", date_time=(1980, 1, 1, 0, 0, 0))
        info.compress_type = zipfile.ZIP_DEFLATED
        info.external_attr = 0o644 << 16
        z.writestr(info, open(p, "rb").read())
os.replace(tmp, zip_path)
print(f"{zip_path}: {len(entries)} files")
PY
