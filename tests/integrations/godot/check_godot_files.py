#!/usr/bin/env python3
"""The Godot 4 addon's and demo's files, read by real Godot-format parsers (no Godot runs here):

  scripts   every .gd parsed by gdtoolkit's GDScript 4 parser and linted by gdlint (its default
            rules); the addon's plugin scripts and the demo use no global class name (preload);
            every preload()/load() of a res:// path names a file that exists
  resources every .tres / .tscn parsed by godot_parser, then checked: format=3, load_steps is the
            resource count + 1, every ExtResource / SubResource reference has its section, every
            ext_resource path exists, node parents exist; an ImageTexture's Image holds
            width x height x 16 bytes (RGBAFloat) with mipmaps off; a ShaderMaterial's lcsn_data is a
            PackedFloat32Array of 4 N floats with N <= its shader's LCSN_DATA_SIZE
  project   project.godot's main scene and enabled plugins exist; plugin.cfg names its script

    check_godot_files.py [--lcsn LCSN_BINARY EXAMPLES_DIR] PATH...

PATH: files or folders (searched for .gd, .tres, .tscn, project.godot, plugin.cfg). res:// is
the folder holding project.godot above a file, else the addon layout (res://addons/lcsn/ =
integrations/godot/addons/lcsn/). With --lcsn, `lcsn pack --format godot-project` output for an
example is checked too (the files lcsn writes for users). Exit 1 naming file and problem.
"""
import json
import os
import re
import subprocess
import sys
import tempfile

from gdtoolkit.linter import DEFAULT_CONFIG, lint_code
from gdtoolkit.parser import parser as gd_parser
import godot_parser
from godot_parser.objects import ExtResource, GDObject, SubResource

HERE = os.path.dirname(os.path.abspath(__file__))
# The packed layout's version, from the one schema (shaderlib/src/layout.json).
with open(os.path.join(HERE, "..", "..", "..", "shaderlib", "src", "layout.json")) as _f:
    LAYOUT_VERSION = int(json.load(_f)["version"])
ADDON = os.path.normpath(os.path.join(HERE, "../../../integrations/godot/addons/lcsn"))
# Scripts that must not use the global class name LcsnLoader (resolved late on a first open).
NO_GLOBAL_CLASS = {"lcsn_plugin.gd", "lcsn_import_plugin.gd", "main.gd"}

problems = []


def problem(path, msg):
    problems.append(f"{path}: {msg}")


def res_root(path):
    d = os.path.dirname(os.path.abspath(path))
    while True:
        if os.path.isfile(os.path.join(d, "project.godot")):
            return d
        parent = os.path.dirname(d)
        if parent == d:
            return None
        d = parent


def res_to_file(res, path):
    """The file a res:// path names, seen from `path`."""
    root = res_root(path)
    rel = res[len("res://"):]
    if root:
        return os.path.join(root, rel)
    if rel.startswith("addons/lcsn/"):
        return os.path.join(ADDON, rel[len("addons/lcsn/"):])
    return None


def check_script(path):
    text = open(path, encoding="utf-8").read()
    try:
        tree = gd_parser.parse(text)
    except Exception as e:  # gdtoolkit raises lark errors with the line and column
        problem(path, f"GDScript parse error: {e}")
        return
    for p in lint_code(text, DEFAULT_CONFIG):
        problem(path, f"line {p.line}: gdlint {p.name}: {p.description}")
    if os.path.basename(path) in NO_GLOBAL_CLASS:
        names = {t.value for t in tree.scan_values(lambda v: getattr(v, "type", None) == "NAME")}
        if "LcsnLoader" in names:
            problem(path, "uses the global class name LcsnLoader: preload the script instead")
    code = "\n".join(line for line in text.splitlines() if not line.lstrip().startswith("#"))
    for res in re.findall(r'(?:preload|load)\("(res://[^"]+)"\)', code):
        f = res_to_file(res, path)
        if f is None or not os.path.exists(f):
            problem(path, f"{res}: no such file ({f})")


