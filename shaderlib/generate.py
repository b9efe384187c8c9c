#!/usr/bin/env python3
"""Generates the lcsn shader library's dialects from its one canonical source.

    python3 shaderlib/generate.py            # rewrite every generated file in place (list below)
    python3 shaderlib/generate.py --check    # regenerate in memory, fail on any difference (a ctest)
    python3 shaderlib/generate.py --out DIR  # write DIR/shaderlib/glsl/lcsn.glsl ... instead
    python3 shaderlib/generate.py --cpp FILE # the GLSL dialect as C++ for tests/gpu (not shipped)

Generated files: shaderlib/{glsl,hlsl,godot,godot3}/ (the dialects), authoring/include/lcsn/gpu_layout.hpp
(the packer's layout constants) and the layout section of docs/shaderlib.md (between its markers).

Sources: shaderlib/src/layout.json, the ONE schema of the packed data and its enum values, and
shaderlib/src/lcsn.lcsl, written in a subset of GLSL ES 3.00 that maps 1:1 onto every
dialect (see docs/shaderlib.md, "The canonical source"), plus these generator directives, each on a
line of its own:

    //@if D...  / //@elif D... / //@else / //@endif   keep lines for dialects D (glsl es hlsl godot godot3)
    //@template NAME ... //@endtemplate              a block with $L placeholders, emitted only by
    //@expand NAME L=V                               ... this: the block with $L replaced by V
    //@banner                                        dropped (marks the start of the file banner)
    //@schema constants | bounds                     the layout.json constants / LCSN_MAX_* defaults

and two tokens: $GUARD (the dialect's include-guard suffix) and LCSN_LOOP (HLSL: [loop]; others:
nothing). The generator also lints the source: no overloading, public names prefixed, no splat
constructors (HLSL has none), no ternaries, no identifiers reserved in any dialect.

The Godot 3 file is flattened after translation (flatten_godot3): #if/#ifdef/#ifndef resolved and
macros substituted (Godot 3 has no preprocessor), structs expanded into one variable per field (no
structs in Godot 3.2), and uint literals written uint(N) (Godot 3.2 reads 16u as an int).

Standard library only; deterministic output (the generated files are committed and checked).
"""

import argparse
import difflib
import os
import re
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.join(HERE, "src", "lcsn.lcsl")

# dialect -> (output path relative to shaderlib/, include-guard suffix, description)
DIALECTS = {
    "glsl": ("glsl/lcsn.glsl", "GLSL", "GLSL 3.30+ (desktop)"),
    "es": ("glsl/lcsn_es.glsl", "GLSL_ES", "GLSL ES 3.00"),
    "hlsl": ("hlsl/lcsn.hlsl", "HLSL", "HLSL (Shader Model 5+)"),
    "godot": ("godot/lcsn.gdshaderinc", "GODOT", "Godot 4 shading language"),
    "godot3": ("godot3/lcsn.godot3.glsl", "GODOT3", "Godot 3 shading language, flattened (no preprocessor)"),
}

# Godot 3 has no preprocessor: its file is the source with every #if resolved and every macro
# replaced by its value. The values are the defaults of the source's own #ifndef blocks (the one
# place options are defined), except these, which Godot 3 forces: no uniform arrays (so the data
# texture is the only path) and no way to define lcsn_fetch before a pasted library.
GODOT3_FORCED = {"LCSN_DATA_TEXTURE": "1", "LCSN_FETCH_CUSTOM": "0"}

# GLSL -> HLSL: types (translated in code and comments, so the prose reads right) ...
HLSL_TYPES = {
    "vec2": "float2", "vec3": "float3", "vec4": "float4",
    "ivec2": "int2", "ivec3": "int3", "ivec4": "int4",
    "uvec2": "uint2", "uvec3": "uint3", "uvec4": "uint4",
    "bvec2": "bool2", "bvec3": "bool3", "bvec4": "bool4",
}
# ... and built-in functions (code only).
HLSL_FUNCS = {"mix": "lerp", "fract": "frac", "inversesqrt": "rsqrt", "dFdx": "ddx", "dFdy": "ddy",
              "floatBitsToInt": "asint"}

# Identifiers the source must not use: keywords or built-ins of one dialect or another (a name that
# is fine in GLSL can be reserved in HLSL or Godot, and shadowing a built-in confuses Godot's parser).
RESERVED = set("""
    sample line point triangle lineadj triangleadj linear centroid nointerpolation noperspective precise
    export extern shared groupshared snorm unorm static volatile vector matrix string pass technique texture
    sampler packoffset compile typedef tbuffer Buffer half dword double min16float filter
    input output common partition active asm class union enum template this resource goto inline noinline
    public long short fixed unsigned superp sizeof cast namespace using interface external patch subroutine
    varying attribute instance global render_mode shader_type group_uniforms
    step sign length distance mod round trunc frac lerp saturate rsqrt exp2 log2 pow fma ldexp frexp
    dot cross normalize reflect refract radians degrees any all not equal isnan isinf
    clip
""".split())

GLSL_KEYWORDS = set("""
    if else for while do break continue return void bool int uint float true false struct in out inout
    const highp mediump lowp precision layout uniform
""".split()) | set(HLSL_TYPES)

SPLAT_RE = re.compile(r"\b((?:[iub]?vec)[234])\s*\(([^(),]*)\)")
FUNC_DEF_RE = re.compile(r"^(?:[A-Za-z_][A-Za-z0-9_]*\s+)+([A-Za-z_][A-Za-z0-9_]*)\s*\(([^;]*)$")
IDENT_RE = re.compile(r"\b[A-Za-z_][A-Za-z0-9_]*\b")
HEX_U_RE = re.compile(r"\b0x([0-9a-fA-F]+)u\b")


class GenError(Exception):
    pass


def split_comment(line):
    """(code, comment) of a line; comments are // only (the lint rejects /* */)."""
    i = line.find("//")
    return (line, "") if i < 0 else (line[:i], line[i:])


