#!/usr/bin/env python3
"""scripts/package-godot-addon.sh builds the Asset Library zip it promises:

  - one top folder lcsn-godot-addon-VERSION/ holding addons/lcsn/ only, VERSION = the project's
  - LICENSE, README.md, icon.svg, plugin.cfg (version VERSION), the library, every shader and
    script of the addon, and for every asset in examples/ its specialised .gdshader, .image.tres
    and preview .png
  - each entry byte-identical to the addon's file
  - no test data or build output: nothing from tests/ or the demo, no raw packed data (.tex.f32,
    .tex.exr, .ubo.bin), no editor caches (.import, .uid), no dot files
  - the same tree twice gives the same zip bytes

    check_package.py SOURCE_DIR PROJECT_VERSION
"""
import glob
import os
import subprocess
import sys
import tempfile
import zipfile

src, version = sys.argv[1], sys.argv[2]
addon = os.path.join(src, "integrations/godot/addons/lcsn")
failures = []


def check(ok, msg):
    print(("ok   " if ok else "FAIL ") + msg)
    if not ok:
        failures.append(msg)


with tempfile.TemporaryDirectory(prefix="lcsn-godot-package-") as tmp:
    zips = []
    for run in ("a", "b"):
        out = os.path.join(tmp, run)
        r = subprocess.run(["bash", os.path.join(src, "scripts/package-godot-addon.sh"), out], capture_output=True, text=True)
        check(r.returncode == 0, f"package-godot-addon.sh exits 0 ({r.returncode}) {r.stderr.strip()}")
        zips.append(os.path.join(out, f"lcsn-godot-addon-{version}.zip"))
    check(all(os.path.isfile(z) for z in zips), f"writes lcsn-godot-addon-{version}.zip")
    if failures:
        sys.exit(1)
    check(open(zips[0], "rb").read() == open(zips[1], "rb").read(), "the same tree gives the same zip bytes")
    prefix = f"lcsn-godot-addon-{version}/addons/lcsn/"
    with zipfile.ZipFile(zips[0]) as z:
        names = z.namelist()
        outside = [n for n in names if not n.startswith(prefix)]
        check(not outside, f"every entry is under {prefix} ({len(names)} entries; outside: {outside})")
        rel = {n[len(prefix):] for n in names if n.startswith(prefix)}
        required = {"LICENSE", "README.md", "icon.svg", "plugin.cfg", "lcsn.gdshaderinc"}
        required |= {os.path.relpath(p, addon) for p in glob.glob(os.path.join(addon, "*.gd*"))}
        for asset in glob.glob(os.path.join(src, "examples", "*.lcsn.json")):
            name = os.path.basename(asset)[: -len(".lcsn.json")]
            required |= {f"examples/{name}.gdshader", f"examples/{name}.image.tres", f"examples/{name}.png"}
        missing = sorted(required - rel)
        check(not missing, f"holds the {len(required)} required files (missing: {missing})")
        bad = sorted(n for n in rel if any(part.startswith(".") for part in n.split("/"))
                     or n.endswith((".tex.f32", ".tex.exr", ".ubo.bin", ".import", ".uid"))
                     or n.startswith(("tests/", "demo/")) or "node_modules" in n)
        check(not bad, f"no test data, raw packed data, caches or dot files (found: {bad})")
        differ = [n for n in sorted(rel) if z.read(prefix + n) != open(os.path.join(addon, n), "rb").read()]
        check(not differ, f"every entry equals the addon's file (differ: {differ})")
        cfg = z.read(prefix + "plugin.cfg").decode() if "plugin.cfg" in rel else ""
        check(f'version="{version}"' in cfg, f"plugin.cfg says version=\"{version}\"")
        size = os.path.getsize(zips[0])
        check(size < 2 * 1024 * 1024, f"the zip is small: {size} bytes")
sys.exit(1 if failures else 0)
