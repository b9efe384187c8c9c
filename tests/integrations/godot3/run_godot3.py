#!/usr/bin/env python3
"""lcsn in a real Godot 3.2 (ctest integrations.godot3.*): packs an asset with
`lcsn pack --format godot3`, renders it in Godot 3 (GLES3 under xvfb-run, llvmpipe here) through
the addon (integrations/godot3/addons/lcsn: its loader, its copy of the flattened library) and
compares value and gradient with `lcsn render --reference` of the same region.

    run_godot3.py --lcsn BUILD/tools/lcsn --asset A.lcsn.json --work DIR
                  [--size 64x64] [--origin X,Y] [--scale S] [--pack-shader] [--also-wrong-seed]

The Godot side writes float32 bits into an RGBA8 viewport (readback.shader.in), so the comparison
sees Godot's float results exactly and holds them to the GPU parity tolerances of docs/shaderlib.md
section 6: value 1e-4 x (6 x output.amplitude), gradient 1e-4 x (max - min of the reference
gradient). Any Godot error in the log (shader parse or GLSL compile errors included) fails.
--also-wrong-seed also compares Godot's render with the asset at seed + 1, which must fail the
tolerance: the check can fail. --specialized renders through the asset's specialised library
(lcsn pack's NAME.godot3.glsl, data as constants) spliced by the same loader. --pack-shader also runs lcsn pack's NAME.godot3.shader on a lit 3D
quad, and the addon's example_spatial.shader.in through LcsnLoader.make_shader (each must compile,
run and show a pattern). A missing godot3 or xvfb-run is a failure
($LCSN_GODOT3, $LCSN_XVFB_RUN override the programs). Standard library only.
"""

import argparse
import json
import os
import shutil
import struct
import subprocess
import sys
import time
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", "..", ".."))
ADDON = os.path.join(ROOT, "integrations", "godot3", "addons", "lcsn")
# Log lines Godot 3.2 prints on every headless machine (no sound card; the locale C, which this test
# sets), matched by their exact text. Any other error or failure line fails the test.
NOISE = ('ERROR: init_device: Condition "status < 0" is true. Returned: ERR_CANT_OPEN',
         "WARNING: initialize: All audio drivers failed, falling back to the dummy driver.",
         "ERROR: get_language_code: Invalid locale 'C'.",
         "ERROR: set_locale: Unsupported locale 'C', falling back to 'en'.")
# Printed on a first run (a HOME without Godot's user data folder: always, under the test's own
# temporary HOME, tests/common/hermetic.sh) before Godot's banner, while it creates that folder
# (Godot 3.2's make_dir_recursive reports the missing parent it then creates). Exact text, and only
# before the banner line.
FIRST_RUN = ("ERROR: make_dir_recursive: Method failed. Returning: err",)
BANNER = "Godot Engine v3."


def engine_errors(log):
    """The log's error lines less the known ones (NOISE anywhere, FIRST_RUN before the banner)."""
    errors, started = [], False
    for line in log.split("\n"):
        started = started or line.startswith(BANNER)
        if not ("ERROR" in line or "ailed" in line):
            continue
        if line in NOISE or (not started and line in FIRST_RUN):
            continue
        errors.append(line)
    return errors


class Failure(Exception):
    pass