def lint(lines):
    """Checks the canonical source; returns a list of 'lcsn.lcsl:N: message'."""
    errors = []
    defined = {}
    for n, raw in enumerate(lines, 1):
        if raw.startswith("//@"):
            continue
        code, _ = split_comment(raw)
        where = "lcsn.lcsl:%d: " % n
        if "/*" in raw or "*/" in raw:
            errors.append(where + "block comments are not allowed (use //)")
        if "?" in code:
            errors.append(where + "no ternary operator (write an if)")
        for m in SPLAT_RE.finditer(code):
            errors.append(where + "splat constructor %s(%s): HLSL has none, write every component" % (m.group(1), m.group(2)))
        stripped = code.strip()
        if stripped.startswith("#define"):
            name = stripped.split()[1].split("(")[0]
            if not name.startswith("LCSN_"):
                errors.append(where + "macro %s must start with LCSN_" % name)
            continue
        if stripped.startswith("#"):
            continue
        for ident in IDENT_RE.findall(code):
            if "__" in ident:
                errors.append(where + "identifier %s: double underscores are reserved in GLSL" % ident)
            if ident in RESERVED:
                errors.append(where + "identifier %s is reserved or a built-in in some dialect" % ident)
        if stripped.startswith("uniform ") or stripped.startswith("struct "):
            name = [t for t in IDENT_RE.findall(stripped) if t not in GLSL_KEYWORDS and t not in (
                "sampler2D", "Texture2D", "float4")][0]
            if not name.startswith("lcsn_"):
                errors.append(where + "global %s must start with lcsn_" % name)
        if not raw.startswith((" ", "\t")):
            m = FUNC_DEF_RE.match(code.rstrip())
            if m and not stripped.startswith(("return", "else")):
                name = m.group(1)
                if not name.startswith("lcsn_"):
                    errors.append(where + "function %s must start with lcsn_" % name)
                # One definition per name per dialect branch: the same name may appear once per
                # //@if branch (e.g. lcsn_fetch), never twice in one dialect.
                defined.setdefault(name, []).append(n)
    return errors, defined


def select_dialect(lines, dialect):
    """Applies //@if blocks; returns [(source_line_number, text)]."""
    out = []
    stack = []  # each: [this_branch_active, any_branch_taken, parent_active]
    active = True
    for n, line in enumerate(lines, 1):
        s = line.strip()
        if s.startswith("//@if "):
            want = s.split()[1:]
            stack.append([dialect in want, dialect in want, active])
            active = active and dialect in want
            continue
        if s.startswith("//@elif "):
            if not stack:
                raise GenError("lcsn.lcsl:%d: //@elif without //@if" % n)
            want = s.split()[1:]
            top = stack[-1]
            top[0] = (not top[1]) and dialect in want
            top[1] = top[1] or top[0]
            active = top[2] and top[0]
            continue
        if s == "//@else":
            top = stack[-1]
            top[0] = not top[1]
            top[1] = True
            active = top[2] and top[0]
            continue
        if s == "//@endif":
            if not stack:
                raise GenError("lcsn.lcsl:%d: //@endif without //@if" % n)
            active = stack.pop()[2]
            continue
        if active:
            out.append((n, line))
    if stack:
        raise GenError("lcsn.lcsl: unterminated //@if")
    return out


def expand_templates(numbered, schema=None):
    templates = {}
    out = []
    current = None
    for n, line in numbered:
        s = line.strip()
        if s.startswith("//@template "):
            current = s.split()[1]
            templates[current] = []
            continue
        if s == "//@endtemplate":
            current = None
            continue
        if current is not None:
            templates[current].append((n, line))
            continue
        if s.startswith("//@expand "):
            parts = s.split()
            name, args = parts[1], dict(a.split("=", 1) for a in parts[2:])
            if name not in templates:
                raise GenError("lcsn.lcsl:%d: //@expand of unknown template %s" % (n, name))
            out.append((n, "// ---- template %s expanded with %s ----" % (name, ", ".join("%s=%s" % kv for kv in sorted(args.items())))))
            for tn, tl in templates[name]:
                for k, v in args.items():
                    tl = tl.replace("$" + k, v)
                if "$" in split_comment(tl)[0]:
                    raise GenError("lcsn.lcsl:%d: unexpanded placeholder in %r" % (tn, tl))
                out.append((tn, tl))
            continue
        if s == "//@banner":
            continue
        if s.startswith("//@schema "):
            for text in schema_lines(schema or load_schema(), s.split()[1], "lcsn.lcsl:%d" % n):
                out.append((n, text))
            continue
        out.append((n, line))
    return out


# ---- The packed-layout schema (shaderlib/src/layout.json) ---------------------------------------

SCHEMA = os.path.join(HERE, "src", "layout.json")
REPO = os.path.dirname(HERE)
LAYOUT_HEADER = "authoring/include/lcsn/gpu_layout.hpp"     # repository-relative
DOCS = "docs/shaderlib.md"
DOCS_BEGIN = "<!-- BEGIN generated by shaderlib/generate.py from shaderlib/src/layout.json: do not edit -->"
DOCS_END = "<!-- END generated layout -->"


def load_schema():
    import json
    with open(SCHEMA, encoding="utf-8") as f:
        schema = json.load(f)
    seen = {}
    for name, value, _ in schema_constants(schema):
        if name in seen:
            raise GenError("layout.json: %s defined twice" % name)
        seen[name] = value
    return schema


def camel(name):
    return "".join(w.capitalize() for w in name.lower().split("_"))


