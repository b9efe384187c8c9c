# lcsn for Godot 3 (3.2 and later, GLES3): loads the data texture written by
# `lcsn pack --format godot3` and splices the flattened shader library into your shaders.
# Godot 3 has no shader #include: a shader template holds the line MARKER where the library goes.
# Errors go to push_error; the functions then return null / "" / false.
# docs/integrations/godot3.md
extends Reference
class_name LcsnLoader

const LIBRARY_PATH = "res://addons/lcsn/lcsn.godot3.glsl"
const MARKER = "// #include \"lcsn\""
const TEXELS_PER_ROW = 256
const BYTES_PER_ROW = 256 * 16   # RGBA32F texels

# The packed data (NAME.tex.f32: raw little-endian float32 RGBA texels, 256 per row, row 0 first) as
# the ImageTexture the library reads as lcsn_data_tex: FORMAT_RGBAF, flags 0 (no filter, mipmaps,
# repeat or sRGB conversion: texelFetch must see the floats exactly as packed).
static func load_texture(f32_path: String) -> ImageTexture:
	var f = File.new()
	var err = f.open(f32_path, File.READ)
	if err != OK:
		push_error("lcsn: cannot open %s (error %d)" % [f32_path, err])
		return null
	var bytes = f.get_buffer(f.get_len())
	f.close()
	if bytes.size() == 0 or bytes.size() % BYTES_PER_ROW != 0:
		push_error("lcsn: %s: %d bytes is not a whole number of rows of 256 RGBA32F texels (%d bytes each)"
				% [f32_path, bytes.size(), BYTES_PER_ROW])
		return null
	var img = Image.new()
	img.create_from_data(TEXELS_PER_ROW, bytes.size() / BYTES_PER_ROW, false, Image.FORMAT_RGBAF, bytes)
	var tex = ImageTexture.new()
	tex.create_from_image(img, 0)
	return tex

# The library text (lcsn.godot3.glsl, a copy of shaderlib/godot3/lcsn.godot3.glsl).
static func library() -> String:
	var f = File.new()
	var err = f.open(LIBRARY_PATH, File.READ)
	if err != OK:
		push_error("lcsn: cannot open %s (error %d)" % [LIBRARY_PATH, err])
		return ""
	var text = f.get_as_text()
	f.close()
	return text

# `code` with its MARKER line replaced by the library: write `shader_type ...;`, then the marker,
# then your uniforms and functions calling lcsn_eval / lcsn_eval_uv / lcsn_normal.
static func flatten(code: String) -> String:
	if code.find(MARKER) < 0:
		push_error("lcsn: the shader code has no line %s where the library goes" % MARKER)
		return ""
	var lib = library()
	if lib == "":
		return ""
	return code.replace(MARKER, lib)

# A Shader from a template file (e.g. res://addons/lcsn/example_spatial.shader.in).
static func make_shader(template_path: String) -> Shader:
	var f = File.new()
	var err = f.open(template_path, File.READ)
	if err != OK:
		push_error("lcsn: cannot open %s (error %d)" % [template_path, err])
		return null
	var code = flatten(f.get_as_text())
	f.close()
	if code == "":
		return null
	var sh = Shader.new()
	sh.code = code
	return sh

# Sets lcsn_data_tex of `mat` from NAME.tex.f32.
static func apply(mat: ShaderMaterial, f32_path: String) -> bool:
	var tex = load_texture(f32_path)
	if tex == null:
		return false
	mat.set_shader_param("lcsn_data_tex", tex)
	return true
