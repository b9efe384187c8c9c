@tool
## Loads the output of `lcsn pack` (docs/asset-format.md, "Packed layouts") into a ShaderMaterial
## whose shader includes res://addons/lcsn/lcsn.gdshaderinc.
##
##   texture path (shader: #define LCSN_DATA_TEXTURE 1):
##     NAME.tex.json (+ NAME.tex.f32 beside it)  -> Image FORMAT_RGBAF 256 x H -> "lcsn_data_tex"
##     NAME.image.tres                           -> load()ed ImageTexture      -> "lcsn_data_tex"
##   array path (shader: #define LCSN_DATA_TEXTURE 0, #define LCSN_DATA_SIZE >= N):
##     NAME.ubo.bin (N vec4, little-endian float32) -> PackedVector4Array (4.3+) or
##                                                  PackedFloat32Array (4.0-4.2) -> "lcsn_data"
##     NAME.material.tres                           -> its shader_parameter/lcsn_data
##   an asset, NAME.lcsn.json:
##     imported by the addon's import plugin (Godot 4.5+) -> its ImageTexture -> "lcsn_data_tex"
##     not imported: packed on the spot by the lcsn executable (OS.execute; editor and desktop
##     only), project setting lcsn/executable (default "lcsn", looked up on PATH)
##
## The floats go to the GPU as they are. Never let Godot import the data as an image (.exr, .png):
## the importers convert to half / 8 bit or compress, which destroys the packed integers.
## Packing needs lcsn's compiler: the loader never re-implements it, it runs `lcsn pack`.
##
## The shaders this feeds are tested in Godot 4.6 (docs/integrations/godot.md); this script is
## parsed and linted by gdtoolkit in the tests, not executed (the web export runs no project
## scripts); written for Godot 4.0+. The addon's own scripts preload() it rather than use the
## global class name, which Godot may not have registered yet on a project's first open.
class_name LcsnLoader
extends RefCounted

const TEXELS_PER_ROW := 256   # LCSN_DATA_WIDTH
const LAYOUT_VERSION := 2     # header vec4 0 .x (gpu_layout::kVersion)
const EXECUTABLE_SETTING := "lcsn/executable"


## The lcsn executable: the project setting lcsn/executable, or "lcsn" (found on PATH).
static func executable() -> String:
	return str(ProjectSettings.get_setting(EXECUTABLE_SETTING, "lcsn"))


## Runs `lcsn pack ASSET -o OUT_DIR --format FORMAT --name NAME`; `asset_path` and `out_dir` may be
## res:// / user:// paths. Returns "" on success, else the error (lcsn's message names the file,
## the field and the value). Editor and desktop only: OS.execute does not exist on web / mobile.
static func run_pack(asset_path: String, out_dir: String, format: String, name: String) -> String:
	if OS.has_feature("web") or OS.has_feature("mobile"):
		return (
			"lcsn: packing %s needs the lcsn executable, which %s cannot run; pack it beforehand"
			+ " (lcsn pack --format godot) or let the editor import it"
		) % [asset_path, OS.get_name()]
	var out_abs := ProjectSettings.globalize_path(out_dir)
	DirAccess.make_dir_recursive_absolute(out_abs)
	var args := PackedStringArray(
		[
			"pack", ProjectSettings.globalize_path(asset_path), "-o", out_abs,
			"--format", format, "--name", name
		]
	)
	var output: Array = []
	var code := OS.execute(executable(), args, output, true)
	if code == -1 or code == 127:   # 127: the shell found no such command
		return "lcsn: cannot run '%s' (project setting %s): not found or not executable %s" % [
			executable(), EXECUTABLE_SETTING, "".join(PackedStringArray(output)).strip_edges()
		]
	if code != 0:
		return "lcsn: `%s %s` failed (exit %d): %s" % [
			executable(), " ".join(args), code, "".join(PackedStringArray(output)).strip_edges()
		]
	return ""