def schema_constants(schema):
    """[(shader macro, value, comment)] of the layout and enums, in schema order."""
    out = [("LCSN_LAYOUT_VERSION", schema["version"], "layout version (header INFO.x; lcsn_supported checks it)")]
    for f in schema["features"]:
        out.append(("LCSN_FEATURE_" + f["name"], f["bit"], "feature bit (header INFO.w): " + f["doc"]))
    for r in schema["records"]:
        for fl in r["fields"]:
            what = fl.get("doc") or "(" + ", ".join(fl["xyzw"]) + ")"
            out.append(("LCSN_%s_%s" % (r["prefix"], fl["name"]), fl["at"], what))
        if "size" in r:
            out.append(("LCSN_%s_%s" % (r["prefix"], r["size"].get("name", "SIZE")), r["size"]["value"],
                        "vec4 per %s" % r["title"].lower()))
    for e in schema["enums"]:
        for name, value, _, doc in e["values"]:
            out.append(("LCSN_%s_%s" % (e["prefix"], name), value, "%s: %s" % (e["doc"], doc)))
    return out


def schema_lines(schema, which, where):
    """The lines a //@schema directive stands for."""
    if which == "constants":
        out = ["// Packed layout and enum values: GENERATED from shaderlib/src/layout.json (docs/shaderlib.md",
               "// section 4), the one table the packer (gpu_layout.hpp) is generated from too."]
        for name, value, doc in schema_constants(schema):
            out.append(("#define %s %d" % (name, value)).ljust(44) + " // " + doc)
        return out
    if which == "bounds":
        out = []
        for b in schema["bounds"]:
            out += ["#ifndef LCSN_MAX_" + b["name"],
                    ("#define LCSN_MAX_%s %d" % (b["name"], b["default"])).ljust(34) + " // " + b["doc"], "#endif"]
        return out
    if which == "specialization":
        out = []
        for f in schema["specialization"]:
            out += ["#ifndef LCSN_SPEC_" + f["name"],
                    ("#define LCSN_SPEC_%s -1" % f["name"]).ljust(34) + " // " + f["doc"], "#endif"]
        return out
    if which == "filtering":
        out = ["// Footprint filtering (docs/model.md section 12): GENERATED from the one copy of the constants,",
               "// authoring/include/lcsn/model.hpp namespace filtering. LCSN_FILTER_SIGMA is an option."]
        for name, value, doc in filtering_constants():
            if name == "LCSN_FILTER_SIGMA":
                out += ["#ifndef " + name, ("#define %s %s" % (name, value)).ljust(44) + " // " + doc, "#endif"]
            else:
                out.append(("#define %s %s" % (name, value)).ljust(44) + " // " + doc)
        return out
    raise GenError("%s: unknown //@schema %s" % (where, which))


MODEL_HPP = os.path.join(HERE, "..", "authoring", "include", "lcsn", "model.hpp")
FILTERING_NAMES = {"kSigma": "LCSN_FILTER_SIGMA", "kMaxAnisotropy": "LCSN_FILTER_MAX_ANISOTROPY",
                   "kFadeStart": "LCSN_FILTER_FADE_START", "kFadeEnd": "LCSN_FILTER_FADE_END",
                   "kMaxReach": "LCSN_FILTER_MAX_REACH"}
FILTERING_RE = re.compile(r"^constexpr double (k\w+) = ([0-9.]+(?:\s*/\s*[0-9.]+)?);\s*//\s*(.*)$")


def filtering_constants():
    """[(shader macro, value as a float literal, comment)] of model.hpp's namespace filtering."""
    with open(MODEL_HPP, encoding="utf-8") as f:
        text = f.read()
    b = text.find("namespace filtering {")
    e = text.find("}  // namespace filtering", b)
    if b < 0 or e < 0:
        raise GenError("%s: namespace filtering not found" % MODEL_HPP)
    out = {}
    for line in text[b:e].split("\n"):
        m = FILTERING_RE.match(line.strip())
        if m and m.group(1) in FILTERING_NAMES:
            num = [float(x) for x in m.group(2).split("/")]
            v = num[0] / num[1] if len(num) == 2 else num[0]
            out[m.group(1)] = (FILTERING_NAMES[m.group(1)], repr(v), m.group(3))
    missing = sorted(set(FILTERING_NAMES) - set(out))
    if missing:
        raise GenError("%s: namespace filtering lacks %s" % (MODEL_HPP, ", ".join(missing)))
    return [out[k] for k in FILTERING_NAMES]