def read_tiff_float(path):
    """(width, height, channels, floats) of a float32 TIFF as `lcsn render --bits 32` writes it
    (OpenImageIO: little-endian, contiguous, strips, zip or none, predictor 1 or 3)."""
    d = open(path, "rb").read()
    if d[:4] != b"II*\x00":
        raise Failure("%s: not a little-endian TIFF" % path)
    off = struct.unpack_from("<I", d, 4)[0]
    tags = {}
    for k in range(struct.unpack_from("<H", d, off)[0]):
        tag, typ, cnt, val = struct.unpack_from("<HHII", d, off + 2 + 12 * k)
        size = {3: 2, 4: 4}.get(typ, 1)
        if cnt * size <= 4:
            tags[tag] = [val & 0xFFFF] if typ == 3 else [val]
        else:
            tags[tag] = list(struct.unpack_from("<%d%s" % (cnt, "H" if typ == 3 else "I"), d, val))
    w, h, spp = tags[256][0], tags[257][0], tags.get(277, [1])[0]
    comp, pred = tags.get(259, [1])[0], tags.get(317, [1])[0]
    if tags.get(258, [0])[0] != 32 or tags.get(339, [3])[0] != 3 or comp not in (1, 8) or pred not in (1, 3):
        raise Failure("%s: expected float32, zip or no compression, predictor 1 or 3" % path)
    data = b"".join(zlib.decompress(d[o:o + c]) if comp == 8 else d[o:o + c] for o, c in zip(tags[273], tags[279]))
    rowlen, wc = w * spp * 4, w * spp
    out = bytearray()
    for j in range(h):
        row = bytearray(data[j * rowlen:(j + 1) * rowlen])
        if pred == 3:  # floating-point predictor: byte-wise differences, then byte planes (MSB first)
            for i in range(spp, rowlen):
                row[i] = (row[i] + row[i - spp]) & 255
            le = bytearray(rowlen)
            for b in range(4):
                le[b::4] = row[(3 - b) * wc:(4 - b) * wc]
            row = le
        out += row
    return w, h, spp, struct.unpack("<%df" % (w * h * spp), bytes(out))


def run(cmd, what, timeout=120, env=None):
    t = time.time()
    try:
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=timeout, env=env)
    except FileNotFoundError:
        raise Failure("%s: %s not found" % (what, cmd[0]))
    except subprocess.TimeoutExpired:
        raise Failure("%s: timed out after %d s: %s" % (what, timeout, " ".join(cmd)))
    log = p.stdout.decode("utf-8", "replace")
    if p.returncode != 0:
        raise Failure("%s failed (exit %d): %s\n%s" % (what, p.returncode, " ".join(cmd), log))
    return log, time.time() - t


def program(env_name, default):
    """The program $ENV_NAME names, else `default` on PATH; a missing one is a failure."""
    path = os.environ.get(env_name) or shutil.which(default)
    if not path or not os.access(path, os.X_OK):
        where = ("$%s=%s is not an executable" % (env_name, os.environ[env_name]) if os.environ.get(env_name)
                 else "not on PATH (or set $%s)" % env_name)
        raise Failure("%s not found: %s; install Debian's %s. The Godot 3 test cannot run, and a test that cannot "
                      "run fails" % (default, where, {"godot3": "godot3", "xvfb-run": "xvfb"}[default]))
    return path


def reference(lcsn, asset, proj, tag, w, h, origin, scale):
    """lcsn render --reference of the region: (value, gradient x, gradient y) lists, row-major."""
    common = ["--size", "%dx%d" % (w, h), "--origin=%s" % origin, "--scale", repr(scale), "--reference", "--bits", "32"]
    value, gradient = (os.path.join(proj, "ref_%s_%s.tif" % (tag, c)) for c in ("value", "gradient"))
    run([lcsn, "render", asset, "-o", value] + common, "lcsn render")
    run([lcsn, "render", asset, "-o", gradient, "--channel", "gradient"] + common, "lcsn render")
    _, _, _, v = read_tiff_float(value)
    _, _, ch, g = read_tiff_float(gradient)
    return list(v), [g[ch * k] for k in range(w * h)], [g[ch * k + 1] for k in range(w * h)]


def decode_readback(raw, w, h):
    """Godot's float32 results from readback.rgba8 (layout in readback.shader.in)."""
    if len(raw) != 16 * w * h:
        raise Failure("readback.rgba8: %d bytes, expected %d" % (len(raw), 16 * w * h))
    v, gx, gy = [], [], []
    for k in range(w * h):
        s = raw[16 * k:16 * k + 16]  # the sample's 4 pixels, RGBA each
        v.append(struct.unpack("<f", bytes([s[0], s[1], s[2], s[4]]))[0])
        gx.append(struct.unpack("<f", bytes([s[8], s[9], s[10], s[5]]))[0])
        gy.append(struct.unpack("<f", bytes([s[12], s[13], s[14], s[6]]))[0])
    return v, gx, gy