## The data texture of an asset NAME.lcsn.json: packed by the lcsn executable into a temporary
## folder under user://, then read like NAME.tex.json. null (and push_error) on failure.
static func texture_from_asset(asset_path: String) -> ImageTexture:
	var dir := "user://lcsn_pack/%s" % asset_path.md5_text()
	var err := run_pack(asset_path, dir, "texture", "asset")
	if not err.is_empty():
		push_error(err)
		return null
	return load_texture(dir.path_join("asset.tex.json"))


## The data texture from NAME.tex.json and the raw NAME.tex.f32 it names.
static func load_texture(tex_json_path: String) -> ImageTexture:
	var text := FileAccess.get_file_as_string(tex_json_path)
	if text.is_empty():
		push_error("lcsn: cannot read %s" % tex_json_path)
		return null
	var meta = JSON.parse_string(text)
	if typeof(meta) != TYPE_DICTIONARY or meta.get("format", "") != "lcsn-texture":
		push_error("lcsn: %s is not an lcsn-texture sidecar" % tex_json_path)
		return null
	if int(meta.get("layout_version", 0)) != LAYOUT_VERSION:
		push_error(
			"lcsn: %s: layout_version %s (this loader reads %d)"
			% [tex_json_path, str(meta.get("layout_version")), LAYOUT_VERSION]
		)
		return null
	var width := int(meta.get("width", 0))
	var height := int(meta.get("height", 0))
	if width != TEXELS_PER_ROW or height <= 0:
		push_error("lcsn: %s: expected width 256 and height > 0" % tex_json_path)
		return null
	var raw_path := tex_json_path.get_base_dir().path_join(str(meta.get("raw", "")))
	return texture_from_bytes(FileAccess.get_file_as_bytes(raw_path), height)


## The data texture from the bytes of NAME.tex.f32 (256 x height x 16 bytes).
static func texture_from_bytes(bytes: PackedByteArray, height: int) -> ImageTexture:
	var expected := TEXELS_PER_ROW * height * 16
	if bytes.size() != expected:
		push_error("lcsn: texture data is %d bytes, expected %d" % [bytes.size(), expected])
		return null
	var image := Image.create_from_data(TEXELS_PER_ROW, height, false, Image.FORMAT_RGBAF, bytes)
	return ImageTexture.create_from_image(image)


## The value a `uniform vec4 name[N]` takes on this Godot, from 4 floats per vec4:
## PackedVector4Array where it exists (Godot 4.3+), else the PackedFloat32Array itself. Godot 4.0
## to 4.2 convert only a PackedColorArray or a flat PackedFloat32Array into a vec4[] uniform (an
## untyped Array of Vector4 arrives as zeros); 4.3+ also take a PackedVector4Array. The type name is
## looked up at run time (str_to_var), so this script parses on 4.0.
static func vec4_uniform_value(floats: PackedFloat32Array) -> Variant:
	var n: int = floats.size() >> 2   # / 4, without the integer-division warning
	var packed = null
	if Engine.get_version_info().hex >= 0x040300:
		packed = str_to_var("PackedVector4Array()")
	if packed == null:
		return floats
	packed.resize(n)
	for i in n:
		packed[i] = Vector4(floats[4 * i], floats[4 * i + 1], floats[4 * i + 2], floats[4 * i + 3])
	return packed


## The N vec4 of NAME.ubo.bin as 4 N floats, zero-padded to data_size vec4 (the shader's
## LCSN_DATA_SIZE) when > N; empty (and push_error) on failure.
static func load_floats(ubo_bin_path: String, data_size: int = 0) -> PackedFloat32Array:
	var bytes := FileAccess.get_file_as_bytes(ubo_bin_path)
	if bytes.is_empty() or bytes.size() % 16 != 0:
		push_error("lcsn: %s: size %d is not a positive multiple of 16" % [ubo_bin_path, bytes.size()])
		return PackedFloat32Array()
	var f := bytes.to_float32_array()   # little-endian on every platform Godot 4 runs on
	if int(f[0]) != LAYOUT_VERSION:
		push_error(
			"lcsn: %s: layout version %s (this loader reads %d)"
			% [ubo_bin_path, str(f[0]), LAYOUT_VERSION]
		)
		return PackedFloat32Array()
	var n: int = f.size() >> 2   # / 4, without the integer-division warning
	if data_size > 0 and n > data_size:
		push_error(
			"lcsn: %s: %d vec4 exceed LCSN_DATA_SIZE %d; raise it or use the texture path"
			% [ubo_bin_path, n, data_size]
		)
		return PackedFloat32Array()
	if data_size > n:
		f.resize(4 * data_size)   # new elements are 0
	return f