def render_layout_header(schema):
    L = []
    L += ["// GENERATED FILE -- do not edit. Source: shaderlib/src/layout.json; regenerate with",
          "// `python3 shaderlib/generate.py` (the ctest shaderlib.generated_files_up_to_date fails when this file",
          "// differs). The layout of the packed GPU data (docs/shaderlib.md section 4): the same table gives the",
          "// shader library its LCSN_* constants, so packer and shader cannot disagree. Included by gpu_pack.hpp.",
          "#pragma once", "", '#include "lcsn/compiled.hpp"', "", "namespace lcsn {", "namespace gpu_layout {",
          "constexpr int kVersion = %d;          // header INFO.x; the shader checks it (lcsn_supported)" % schema["version"],
          "constexpr int kTexelsPerRow = %d;   // texture data path: vec4 i is texel (i %% %d, i / %d)" % (
              schema["texels_per_row"], schema["texels_per_row"], schema["texels_per_row"]), "",
          "// Feature bits of header INFO.w: what a texture needs from the shader's compile-time options."]
    for f in schema["features"]:
        L.append(("constexpr int %s = %d;" % (f["cpp"], f["bit"])).ljust(40) + " // " + f["doc"])
    mask = 0
    for f in schema["features"]:
        mask |= f["bit"]
    L.append(("constexpr int kFeatureMask = %d;" % mask).ljust(40) + " // every bit above: what a reader accepts")
    for r in schema["records"]:
        L += ["", "// ---- %s (%s) ----" % (r["title"], r["where"])]
        for fl in r["fields"]:
            what = fl.get("doc") or "(" + ", ".join(fl["xyzw"]) + ")"
            L.append(("constexpr int %s = %d;" % (fl["cpp"], fl["at"])).ljust(40) + " // " + what)
        if "size" in r:
            L.append(("constexpr int %s = %d;" % (r["size"]["cpp"], r["size"]["value"])).ljust(40) +
                     " // vec4 per %s" % r["title"].lower())
    L += ["", "// ---- Enum values as packed (static_asserts below tie them to the model's enums) ----"]
    for e in schema["enums"]:
        for name, value, _, doc in e["values"]:
            L.append(("constexpr int %s%s = %d;" % (e["cpp"], camel(name), value)).ljust(40) + " // %s: %s" % (e["doc"], doc))
    L += ["", "// ---- The shader library's default loop bounds (LCSN_MAX_*; GpuData's max_* must not exceed them) ----"]
    for b in schema["bounds"]:
        L.append(("constexpr int %s = %d;" % (b["cpp"], b["default"])).ljust(40) + " // LCSN_MAX_%s: %s" % (b["name"], b["doc"]))
    L += ["", "// ---- The specialisation seam: LCSN_SPEC_<name> of a specialised shader (specialize.hpp; -1 = from the data) ----",
          "struct SpecField {", "    const char* name;       // LCSN_SPEC_<name>", "    const char* doc;", "};",
          "inline constexpr SpecField kSpecFields[] = {"]
    L += ['    {"%s", "%s"},' % (f["name"], f["doc"]) for f in schema["specialization"]]
    L += ["};"]
    L += ["", "// ---- Every field, for describe_gpu_data() and tests: record prefix, shader constant, vec4 offset, span, x/y/z/w ----",
          "struct Field {", "    const char* record;     // HDR, REC, REC_SPOT, DSRC, SHAPE_REC, GAUSS, REC_LRP",
          "    const char* name;       // the shader constant",
          "    int at;                 // vec4 offset (absolute for HDR, else relative to the record)",
          "    int span;               // vec4 it covers", "    const char* sub;        // a sub-record at that offset (\"DSRC\") or \"\"",
          "    const char* xyzw[4];    // what each component holds", "};", "inline constexpr Field kFields[] = {"]
    for r in schema["records"]:
        for fl in r["fields"]:
            xyzw = fl.get("xyzw") or ["", "", "", ""]
            L.append('    {"%s", "LCSN_%s_%s", %d, %d, "%s", {%s}},' % (
                r["prefix"], r["prefix"], fl["name"], fl["at"], fl.get("span", 1), fl.get("record", ""),
                ", ".join('"%s"' % x for x in xyzw)))
    L += ["};", "}  // namespace gpu_layout", "", "// The packed enum values are the model's (compile error on drift)."]
    for e in schema["enums"]:
        if not e["model"]:
            continue
        for name, value, model, _ in e["values"]:
            L.append("static_assert(gpu_layout::%s%s == static_cast<int>(%s::%s), \"layout.json %s_%s\");" % (
                e["cpp"], camel(name), e["model"], model, e["prefix"], name))
    for b in schema["bounds"]:
        if b["limit"]:
            L.append("static_assert(gpu_layout::%s >= %s, \"LCSN_MAX_%s below the model's limit\");" % (b["cpp"], b["limit"], b["name"]))
    L += ["}  // namespace lcsn", ""]
    return "\n".join(L)


def render_layout_docs(schema):
    def cell(t):
        return t.replace("|", "\\|")
    L = [DOCS_BEGIN, ""]
    for r in schema["records"]:
        size = " (%d vec4)" % r["size"]["value"] if "size" in r and r["size"].get("name", "SIZE") == "SIZE" else ""
        L += ["**%s**%s, %s:" % (r["title"], size, r["where"]), "",
              "| vec4 | constant | x | y | z | w |", "|---|---|---|---|---|---|"]
        for fl in r["fields"]:
            at = "%d" % fl["at"] if fl.get("span", 1) == 1 else "%d..%d" % (fl["at"], fl["at"] + fl["span"] - 1)
            if r["prefix"] != "HDR":
                at = "+" + at
            if "xyzw" in fl:
                comps = [cell(x) for x in fl["xyzw"]]
            else:
                comps = [cell(fl["doc"]) + " (%s below)" % next(
                    x["title"].lower() for x in schema["records"] if x["prefix"] == fl["record"]), "", "", ""]
            L.append("| %s | `LCSN_%s_%s` | %s |" % (at, r["prefix"], fl["name"], " | ".join(comps)))
        L.append("")
    L += ["**Payloads** (at the offsets the records name):", ""]
    L += ["- %s: %s." % (p["name"], p["doc"]) for p in schema["payloads"]]
    L += ["", "**Enum values** (as float values; the C++ names are `gpu_layout::k...`):", "",
          "| constant | value | meaning |", "|---|---|---|"]
    L += ["| `LCSN_FEATURE_%s` | %d | feature bit of header INFO.w: %s |" % (f["name"], f["bit"], cell(f["doc"]))
          for f in schema["features"]]
    for e in schema["enums"]:
        for name, value, _, doc in e["values"]:
            L.append("| `LCSN_%s_%s` | %d | %s: %s |" % (e["prefix"], name, value, cell(e["doc"]), cell(doc)))
    L += ["", "**Loop-bound defaults** (`#ifndef` options; the header's NEEDS must not exceed them, `lcsn_supported()`):", "",
          "| option | default | bounds |", "|---|---|---|"]
    L += ["| `LCSN_MAX_%s` | %d | %s |" % (b["name"], b["default"], cell(b["doc"])) for b in schema["bounds"]]
    L += ["", "**Specialisation** (`LCSN_SPEC_*`, -1 in the generic library; a specialised shader sets each to the value "
          "every spot layer of its asset has, section 9):", "", "| option | what |", "|---|---|"]
    L += ["| `LCSN_SPEC_%s` | %s |" % (f["name"], cell(f["doc"])) for f in schema["specialization"]]
    L += ["", DOCS_END]
    return "\n".join(L)


def docs_with_layout(schema, current):
    b, e = current.find(DOCS_BEGIN), current.find(DOCS_END)
    if b < 0 or e < b:
        raise GenError("%s: the markers of the generated layout section are missing" % DOCS)
    return current[:b] + render_layout_docs(schema) + current[e + len(DOCS_END):]


