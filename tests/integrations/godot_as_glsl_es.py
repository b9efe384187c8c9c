#!/usr/bin/env python3
"""CI approximation for the Godot example shaders (no Godot here): inline the addon's include,
drop `shader_type` and the uniform hints / defaults, declare the few Godot built-ins the examples
use, and compile the result as GLSL ES 3.00 fragment shader with glslangValidator. This catches
type errors, missing conversions and wrong library calls; it is NOT Godot's own parser (the
real-Godot test comes with the next part of issue 5).

usage: godot_as_glsl_es.py GLSLANG ADDON_DIR OUT_DIR SHADER.gdshader...
A missing glslangValidator is a failure."""
import os
import re
import subprocess
import sys

PRELUDE = """#version 300 es
precision highp float;
precision highp int;
precision highp sampler2D;
out vec4 lcsn_test_out;
in vec2 UV;
uniform sampler2D TEXTURE;
"""
# Godot fragment() outputs, as locals.
BUILTINS = ("vec3 ALBEDO = vec3(0.0, 0.0, 0.0); float ROUGHNESS = 1.0; vec3 NORMAL_MAP = vec3(0.5, 0.5, 1.0);"
            " float NORMAL_MAP_DEPTH = 1.0; vec4 COLOR = vec4(1.0, 1.0, 1.0, 1.0); vec3 EMISSION = vec3(0.0);\n")
EPILOGUE = "    lcsn_test_out = vec4(ALBEDO + NORMAL_MAP + EMISSION, ROUGHNESS + NORMAL_MAP_DEPTH) + COLOR;\n}\n"


def convert(src, include_text):
    src = src.replace('#include "res://addons/lcsn/lcsn.gdshaderinc"', include_text)
    if re.search(r"^\s*#include", src, flags=re.M):
        raise ValueError("an include other than res://addons/lcsn/lcsn.gdshaderinc")
    src = re.sub(r"^shader_type \w+;", "", src, flags=re.M)
    # uniform T name : hints = default;  ->  uniform T name;   (line-anchored: comments stay intact)
    src = re.sub(r"^(uniform [^;:=\n]+?)\s*(:[^;=\n]+)?(=[^;\n]+)?;", lambda m: m.group(1) + ";", src, flags=re.M)
    head, sep, body = src.partition("void fragment() {")
    if not sep:
        raise ValueError("no `void fragment() {`")
    end = body.rstrip().rfind("}")
    return PRELUDE + head + "void main() {\n" + BUILTINS + body[:end] + EPILOGUE


def main():
    glslang, addon, out_dir = sys.argv[1:4]
    glslang = os.environ.get("LCSN_GLSLANG") or glslang
    if not glslang or glslang.endswith("NOTFOUND") or not os.path.exists(glslang):
        print(f"glslangValidator not found ({glslang!r}): install glslang-tools or set LCSN_GLSLANG; this test does not skip")
        return 1
    os.makedirs(out_dir, exist_ok=True)
    with open(os.path.join(addon, "lcsn.gdshaderinc"), encoding="utf-8") as f:
        include_text = f.read()
    failed = 0
    for shader in sys.argv[4:]:
        with open(shader, encoding="utf-8") as f:
            text = convert(f.read(), include_text)
        out = os.path.join(out_dir, os.path.basename(shader) + ".frag")
        with open(out, "w", encoding="utf-8") as f:
            f.write(text)
        r = subprocess.run([glslang, out], capture_output=True, text=True)
        ok = r.returncode == 0
        print(("OK   " if ok else "FAIL ") + shader + " (as GLSL ES 3.00: " + out + ")")
        if not ok:
            print(r.stdout + r.stderr)
            failed += 1
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