## The N vec4 of NAME.ubo.bin (zero-padded to data_size) as the value lcsn_data takes on this
## Godot (vec4_uniform_value); null on failure.
static func load_vectors(ubo_bin_path: String, data_size: int = 0) -> Variant:
	var f := load_floats(ubo_bin_path, data_size)
	return null if f.is_empty() else vec4_uniform_value(f)


## Texture path: path is NAME.tex.json, NAME.image.tres or NAME.lcsn.json (imported, or packed
## on the spot). Returns false on failure.
static func apply_texture(material: ShaderMaterial, path: String) -> bool:
	var tex: Texture2D = null
	if path.ends_with(".tex.json"):
		tex = load_texture(path)
	elif path.ends_with(".lcsn.json"):
		# Imported by the addon's import plugin: load() gives its ImageTexture (also in exports).
		if ResourceLoader.exists(path, "Texture2D"):
			tex = load(path) as Texture2D
		else:
			tex = texture_from_asset(path)
	elif path.ends_with(".tres") or path.ends_with(".res"):
		tex = load(path) as Texture2D
	else:
		push_error("lcsn: %s: expected NAME.tex.json, NAME.image.tres or NAME.lcsn.json" % path)
	if tex == null:
		return false
	material.set_shader_parameter("lcsn_data_tex", tex)
	return true


## Array path: path is NAME.ubo.bin or NAME.material.tres. Returns false on failure.
static func apply_array(material: ShaderMaterial, path: String, data_size: int = 0) -> bool:
	var f := PackedFloat32Array()
	if path.ends_with(".ubo.bin"):
		f = load_floats(path, data_size)
	elif path.ends_with(".tres") or path.ends_with(".res"):
		var packed := load(path) as ShaderMaterial
		if packed != null:
			f = _floats_of(packed.get_shader_parameter("lcsn_data"))
	else:
		push_error("lcsn: %s: expected NAME.ubo.bin or NAME.material.tres" % path)
	if f.is_empty():
		push_error("lcsn: no data loaded from %s" % path)
		return false
	material.set_shader_parameter("lcsn_data", vec4_uniform_value(f))
	return true


# 4 floats per vec4 from what a .material.tres may hold: a PackedFloat32Array (what lcsn pack
# writes), a PackedVector4Array or an Array of Vector4 (older lcsn pack output).
static func _floats_of(value: Variant) -> PackedFloat32Array:
	if value is PackedFloat32Array:
		return value
	var f := PackedFloat32Array()
	# TYPE_PACKED_VECTOR4_ARRAY (4.3+) follows TYPE_PACKED_COLOR_ARRAY; by name it would not
	# parse on 4.0
	if value is Array or typeof(value) == TYPE_PACKED_COLOR_ARRAY + 1:
		for v in value:
			if not v is Vector4:
				return PackedFloat32Array()
			f.append_array(PackedFloat32Array([v.x, v.y, v.z, v.w]))
	return f


## Picks the path from the file name: .lcsn.json / .tex.json / .image.tres -> texture,
## .ubo.bin / .material.tres -> array.
static func apply(material: ShaderMaterial, path: String, data_size: int = 0) -> bool:
	if path.ends_with(".lcsn.json") or path.ends_with(".tex.json") or path.ends_with(".image.tres"):
		return apply_texture(material, path)
	return apply_array(material, path, data_size)