def translate_line(line, dialect):
    code, comment = split_comment(line)
    if dialect == "hlsl":
        code = code.replace("LCSN_LOOP ", "[loop] ")
        code = IDENT_RE.sub(lambda m: HLSL_TYPES.get(m.group(0), HLSL_FUNCS.get(m.group(0), m.group(0))), code)
        comment = IDENT_RE.sub(lambda m: HLSL_TYPES.get(m.group(0), m.group(0)), comment)
    else:
        code = code.replace("LCSN_LOOP ", "")
    if dialect == "godot":
        # Godot 4.0/4.1 reject a u suffix on hexadecimal literals: write them in decimal.
        code = HEX_U_RE.sub(lambda m: "%du" % int(m.group(1), 16), code)
    return (code + comment).rstrip()


GODOT3_TEMPLATE = "godot3/lcsn.godot3.template.glsl"


def generate(dialect, lines, template=False):
    """The dialect's file. template=True (Godot 3 only): the specialisation template, structs expanded
    and uint literals rewritten but every directive kept, for lcsn pack's C++ directive evaluator
    (specialize.cpp, resolve_directives) to resolve with a specialised shader's values."""
    path, guard, desc = DIALECTS[dialect]
    numbered = expand_templates(select_dialect(lines, dialect))
    out = [
        "// GENERATED FILE -- do not edit. Source: shaderlib/src/lcsn.lcsl; regenerate with",
        "// `python3 shaderlib/generate.py` (a test fails when this file differs from the source).",
        "// Dialect: %s." % desc,
    ]
    body = [translate_line(line.replace("$GUARD", guard), dialect) for _, line in numbered]
    if template:
        out[2] = "// Dialect: Godot 3 SPECIALISATION TEMPLATE (not a shader: lcsn pack --format godot3 resolves its directives)."
        body = [godot3_uints(l) for l in flatten_structs(body)]
    elif dialect == "godot3":
        body = flatten_godot3(body)
    out += body
    text = "\n".join(out) + "\n"
    # Collapse runs of blank lines left by removed blocks.
    text = re.sub(r"\n{3,}", "\n\n", text)
    for n, line in enumerate(text.split("\n"), 1):
        code = split_comment(line)[0]
        if "$" in code or "LCSN_LOOP" in code or "//@" in line or (template and "struct " in code):
            raise GenError("%s:%d: generator left %r" % (path, n, line))
    return text


# ---- Godot 3 flattening ------------------------------------------------------------------------

DIRECTIVE_RE = re.compile(r"^\s*#\s*(\w+)\s*(.*?)\s*$")
UINT_LITERAL_RE = re.compile(r"\b(0x[0-9a-fA-F]+|\d+)u\b")
STRUCT_RE = re.compile(r"^struct\s+(\w+)\s*\{\s*$")
FIELD_RE = re.compile(r"^\s*(\w+)\s+(\w+)\s*;")


def eval_condition(expr, macros, where):
    """Value of an #if expression over integer macros (an undefined name reads 0, as in C)."""
    def value(m):
        v = macros.get(m.group(0), "0")
        if not re.fullmatch(r"-?\d+", v):
            raise GenError("%s: #if %s: macro %s is %r, not an integer" % (where, expr, m.group(0), v))
        return v
    py = IDENT_RE.sub(value, expr).replace("&&", " and ").replace("||", " or ")
    py = re.sub(r"!(?!=)", " not ", py)
    if re.search(r"[^\w\s()=!<>+*/%-]", py) or re.search(r"[A-Za-z_]", re.sub(r"\b(?:and|or|not)\b", "", py)):
        raise GenError("%s: #if %s: unsupported expression" % (where, expr))
    return bool(eval(py, {"__builtins__": {}}))


def preprocess(lines, forced):
    """The C preprocessor, as far as the library uses it: object-like #define; #if, #ifdef,
    #ifndef, #elif, #else, #endif; macros substituted in code (comments stay as written).
    `forced` values win over the file's own defaults. Directive lines are dropped."""
    macros = dict(forced)
    options = set(forced)  # names defined as `#ifndef NAME / #define NAME default` (the options)
    ifndef = None
    out = []
    stack = []  # each: [this_branch_active, any_branch_taken, parent_active]
    active = True
    for n, line in enumerate(lines, 1):
        where = "godot3 line %d" % n
        code, comment = split_comment(line)
        m = DIRECTIVE_RE.match(code)
        if m:
            directive, rest = m.group(1), m.group(2)
            if directive in ("if", "ifdef", "ifndef"):
                if directive == "if":
                    cond = active and eval_condition(rest, macros, where)
                else:
                    cond = (rest in macros) == (directive == "ifdef")
                stack.append([active and cond, active and cond, active])
                ifndef = rest if directive == "ifndef" else None
                active = stack[-1][0]
                continue
            elif directive in ("elif", "else", "endif") and not stack:
                raise GenError("%s: #%s without #if" % (where, directive))
            elif directive == "elif":
                top = stack[-1]
                top[0] = top[2] and not top[1] and eval_condition(rest, macros, where)
                top[1] = top[1] or top[0]
            elif directive == "else":
                top = stack[-1]
                top[0] = top[2] and not top[1]
                top[1] = True
            elif directive == "endif":
                stack.pop()
            elif directive == "define":
                if active:
                    name, _, value = rest.partition(" ")
                    if "(" in name:
                        raise GenError("%s: function-like macro %s cannot be flattened" % (where, name))
                    if name not in forced:
                        macros[name] = value.strip()
                    if name == ifndef:
                        options.add(name)
            else:
                raise GenError("%s: #%s cannot be flattened" % (where, directive))
            ifndef = None
            active = stack[-1][0] if stack else True
            continue
        ifndef = None
        if active:
            for _ in range(8):  # a macro whose value names a macro (none today; bounded)
                new = IDENT_RE.sub(lambda i: macros.get(i.group(0), i.group(0)), code)
                if new == code:
                    break
                code = new
            out.append((code + comment).rstrip())
    if stack:
        raise GenError("godot3: unterminated #if")
    return out, {k: v for k, v in macros.items() if k in options}