def shader_code_of(path, sections, material):
    """(code, where) of a ShaderMaterial's shader: an embedded sub_resource or an ext_resource file."""
    ref = material.get("shader")
    if isinstance(ref, SubResource):
        for s in sections:
            if s.header.name == "sub_resource" and s.header.attributes.get("id") == ref.id:
                return s.get("code", ""), f"{path} (embedded shader)"
    if isinstance(ref, ExtResource):
        for s in sections:
            if s.header.name == "ext_resource" and s.header.attributes.get("id") == ref.id:
                f = res_to_file(s.header.attributes.get("path", ""), path)
                if f and os.path.exists(f):
                    return open(f, encoding="utf-8").read(), f
    return None, None


def walk_values(v):
    yield v
    if isinstance(v, dict):
        for x in v.values():
            yield from walk_values(x)
    elif isinstance(v, (list, tuple)):
        for x in v:
            yield from walk_values(x)
    elif isinstance(v, GDObject):
        for x in v.args:
            yield from walk_values(x)


def check_resource(path):
    try:
        res = godot_parser.load(path)
    except Exception as e:
        problem(path, f"Godot resource parse error: {e}")
        return
    sections = res.get_sections()
    head = sections[0].header
    if head.name not in ("gd_resource", "gd_scene"):
        problem(path, f"first section is [{head.name}], expected gd_resource or gd_scene")
        return
    if head.attributes.get("format") != 3:
        problem(path, f"format={head.attributes.get('format')}, expected 3 (Godot 4)")
    ext = {s.header.attributes.get("id"): s for s in sections if s.header.name == "ext_resource"}
    sub = {s.header.attributes.get("id"): s for s in sections if s.header.name == "sub_resource"}
    steps = head.attributes.get("load_steps")
    if steps is not None and steps != len(ext) + len(sub) + 1:
        problem(path, f"load_steps={steps}, expected {len(ext) + len(sub) + 1} ({len(ext)} ext + {len(sub)} sub + 1)")
    for i, s in ext.items():
        f = res_to_file(s.header.attributes.get("path", ""), path)
        if f is None or not os.path.exists(f):
            problem(path, f"ext_resource {i}: {s.header.attributes.get('path')} does not exist ({f})")
    for s in sections:
        for v in walk_values(dict(s.properties)):
            if isinstance(v, ExtResource) and v.id not in ext:
                problem(path, f"[{s.header.name}] refers to ExtResource(\"{v.id}\"), which is not declared")
            if isinstance(v, SubResource) and v.id not in sub:
                problem(path, f"[{s.header.name}] refers to SubResource(\"{v.id}\"), which is not declared")
    # Scenes: one root, parents exist.
    nodes = [s for s in sections if s.header.name == "node"]
    if head.name == "gd_scene":
        roots = [n for n in nodes if "parent" not in n.header.attributes]
        if len(roots) != 1:
            problem(path, f"{len(roots)} root nodes, expected 1")
        paths = {"."}
        for n in nodes:
            parent = n.header.attributes.get("parent")
            if parent is None:
                continue
            if parent not in paths:
                problem(path, f"node {n.header.attributes.get('name')}: parent {parent} not found")
            paths.add(n.header.attributes["name"] if parent == "." else f"{parent}/{n.header.attributes['name']}")
    # Typed contents.
    main = next((s for s in sections if s.header.name == "resource"), None)
    for s in list(sub.values()) + ([main] if main is not None else []):
        kind = s.header.attributes.get("type") if s is not main else head.attributes.get("type")
        props = dict(s.properties)
        if kind == "Image":
            d = props.get("data", {})
            data = d.get("data")
            if d.get("format") != "RGBAFloat" or d.get("mipmaps") is not False:
                problem(path, f"Image {s.header.attributes.get('id')}: format {d.get('format')}, mipmaps {d.get('mipmaps')}: expected RGBAFloat without mipmaps")
            elif not (isinstance(data, GDObject) and data.name == "PackedByteArray"):
                problem(path, "Image data is not a PackedByteArray")
            elif len(data.args) != d.get("width", 0) * d.get("height", 0) * 16 or d.get("width") != 256:
                problem(path, f"Image: {len(data.args)} bytes for {d.get('width')} x {d.get('height')} RGBAFloat (expected 256 wide, 16 bytes a texel)")
            elif any(not (0 <= b <= 255) for b in data.args):
                problem(path, "Image data: a byte outside 0..255")
        if kind == "ShaderMaterial":
            if "shader" not in props:
                problem(path, f"ShaderMaterial {s.header.attributes.get('id', '(resource)')}: no shader")
                continue
            code, where = shader_code_of(path, sections, props)
            if code is None:
                problem(path, "ShaderMaterial: its shader cannot be found")
                continue
            if not re.search(r"^shader_type (spatial|canvas_item|particles|sky|fog);", code, re.M):
                problem(where, "no shader_type line")
            for inc in re.findall(r'#include "(res://[^"]+)"', code):
                f = res_to_file(inc, path)
                if f is None or not os.path.exists(f):
                    problem(where, f"#include {inc}: no such file")
            data = props.get("shader_parameter/lcsn_data")
            if data is not None:
                if not (isinstance(data, GDObject) and data.name == "PackedFloat32Array"):
                    problem(path, "shader_parameter/lcsn_data is not a PackedFloat32Array (Godot 4.0-4.2 read an untyped Array of Vector4 as zeros)")
                elif len(data.args) % 4 or not data.args:
                    problem(path, f"shader_parameter/lcsn_data: {len(data.args)} floats, not 4 per vec4")
                else:
                    m = re.search(r"^#define LCSN_DATA_SIZE (\d+)", code, re.M)
                    if not m or int(m.group(1)) < len(data.args) // 4:
                        problem(path, f"shader_parameter/lcsn_data: {len(data.args) // 4} vec4 but the shader's LCSN_DATA_SIZE is {m.group(1) if m else 'unset'}")
                    elif int(data.args[0]) != LAYOUT_VERSION:
                        problem(path, f"shader_parameter/lcsn_data: layout version {data.args[0]}, expected {LAYOUT_VERSION}")