def max_error(a, b):
    """max |a - b| and its index; NaN counts as infinite."""
    worst, at = 0.0, 0
    for k, (x, y) in enumerate(zip(a, b)):
        e = abs(x - y)
        if e != e:
            e = float("inf")
        if e > worst:
            worst, at = e, k
    return worst, at


def compare(godot, ref, amplitude, w):
    """(passed, report lines): value within 1e-4 x 6 x amplitude, gradient within 1e-4 x its range."""
    tol_v = 1e-4 * 6.0 * amplitude
    g_all = ref[1] + ref[2]
    tol_g = 1e-4 * (max(g_all) - min(g_all))
    ev, kv = max_error(godot[0], ref[0])
    eg = max(max_error(godot[1], ref[1])[0], max_error(godot[2], ref[2])[0])
    lines = ["  value    max |godot - lcsn render| = %.3g (tolerance %.3g), worst at pixel (%d, %d): %.9g vs %.9g"
             % (ev, tol_v, kv % w, kv // w, godot[0][kv], ref[0][kv]),
             "  gradient max |godot - lcsn render| = %.3g (tolerance %.3g = 1e-4 x range %.4g)" % (eg, tol_g, tol_g / 1e-4)]
    return ev <= tol_v and eg <= tol_g, lines


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--lcsn", required=True)
    ap.add_argument("--asset", required=True)
    ap.add_argument("--work", required=True, help="scratch folder (recreated): the Godot project")
    ap.add_argument("--size", default="64x64")
    ap.add_argument("--origin", default="0,0")
    ap.add_argument("--scale", type=float, default=0.125)
    ap.add_argument("--pack-shader", action="store_true", help="also run lcsn pack's NAME.godot3.shader on a 3D quad")
    ap.add_argument("--specialized", action="store_true",
                    help="render through lcsn pack's specialised NAME.godot3.glsl instead of the addon's generic library")
    ap.add_argument("--also-wrong-seed", action="store_true",
                    help="also compare with the asset at seed + 1, which must FAIL the tolerance")
    a = ap.parse_args(argv)
    godot = program("LCSN_GODOT3", "godot3")
    xvfb = program("LCSN_XVFB_RUN", "xvfb-run")
    w, h = (int(x) for x in a.size.split("x"))
    name = os.path.basename(a.asset).replace(".lcsn.json", "")

    proj = os.path.abspath(a.work)
    shutil.rmtree(proj, ignore_errors=True)
    os.makedirs(os.path.join(proj, "addons"))
    shutil.copytree(ADDON, os.path.join(proj, "addons", "lcsn"))
    for f in ("render.gd", "readback.shader.in"):
        shutil.copy(os.path.join(HERE, f), proj)
    with open(os.path.join(proj, "project.godot"), "w") as f:
        f.write('config_version=4\n\n[application]\nconfig/name="lcsn_godot3_test"\n\n'
                '[rendering]\nquality/driver/driver_name="GLES3"\nquality/driver/fallback_to_gles2=false\n')

    run([a.lcsn, "pack", a.asset, "-o", os.path.join(proj, "lcsn_data"), "--format", "godot3"], "lcsn pack")
    if a.specialized:  # the asset's specialised library in place of the addon's generic copy
        shutil.copy(os.path.join(proj, "lcsn_data", name + ".godot3.glsl"), os.path.join(proj, "addons", "lcsn", "lcsn.godot3.glsl"))
    with open(os.path.join(proj, "lcsn_test.json"), "w") as f:
        json.dump({"width": w, "height": h, "origin": [float(x) for x in a.origin.split(",")], "scale": a.scale,
                   "data": "res://lcsn_data/%s.tex.f32" % name,
                   "pack_shader": "res://lcsn_data/%s.godot3.shader" % name if a.pack_shader else ""}, f)

    env = dict(os.environ, LC_ALL="C", LANG="C")  # the locale NOISE expects
    log, seconds = run([xvfb, "-a", godot, "--video-driver", "GLES3", "--path", proj, "-s", "render.gd"],
                       "godot3", timeout=150, env=env)
    with open(os.path.join(proj, "godot.log"), "w") as f:
        f.write(log)
    errors = engine_errors(log)
    if errors:  # (a shader error comes with the whole shader listed: only the error lines here)
        raise Failure("godot3 reported errors (full log: %s/godot.log):\n%s" % (proj, "\n".join(errors)))
    if "LCSN_GODOT3_DONE" not in log:
        raise Failure("godot3 did not finish render.gd (full log: %s/godot.log); its end:\n%s" % (
            proj, "\n".join(log.split("\n")[-40:])))
    print("%s: %dx%d samples at origin %s, scale %g; godot3 ran %.1f s" % (name, w, h, a.origin, a.scale, seconds))

    model = json.load(open(a.asset))
    amplitude = abs(model.get("output", {}).get("amplitude", 1.0 / 6.0))
    got = decode_readback(open(os.path.join(proj, "readback.rgba8"), "rb").read(), w, h)
    ok, lines = compare(got, reference(a.lcsn, a.asset, proj, "asset", w, h, a.origin, a.scale), amplitude, w)
    print("\n".join(lines))
    if not ok:
        raise Failure("Godot 3's render differs from lcsn render beyond the tolerance (project: %s)" % proj)

    if a.also_wrong_seed:  # the comparison can fail: the same render against another realisation
        model["seed"] = (model.get("seed", 1) + 1) % (1 << 32)
        wrong = os.path.join(proj, "wrong-seed.lcsn.json")
        json.dump(model, open(wrong, "w"))
        bad, lines = compare(got, reference(a.lcsn, wrong, proj, "wrong_seed", w, h, a.origin, a.scale), amplitude, w)
        print("  against the asset at seed %d:\n" % model["seed"] + "\n".join("  " + l for l in lines))
        if bad:
            raise Failure("a reference with the wrong seed matched Godot's render: the check cannot fail")

    if a.pack_shader:  # the spatial shaders ran: each lit quad shows a pattern, not one colour
        for image, what in (("pack_shader", name + ".godot3.shader"), ("example_shader", "example_spatial.shader.in")):
            raw = open(os.path.join(proj, image + ".rgba8"), "rb").read()
            centre = [raw[4 * (y * 64 + x) + 1] for y in range(24, 40) for x in range(24, 40)]
            print("  %s on a 3D quad: green %d..%d over the centre 16 x 16 pixels (%s.png)" % (
                what, min(centre), max(centre), image))
            if max(centre) - min(centre) < 16:
                raise Failure("%s rendered a flat quad (%s/%s.png)" % (what, proj, image))
    return 0


def self_test():
    """The log filter drops only the known lines: ctest integrations.godot3.log_filter."""
    first = FIRST_RUN[0]
    cases = [(first + "\n   At: core/os/dir_access.cpp:185.\n" + BANNER + "2.3\n" + "\n".join(NOISE), []),
             (BANNER + "2.3\n" + first, [first]),                       # after the banner: a real error
             (first + "2", [first + "2"]),                               # not the exact text
             ("ERROR: get_language_code: Invalid locale 'de'.", ["ERROR: get_language_code: Invalid locale 'de'."]),
             ("SHADER ERROR: x", ["SHADER ERROR: x"]), ("Compile failed", ["Compile failed"])]
    for log, want in cases:
        got = engine_errors(log)
        if got != want:
            raise Failure("log filter: %r gives %r, expected %r" % (log, got, want))
    print("log filter: %d cases as expected" % len(cases))
    return 0


if __name__ == "__main__":
    if sys.argv[1:] == ["--self-test"]:
        sys.exit(self_test())
    try:
        sys.exit(main(sys.argv[1:]))
    except Failure as e:
        print("godot3 test: FAIL: %s" % e, file=sys.stderr)
        sys.exit(1)