def split_call(text, open_paren):
    """(arguments, index after ')') of the call whose '(' is text[open_paren]."""
    depth, args, cur = 0, [], ""
    for i in range(open_paren, len(text)):
        c = text[i]
        if c == "(":
            depth += 1
            if depth == 1:
                continue
        elif c == ")":
            depth -= 1
            if depth == 0:
                args.append(cur.strip())
                return args, i + 1
        elif c == "," and depth == 1:
            args.append(cur.strip())
            cur = ""
            continue
        cur += c
    raise GenError("godot3: call not closed on its line: %r" % text)


def flatten_structs(lines):
    """Godot 3.2 has no structs. A struct variable v becomes one variable per field (v_field): a
    struct parameter becomes the field list, a struct argument the list of its fields, a function
    `S f(a) { S v; ... return v; }` becomes `void f(a, out <fields of v>)` and `S v = f(a);` the
    field declarations and `f(a, <fields of v>);`. Driven by the struct definitions alone."""
    structs, body, i = {}, [], 0
    while i < len(lines):  # collect the definitions, drop them
        m = STRUCT_RE.match(split_comment(lines[i])[0].rstrip())
        if not m:
            body.append(lines[i])
            i += 1
            continue
        fields = []
        i += 1
        while not lines[i].startswith("};"):
            f = FIELD_RE.match(split_comment(lines[i])[0])
            if f:
                fields.append((f.group(1), f.group(2)))
            i += 1
        structs[m.group(1)] = fields
        i += 1
    if not structs:
        return lines
    used = set(IDENT_RE.findall("\n".join(split_comment(l)[0] for l in body)))
    alt = "|".join(map(re.escape, structs))
    param_re = re.compile(r"\b(%s)\s+(\w+)(?=\s*[,)])" % alt)
    local_re = re.compile(r"^(\s*)(%s)\s+(\w+)\s*;\s*$" % alt)
    init_re = re.compile(r"^(\s*)(%s)\s+(\w+)\s*=\s*(\w+)(\(.*\))\s*;\s*$" % alt)
    return_re = re.compile(r"^\s*return\s+(\w+)\s*;\s*$")

    def fields(var, sname, qualifier=""):
        out = []
        for t, f in structs[sname]:
            name = "%s_%s" % (var, f)
            if name in used:
                raise GenError("godot3: flattening %s %s: %s already names something" % (sname, var, name))
            out.append((qualifier + t + " " + name).strip())
        return out

    def names(var, sname):
        return ["%s_%s" % (var, f) for _, f in structs[sname]]

    sigs = {}     # function -> {argument position: struct}
    returns = {}  # function -> struct it returns
    out = []
    i = 0
    while i < len(body):
        line = body[i]
        code = split_comment(line)[0]
        if not re.match(r"^(?:\w+\s+)+?\w+\s*\(", code) or code.rstrip().endswith(";"):  # not a function header
            out.append(line)
            i += 1
            continue
        j = i
        while "{" not in split_comment(body[j])[0]:
            j += 1
        k = j
        while not body[k].startswith("}"):
            k += 1
        header, fbody = body[i:j + 1], body[j + 1:k + 1]
        joined = " ".join(split_comment(h)[0].strip() for h in header)
        fname = re.match(r"^(?:\w+\s+)+?(\w+)\s*\(", joined).group(1)
        params, _ = split_call(joined, joined.index("("))
        scope = {}
        for pos, prm in enumerate(params):
            pm = param_re.search(prm + ")")
            if pm:
                sigs.setdefault(fname, {})[pos] = pm.group(1)
                scope[pm.group(2)] = pm.group(1)
        header = [param_re.sub(lambda m: ", ".join(fields(m.group(2), m.group(1))), h) for h in header]
        ret_var = None
        rm = re.match(r"^(%s)\s+" % alt, header[0])
        if rm:  # returns a struct: its returned local's fields become out parameters
            rets = [return_re.match(split_comment(b)[0]) for b in fbody if "return" in split_comment(b)[0]]
            if len(rets) != 1 or not rets[0]:
                raise GenError("godot3: %s returns a struct: needs exactly one 'return VARIABLE;'" % fname)
            ret_var, sname = rets[0].group(1), rm.group(1)
            returns[fname] = sname
            scope[ret_var] = sname
            header[0] = "void " + header[0][rm.end():]
            last = header[-1]
            close = last.rindex(")")
            header[-1] = last[:close] + ", " + ", ".join(fields(ret_var, sname, "out ")) + last[close:]
        out += header
        for b in fbody:
            code, comment = split_comment(b)
            lm, im, rt = local_re.match(code), init_re.match(code), return_re.match(code)
            if lm:
                var, sname = lm.group(3), lm.group(2)
                scope[var] = sname
                if var == ret_var:
                    continue  # the out parameters
                code = lm.group(1) + "; ".join(fields(var, sname)) + ";"
            elif im and im.group(4) in returns:
                indent, sname, var, callee, call = im.groups()
                scope[var] = sname
                args, _ = split_call(call, 0)
                code = "%s%s; %s(%s);" % (indent, "; ".join(fields(var, sname)), callee,
                                          ", ".join(args + names(var, sname)))
            elif rt and rt.group(1) == ret_var:
                continue
            for callee, positions in sigs.items():  # struct arguments -> their fields
                start = 0
                while True:
                    cm = re.compile(r"\b%s\s*\(" % re.escape(callee)).search(code, start)
                    if not cm:
                        break
                    args, end = split_call(code, cm.end() - 1)
                    for pos in positions:
                        if args[pos] not in scope:
                            raise GenError("godot3: %s: struct argument %r is not a variable" % (callee, args[pos]))
                        args[pos] = ", ".join(names(args[pos], scope[args[pos]]))
                    call = "%s(%s)" % (callee, ", ".join(args))
                    code = code[:cm.start()] + call + code[end:]
                    start = cm.start() + len(call)
            code = re.sub(r"\b(\w+)\.(\w+)\b", lambda m: "%s_%s" % m.groups() if m.group(1) in scope else m.group(0),
                          code)
            if re.search(r"\b(%s)\b" % alt, code):
                raise GenError("godot3: %s: a use of a struct the flattener does not handle: %r" % (fname, b))
            out.append((code + comment).rstrip())
        i = k + 1
    return out