def check_project(path):
    root = os.path.dirname(path)
    text = open(path, encoding="utf-8").read()
    m = re.search(r'^run/main_scene="(res://[^"]+)"', text, re.M)
    if not m or not os.path.exists(os.path.join(root, m.group(1)[6:])):
        problem(path, f"run/main_scene {m.group(1) if m else '(none)'} does not exist")
    m = re.search(r'^enabled=PackedStringArray\(([^)]*)\)', text, re.M)
    for cfg in re.findall(r'"(res://[^"]+)"', m.group(1) if m else ""):
        if not os.path.exists(os.path.join(root, cfg[6:])):
            problem(path, f"enabled plugin {cfg} does not exist")


def check_plugin_cfg(path):
    text = open(path, encoding="utf-8").read()
    m = re.search(r'^script="([^"]+)"', text, re.M)
    if not m or not os.path.exists(os.path.join(os.path.dirname(path), m.group(1))):
        problem(path, f"script {m.group(1) if m else '(none)'} does not exist beside it")
    for key in ("name", "description", "author", "version"):
        if not re.search(rf'^{key}="[^"]+"', text, re.M):
            problem(path, f"no {key}")


def check(path, counts):
    base = os.path.basename(path)
    if base.endswith(".gd"):
        check_script(path)
        counts["scripts"] += 1
    elif base.endswith((".tres", ".tscn")):
        check_resource(path)
        counts["resources"] += 1
    elif base == "project.godot":
        check_project(path)
        counts["projects"] += 1
    elif base == "plugin.cfg":
        check_plugin_cfg(path)
        counts["plugins"] += 1


