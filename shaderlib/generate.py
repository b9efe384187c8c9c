#!/usr/bin/env python3
"""Generates the lcsn shader library's dialects from its one canonical source.

    python3 shaderlib/generate.py            # rewrite shaderlib/{glsl,hlsl,godot,godot3}/ in place
    python3 shaderlib/generate.py --check    # regenerate into a temp folder, fail on any difference
    python3 shaderlib/generate.py --out DIR  # write DIR/glsl/lcsn.glsl ... instead
    python3 shaderlib/generate.py --cpp FILE # the GLSL dialect as C++ for tests/gpu (not shipped)

Source: shaderlib/src/lcsn.lcsl, written in a subset of GLSL ES 3.00 that maps 1:1 onto every
dialect (see docs/shaderlib.md, "The canonical source"), plus these generator directives, each on a
line of its own:

    //@if D...  / //@elif D... / //@else / //@endif   keep lines for dialects D (glsl es hlsl godot godot3)
    //@template NAME ... //@endtemplate              a block with $L placeholders, emitted only by
    //@expand NAME L=V                               ... this: the block with $L replaced by V
    //@banner                                        dropped (marks the start of the file banner)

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
import tempfile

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
HLSL_FUNCS = {"mix": "lerp", "fract": "frac", "inversesqrt": "rsqrt", "dFdx": "ddx", "dFdy": "ddy"}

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


def expand_templates(numbered):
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
        out.append((n, line))
    return out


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


def generate(dialect, lines):
    path, guard, desc = DIALECTS[dialect]
    numbered = expand_templates(select_dialect(lines, dialect))
    out = [
        "// GENERATED FILE -- do not edit. Source: shaderlib/src/lcsn.lcsl; regenerate with",
        "// `python3 shaderlib/generate.py` (a test fails when this file differs from the source).",
        "// Dialect: %s." % desc,
    ]
    body = [translate_line(line.replace("$GUARD", guard), dialect) for _, line in numbered]
    if dialect == "godot3":
        body = flatten_godot3(body)
    out += body
    text = "\n".join(out) + "\n"
    # Collapse runs of blank lines left by removed blocks.
    text = re.sub(r"\n{3,}", "\n\n", text)
    for n, line in enumerate(text.split("\n"), 1):
        code = split_comment(line)[0]
        if "$" in code or "LCSN_LOOP" in code or "//@" in line:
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
            else:
                raise GenError("%s: #%s cannot be flattened" % (where, directive))
            active = stack[-1][0] if stack else True
            continue
        if active:
            for _ in range(8):  # a macro whose value names a macro (none today; bounded)
                new = IDENT_RE.sub(lambda i: macros.get(i.group(0), i.group(0)), code)
                if new == code:
                    break
                code = new
            out.append((code + comment).rstrip())
    if stack:
        raise GenError("godot3: unterminated #if")
    return out, macros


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


def render_cpp(glsl_text):
    """The desktop GLSL dialect as C++17 over glm, for tests/gpu's shader-on-CPU check: it runs the
    library's own logic (float32, the same operation order) without any GPU driver. Not shipped."""
    out = ["// GENERATED for tests only by shaderlib/generate.py --cpp: the GLSL dialect as C++ (glm).",
           "#pragma once", "#include <cstdint>", "#include <glm/glm.hpp>", "namespace lcsn_shader {",
           "using namespace glm;", "using uint = uint32_t;",
           "template <class V> auto lcsn_swz_xy(const V& v) { return vec<2, typename V::value_type>(v.x, v.y); }",
           "template <class V> auto lcsn_swz_zw(const V& v) { return vec<2, typename V::value_type>(v.z, v.w); }",
           "template <class V> auto lcsn_swz_xyz(const V& v) { return vec<3, typename V::value_type>(v.x, v.y, v.z); }",
           "template <class V> auto lcsn_swz_yzw(const V& v) { return vec<3, typename V::value_type>(v.y, v.z, v.w); }",
           "vec4 lcsn_fetch(int index);  // defined by the test", ""]
    for line in glsl_text.split("\n"):
        code, comment = split_comment(line)
        if code.strip().startswith("#"):
            code = code.replace("#define LCSN_FETCH_CUSTOM 0", "#define LCSN_FETCH_CUSTOM 1")
            out.append(FLOAT_RE.sub(lambda m: m.group(1) + "f", code) + comment)
            continue
        code = OUTPARAM_RE.sub(lambda m: "%s& %s" % (m.group(2), m.group(3)), code)
        code = SWIZZLE_RE.sub(lambda m: "lcsn_swz_%s(%s)" % (m.group(2), m.group(1)), code)
        code = FLOAT_RE.sub(lambda m: m.group(1) + "f", code)
        code = re.sub(r"\bhighp\s+", "", code)
        out.append(code + comment)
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


def generate_all(out_root):
    with open(SOURCE, encoding="utf-8") as f:
        lines = f.read().split("\n")
    errors, _ = lint(lines)
    errors += check_overloads(lines)
    if errors:
        raise GenError("\n".join(errors))
    written = []
    for dialect, (path, _, _) in DIALECTS.items():
        text = generate(dialect, lines)
        dest = os.path.join(out_root, path)
        os.makedirs(os.path.dirname(dest), exist_ok=True)
        with open(dest, "w", encoding="utf-8", newline="\n") as f:
            f.write(text)
        written.append(path)
    return written


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", help="write the dialects under this folder instead of shaderlib/")
    ap.add_argument("--check", action="store_true", help="fail when the committed files differ from the source")
    ap.add_argument("--cpp", metavar="FILE", help="also write the test-only C++ rendition of the GLSL dialect to FILE")
    args = ap.parse_args(argv)
    try:
        if args.cpp:
            with open(SOURCE, encoding="utf-8") as f:
                lines = f.read().split("\n")
            os.makedirs(os.path.dirname(os.path.abspath(args.cpp)), exist_ok=True)
            with open(args.cpp, "w", encoding="utf-8", newline="\n") as f:
                f.write(render_cpp(generate("glsl", lines)))
            if not args.check and not args.out:
                return 0
        if args.check:
            with tempfile.TemporaryDirectory() as tmp:
                paths = generate_all(tmp)
                bad = 0
                for p in paths:
                    committed = os.path.join(HERE, p)
                    with open(os.path.join(tmp, p), encoding="utf-8") as f:
                        new = f.read()
                    old = open(committed, encoding="utf-8").read() if os.path.exists(committed) else ""
                    if old != new:
                        bad += 1
                        sys.stdout.writelines(difflib.unified_diff(
                            old.splitlines(True), new.splitlines(True), "shaderlib/" + p + " (committed)",
                            "shaderlib/" + p + " (generated)", n=2))
                if bad:
                    print("generate.py --check: %d generated file(s) differ from shaderlib/src/lcsn.lcsl; "
                          "run python3 shaderlib/generate.py" % bad)
                    return 1
                print("generate.py --check: %d files up to date" % len(paths))
                return 0
        paths = generate_all(args.out or HERE)
        for p in paths:
            print("wrote", os.path.join(args.out or "shaderlib", p))
        return 0
    except GenError as e:
        print("generate.py: error:\n" + str(e), file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