def godot3_uint(value):
    """A uint literal for Godot 3.2, which reads 16u as an int (then rejects uint >> int) and an int
    literal above 2^31 - 1 as 0: uint(N), or uint(N - 2^32) (a negative int converts to uint bit for
    bit) for the large ones. Decimal, as for Godot 4."""
    if value > 0x7FFFFFFF:
        return "uint(%d)" % (value - (1 << 32))
    return "uint(%d)" % value


def godot3_uints(line):
    code, comment = split_comment(line)
    return (UINT_LITERAL_RE.sub(lambda m: godot3_uint(int(m.group(1), 0)), code) + comment).rstrip()


def flatten_godot3(lines):
    """The Godot 4 text, made legal for Godot 3.2: preprocessed with the defaults, structs
    expanded, uint literals as uint(N); then a comment naming the resolved options."""
    flat, macros = preprocess(lines, GODOT3_FORCED)
    flat = flatten_structs(flat)
    out = []
    for line in flat:
        code, comment = split_comment(line)
        code = UINT_LITERAL_RE.sub(lambda m: godot3_uint(int(m.group(1), 0)), code)
        if "#" in code:
            raise GenError("godot3: a preprocessor directive survived: %r" % line)
        out.append((code + comment).rstrip())
    # The options section's prose ("define any of these before including this file") is wrong
    # here: in its place, the values the options were resolved to.
    start = next(i for i, l in enumerate(out) if l.startswith("// ---- Options:"))
    end = next(i for i, l in enumerate(out) if l.startswith("// ---- The data hook"))
    options = sorted(n for n in macros if n.startswith("LCSN_") and re.fullmatch(r"-?\d+", macros[n]))
    resolved = ["// ---- Options, resolved when this file was generated (Godot 3 has no preprocessor; the",
                "// values are the #ifndef defaults of shaderlib/src/lcsn.lcsl, docs/shaderlib.md section 3):"]
    resolved += ["//   %s %s" % (n, macros[n]) for n in options]
    return out[:start] + resolved + [""] + out[end:]


SWIZZLE_RE = re.compile(r"\b([A-Za-z_]\w*(?:\.[a-z_]\w*)*?)\.(xy|zw|yzw|xyz)\b")
FLOAT_RE = re.compile(r"(?<![\w.])(\d+\.\d*(?:[eE][-+]?\d+)?|\d+[eE][-+]?\d+)(?![\w.])")
OUTPARAM_RE = re.compile(r"\b(inout|out)\s+([A-Za-z_]\w*)\s+([A-Za-z_]\w*)")


# A for header "for (init; cond; step)" (the library's loops have no ';' or ')' in init or step), and
# a condition whose bound is a literal or the enclosing loop's counter (unrolled by the driver).
LOOP_RE = re.compile(r"\bfor \(([^;]*);([^;]*);([^)]*)\)")
LITERAL_BOUND_RE = re.compile(r"<=?\s*(\d+|j)\s*$")
DO_WHILE_RE = re.compile(r"\}\s*while\s*\((.*)\);")


def render_cpp(glsl_text):
    """The desktop GLSL dialect as C++17 over glm, for tests/gpu's shader-on-CPU check: it runs the
    library's own logic (float32, the same operation order) without any GPU driver. Not shipped."""
    out = ["// GENERATED for tests only by shaderlib/generate.py --cpp: the GLSL dialect as C++ (glm).",
           "#pragma once", "#include <cstdint>", "#include <string>", "#include <vector>", "#include <glm/glm.hpp>", "namespace lcsn_shader {",
           "using namespace glm;", "using uint = uint32_t;",
           "template <class V> auto lcsn_swz_xy(const V& v) { return vec<2, typename V::value_type>(v.x, v.y); }",
           "template <class V> auto lcsn_swz_zw(const V& v) { return vec<2, typename V::value_type>(v.z, v.w); }",
           "template <class V> auto lcsn_swz_xyz(const V& v) { return vec<3, typename V::value_type>(v.x, v.y, v.z); }",
           "template <class V> auto lcsn_swz_yzw(const V& v) { return vec<3, typename V::value_type>(v.y, v.z, v.w); }",
           "// The packed array lcsn_fetch reads (LCSN_FETCH_CUSTOM 1): set by the test before a call.",
           "inline const std::vector<vec4>* lcsn_test_data = nullptr;",
           "inline vec4 lcsn_fetch(int index) { return lcsn_test_data->at(static_cast<size_t>(index)); }",
           "// Completed iterations of the library's loops whose trip count is not a literal (the loops a",
           "// driver cannot unroll), summed over every call since the test last reset it: Mesa llvmpipe",
           "// ends every loop of an invocation after 65535 such iterations in all (LP_MAX_TGSI_LOOP_ITERATIONS,",
           "// one counter per shader; tests/gpu/test_driver_issues.cpp).",
           "inline long long lcsn_loop_iterations = 0;", ""]
    spec = []
    for line in glsl_text.split("\n"):
        code, comment = split_comment(line)
        # LCSN_SPEC_* (the specialisation seam) become variables, so that one build of this header runs
        # every texture's specialised values (tests/gpu/test_shader_on_cpu.cpp sets them).
        m = re.match(r"^#define (LCSN_SPEC_\w+) (-?\d+)\s*$", code)
        if m:
            spec.append(m.group(1))
            out.append("inline int %s = %s;" % (m.group(1), m.group(2)) + comment)
            continue
        # Every function inline: the header may be included by several test files.
        if not line.startswith((" ", "\t", "#")) and FUNC_DEF_RE.match(code.rstrip()) and \
                not code.strip().startswith(("return", "else", "struct")):
            code = "inline " + code
        if code.strip().startswith("#"):
            code = code.replace("#define LCSN_FETCH_CUSTOM 0", "#define LCSN_FETCH_CUSTOM 1")
            out.append(FLOAT_RE.sub(lambda m: m.group(1) + "f", code) + comment)
            continue
        code = OUTPARAM_RE.sub(lambda m: "%s& %s" % (m.group(2), m.group(3)), code)
        code = SWIZZLE_RE.sub(lambda m: "lcsn_swz_%s(%s)" % (m.group(2), m.group(1)), code)
        code = FLOAT_RE.sub(lambda m: m.group(1) + "f", code)
        code = re.sub(r"\bhighp\s+", "", code)
        code = LOOP_RE.sub(lambda m: m.group(0) if LITERAL_BOUND_RE.search(m.group(2)) else
                           "for (%s;%s;%s, ++lcsn_loop_iterations)" % (m.group(1), m.group(2), m.group(3)), code)
        # A bottom-tested loop (do ... while) counts each body it runs, as llvmpipe's limiter does.
        code = DO_WHILE_RE.sub(lambda m: "} while ((++lcsn_loop_iterations, %s));" % m.group(1), code)
        out.append(code + comment)
    out.append("// The variable of LCSN_SPEC_<name> (nullptr for another name).")
    out.append("inline int* lcsn_spec_variable(const char* name) {")
    out += ['    if (std::string(name) == "%s") return &%s;' % (n, n) for n in spec]
    out += ["    return nullptr;", "}"]
    out.append("}  // namespace lcsn_shader")
    text = "\n".join(out) + "\n"
    # Numeric macros are floats in C++ too.
    return text