# Broken files the checks must reject (so a pass means something): written to a temporary folder.
BROKEN = {
    "parse_error.gd": "extends Node\nfunc f(:\n\tpass\n",
    "global_class.gd": "extends Node\n\n\nfunc _ready() -> void:\n\tLcsnLoader.apply(null, \"x\")\n",
    "bad_steps.tres": "[gd_resource type=\"ImageTexture\" load_steps=5 format=3]\n\n[resource]\n",
    "untyped_array.material.tres": (
        "[gd_resource type=\"ShaderMaterial\" load_steps=2 format=3]\n\n"
        "[sub_resource type=\"Shader\" id=\"S\"]\ncode = \"shader_type spatial;\\n#define LCSN_DATA_SIZE 4\\n\"\n\n"
        "[resource]\nshader = SubResource(\"S\")\nshader_parameter/lcsn_data = [Vector4(1, 1, 1, 0)]\n"),
    "short_image.tres": (
        "[gd_resource type=\"ImageTexture\" load_steps=2 format=3]\n\n[sub_resource type=\"Image\" id=\"I\"]\n"
        "data = {\n\"data\": PackedByteArray(0, 0, 128, 63),\n\"format\": \"RGBAFloat\",\n\"height\": 1,\n"
        "\"mipmaps\": false,\n\"width\": 256\n}\n\n[resource]\nimage = SubResource(\"I\")\n"),
}


def self_test():
    """Each broken file must give at least one problem; returns the names that did not."""
    global problems
    missed = []
    with tempfile.TemporaryDirectory(prefix="lcsn-godot-broken-") as tmp:
        counts = {"scripts": 0, "resources": 0, "projects": 0, "plugins": 0}
        for name, text in BROKEN.items():
            f = os.path.join(tmp, name if name != "global_class.gd" else "main.gd")
            open(f, "w").write(text)
            before = len(problems)
            check(f, counts)
            if len(problems) == before:
                missed.append(name)
            del problems[before:]
    return missed


def main(argv):
    missed = self_test()
    if missed:
        print(f"FAIL the checks accept broken files: {missed}")
        return 1
    print(f"self-test: all {len(BROKEN)} broken files rejected")
    lcsn = examples = None
    if argv[:1] == ["--lcsn"]:
        lcsn, examples, argv = argv[1], argv[2], argv[3:]
    counts = {"scripts": 0, "resources": 0, "projects": 0, "plugins": 0}
    for p in argv:
        if os.path.isdir(p):
            for d, dirs, files in os.walk(p, followlinks=False):
                dirs[:] = sorted(x for x in dirs if not x.startswith(".") and x != "node_modules")
                for f in sorted(files):
                    check(os.path.join(d, f), counts)
        elif os.path.exists(p):
            check(p, counts)
        else:
            problem(p, "no such file or folder")
    if lcsn:
        # lcsn pack's Godot output, as a user gets it, inside a project that has the addon.
        with tempfile.TemporaryDirectory(prefix="lcsn-godot-files-") as tmp:
            os.symlink(os.path.dirname(ADDON), os.path.join(tmp, "addons"))
            open(os.path.join(tmp, "project.godot"), "w").write("config_version=5\n")
            out = os.path.join(tmp, "lcsn_data")
            asset = os.path.join(examples, "fig6-fabric-weave.lcsn.json")
            r = subprocess.run([lcsn, "pack", asset, "-o", out, "--format", "godot-project"], capture_output=True, text=True)
            if r.returncode != 0:
                problem(asset, f"lcsn pack --format godot-project failed ({r.returncode}): {r.stderr.strip()}")
            else:
                written = sorted(os.listdir(out))
                if any(f.endswith(".exr") for f in written):
                    problem(out, f"an EXR inside a Godot project: {written}")
                for f in written:
                    check(os.path.join(out, f), counts)
            r = subprocess.run([lcsn, "pack", asset, "-o", out, "--format", "texture"], capture_output=True, text=True)
            if r.returncode != 0 or any(f.endswith(".exr") for f in os.listdir(out)):
                problem(out, f"lcsn pack --format texture inside a Godot project: exit {r.returncode}, files {sorted(os.listdir(out))} (expected no EXR)")
    print(f"checked {counts['scripts']} GDScript files, {counts['resources']} resources, "
          f"{counts['projects']} project.godot, {counts['plugins']} plugin.cfg")
    if not all(counts[k] for k in ("scripts", "resources")):
        problem("check_godot_files.py", f"nothing to check in {argv} ({counts})")
    for p in problems:
        print(f"FAIL {p}")
    if problems:
        return 1
    print("PASS")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
