#!/usr/bin/env python3
"""The lean lcsn (-DLCSN_LEAN=ON, docs/building.md) builds with the optional dependencies absent and
packs exactly what the full tool packs:

  1. configure a separate build with LCSN_LEAN=ON and find_package disabled for OpenImageIO,
     OpenCV, OpenGL, GTest and PkgConfig (so nothing optional can be picked up), then build it
  2. the binary links none of OpenImageIO, OpenCV, GL/EGL, glslang (ldd)
  3. for every example: `validate` succeeds, `info --json` gives the full tool's numbers (to 1e-12
     relative: the statistics come from a DFT, and the lean FFT rounds differently from OpenCV's),
     and `pack --format godot-project`, `ubo`, `glsl` and `hlsl` (the specialised shaders) write the
     same files, byte for byte
  4. an asset with an image density profile is rejected (exit 1) with a message naming the file;
     `--format texture` writes no EXR and says why

    check_lean.py SOURCE_DIR BUILD_DIR FULL_LCSN [CXX_COMPILER_LAUNCHER]
"""
import filecmp
import glob
import json
import os
import shutil
import subprocess
import sys
import tempfile

src, build, full = sys.argv[1:4]
launcher = sys.argv[4] if len(sys.argv) > 4 else ""
failures = []


def check(ok, msg):
    print(("ok   " if ok else "FAIL ") + msg, flush=True)
    if not ok:
        failures.append(msg)
    return ok


def run(cmd, **kw):
    return subprocess.run(cmd, capture_output=True, text=True, **kw)


def compare_json(a, b):
    """Largest relative difference between the numbers of two equal-shaped JSON values (inf when
    anything else differs)."""
    if isinstance(a, dict) and isinstance(b, dict):
        return max([compare_json(a[k], b[k]) for k in a] or [0.0]) if a.keys() == b.keys() else float("inf")
    if isinstance(a, list) and isinstance(b, list):
        return max([compare_json(x, y) for x, y in zip(a, b)] or [0.0]) if len(a) == len(b) else float("inf")
    if isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        return 0.0 if a == b else abs(a - b) / max(abs(a), abs(b))
    return 0.0 if a == b else float("inf")


configure = ["cmake", "-S", src, "-B", build, "-G", "Ninja", "-DCMAKE_BUILD_TYPE=Release", "-DLCSN_LEAN=ON"]
configure += [f"-DCMAKE_DISABLE_FIND_PACKAGE_{p}=ON" for p in ("OpenImageIO", "OpenCV", "OpenGL", "GTest", "PkgConfig")]
if launcher:
    configure.append(f"-DCMAKE_CXX_COMPILER_LAUNCHER={launcher}")
r = run(configure)
if not check(r.returncode == 0, f"lean configure ({' '.join(configure[6:])})\n{r.stdout[-2000:]}{r.stderr[-2000:]}"):
    sys.exit(1)
r = run(["cmake", "--build", build])
if not check(r.returncode == 0, f"lean build\n{r.stdout[-3000:]}{r.stderr[-2000:]}"):
    sys.exit(1)
lean = os.path.join(build, "tools", "lcsn")
libs = run(["ldd", lean]).stdout
bad = [l.strip() for l in libs.splitlines() if any(x in l for x in ("OpenImageIO", "opencv", "libGL", "libEGL", "glslang", "SPIRV"))]
check(not bad, f"the lean binary links no OpenImageIO, OpenCV, GL, EGL or glslang ({bad})")
r = run([lean, "--version"])
check(r.returncode == 0 and "lean" in r.stdout, f"lcsn --version: {r.stdout.strip()}")
r = run([lean, "render"])
check(r.returncode == 2, f"lcsn render is not in the lean build: exit {r.returncode} ({r.stderr.splitlines()[0] if r.stderr else ''})")

with tempfile.TemporaryDirectory(prefix="lcsn-lean-") as tmp:
    assets = sorted(glob.glob(os.path.join(src, "examples", "*.lcsn.json")))
    check(len(assets) > 0, f"{len(assets)} examples")
    for asset in assets:
        name = os.path.basename(asset)[: -len(".lcsn.json")]
        r = run([lean, "validate", asset, "--json"])
        check(r.returncode == 0 and json.loads(r.stdout)["valid"], f"{name}: validate ({r.stderr.strip()})")
        r = run([lean, "info", asset, "--json"])
        rf = run([full, "info", asset, "--json"])
        if check(r.returncode == 0 and rf.returncode == 0, f"{name}: info --json ({r.stderr.strip()})"):
            # The statistics are doubles from a DFT: the lean FFT rounds differently from OpenCV's.
            worst = compare_json(json.loads(r.stdout), json.loads(rf.stdout))
            check(worst <= 1e-12, f"{name}: info --json equals the full tool's (largest relative difference {worst:.1e}, limit 1e-12)")
        for fmt in ("godot-project", "ubo", "glsl", "hlsl"):
            a, b = os.path.join(tmp, "lean", fmt, name), os.path.join(tmp, "full", fmt, name)
            ra = run([lean, "pack", asset, "-o", a, "--format", fmt])
            rb = run([full, "pack", asset, "-o", b, "--format", fmt])
            if not check(ra.returncode == 0 and rb.returncode == 0, f"{name}: pack --format {fmt} ({ra.stderr.strip()} {rb.stderr.strip()})"):
                continue
            fa, fb = sorted(os.listdir(a)), sorted(os.listdir(b))
            differ = [f for f in fa if f in fb and not filecmp.cmp(os.path.join(a, f), os.path.join(b, f), shallow=False)]
            check(fa == fb and not differ, f"{name}: pack --format {fmt}: lean and full files identical ({fa}; differ: {differ})")
    # An image density profile: the lean build reads no images and says so, naming the file.
    asset = json.load(open(os.path.join(src, "examples", "fig3b-semi-regular.lcsn.json")))
    asset["layers"][0]["density"] = {"type": "image", "period": [1, 1], "file": "mask.png"}
    p = os.path.join(tmp, "image-profile.lcsn.json")
    json.dump(asset, open(p, "w"))
    r = run([lean, "validate", p])
    check(r.returncode == 1 and "mask.png" in r.stderr and "lean" in r.stderr, f"an image profile is rejected, naming the file: exit {r.returncode}: {r.stderr.strip()}")
    out = os.path.join(tmp, "tex")
    r = run([lean, "pack", os.path.join(src, "examples", "fig6-fabric-weave.lcsn.json"), "-o", out, "--format", "texture"])
    check(r.returncode == 0 and not glob.glob(os.path.join(out, "*.exr")) and "lean build writes no images" in r.stdout,
          f"--format texture: no EXR, and the reason printed ({r.stdout.strip().splitlines()[-1] if r.stdout.strip() else r.stderr.strip()})")
print("PASS" if not failures else f"FAIL: {len(failures)} checks")
sys.exit(1 if failures else 0)