def check_overloads(lines):
    """No function is defined twice in one dialect, except in exclusive #if / #else branches."""
    errors = []
    for dialect in DIALECTS:
        names = {}
        branch = []  # stack of [if_id, branch_index]
        next_id = 0
        for n, line in expand_templates(select_dialect(lines, dialect)):
            s = line.strip()
            if s.startswith(("#if", "#ifdef", "#ifndef")):
                next_id += 1
                branch.append([next_id, 0])
                continue
            if s.startswith(("#else", "#elif")):
                branch[-1][1] += 1
                continue
            if s.startswith("#endif"):
                branch.pop()
                continue
            if line.startswith((" ", "\t")):
                continue
            code = split_comment(line)[0].rstrip()
            m = FUNC_DEF_RE.match(code)
            if m and not s.startswith(("return", "else", "#")):
                names.setdefault(m.group(1), []).append((n, dict(branch)))
        for name, defs in names.items():
            for i in range(len(defs)):
                for j in range(i):
                    (na, ba), (nb, bb) = defs[i], defs[j]
                    exclusive = any(k in bb and bb[k] != v for k, v in ba.items())
                    if not exclusive:
                        errors.append("lcsn.lcsl:%d: %s: function %s also defined at line %d (no overloading)" % (
                            na, dialect, name, nb))
    return errors


def artefacts():
    """{repository-relative path: text} of every generated file: the dialects, the C++ layout header
    and docs/shaderlib.md with its generated layout section."""
    with open(SOURCE, encoding="utf-8") as f:
        lines = f.read().split("\n")
    schema = load_schema()
    errors, _ = lint(lines)
    errors += check_overloads(lines)
    if errors:
        raise GenError("\n".join(errors))
    out = {}
    for dialect, (path, _, _) in DIALECTS.items():
        out["shaderlib/" + path] = generate(dialect, lines)
    out["shaderlib/" + GODOT3_TEMPLATE] = generate("godot3", lines, template=True)
    out[LAYOUT_HEADER] = render_layout_header(schema)
    with open(os.path.join(REPO, DOCS), encoding="utf-8") as f:
        out[DOCS] = docs_with_layout(schema, f.read())
    return out


def write_files(files, root):
    for rel, text in files.items():
        dest = os.path.join(root, rel)
        os.makedirs(os.path.dirname(dest), exist_ok=True)
        old = open(dest, encoding="utf-8").read() if os.path.exists(dest) else None
        if old != text:
            with open(dest, "w", encoding="utf-8", newline="\n") as f:
                f.write(text)


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", help="write the generated files under this folder (as repository paths) instead")
    ap.add_argument("--check", action="store_true", help="fail when a committed generated file differs from its source")
    ap.add_argument("--cpp", metavar="FILE", help="also write the test-only C++ rendition of the GLSL dialect to FILE")
    args = ap.parse_args(argv)
    try:
        if args.cpp:
            with open(SOURCE, encoding="utf-8") as f:
                lines = f.read().split("\n")
            os.makedirs(os.path.dirname(os.path.abspath(args.cpp)), exist_ok=True)
            text = render_cpp(generate("glsl", lines))
            old = open(args.cpp, encoding="utf-8").read() if os.path.exists(args.cpp) else None
            if old != text:
                with open(args.cpp, "w", encoding="utf-8", newline="\n") as f:
                    f.write(text)
            if not args.check and not args.out:
                return 0
        files = artefacts()
        if args.check:
            bad = 0
            for rel, new in files.items():
                committed = os.path.join(REPO, rel)
                old = open(committed, encoding="utf-8").read() if os.path.exists(committed) else ""
                if old != new:
                    bad += 1
                    sys.stdout.writelines(difflib.unified_diff(
                        old.splitlines(True), new.splitlines(True), rel + " (committed)", rel + " (generated)", n=2))
            if bad:
                print("generate.py --check: %d generated file(s) differ from shaderlib/src/lcsn.lcsl and "
                      "shaderlib/src/layout.json; run python3 shaderlib/generate.py" % bad)
                return 1
            print("generate.py --check: %d files up to date" % len(files))
            return 0
        write_files(files, args.out or REPO)
        for rel in files:
            print("wrote", os.path.join(args.out or "", rel))
        return 0
    except GenError as e:
        print("generate.py: error:\n" + str(e), file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
