@tool
## Loads the output of `lcsn pack` (docs/asset-format.md, "Packed layouts") into a ShaderMaterial
## whose shader includes res://addons/lcsn/lcsn.gdshaderinc.
##
##   texture path (shader: #define LCSN_DATA_TEXTURE 1):
##     NAME.tex.json (+ NAME.tex.f32 beside it)  -> Image FORMAT_RGBAF 256 x H -> "lcsn_data_tex"
##     NAME.image.tres                           -> load()ed ImageTexture      -> "lcsn_data_tex"
##   array path (shader: #define LCSN_DATA_TEXTURE 0, #define LCSN_DATA_SIZE >= N):
##     NAME.ubo.bin (N vec4, little-endian float32) -> Array of Vector4 -> "lcsn_data"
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
## not executed by the tests (the web export runs no project scripts); written for Godot 4.0+.
class_name LcsnLoader
extends RefCounted

const TEXELS_PER_ROW := 256   # LCSN_DATA_WIDTH
const LAYOUT_VERSION := 1     # header vec4 0 .x
const EXECUTABLE_SETTING := "lcsn/executable"


## The lcsn executable: the project setting lcsn/executable, or "lcsn" (found on PATH).
static func executable() -> String:
	return str(ProjectSettings.get_setting(EXECUTABLE_SETTING, "lcsn"))


## Runs `lcsn pack ASSET -o OUT_DIR --format FORMAT --name NAME`; `asset_path` and `out_dir` may be
## res:// / user:// paths. Returns "" on success, else the error (lcsn's message names the file,
## the field and the value). Editor and desktop only: OS.execute does not exist on web / mobile.
static func run_pack(asset_path: String, out_dir: String, format: String, name: String) -> String:
	if OS.has_feature("web") or OS.has_feature("mobile"):
		return "lcsn: packing %s needs the lcsn executable, which %s cannot run; pack it beforehand (lcsn pack --format godot) or let the editor import it" % [asset_path, OS.get_name()]
	var out_abs := ProjectSettings.globalize_path(out_dir)
	DirAccess.make_dir_recursive_absolute(out_abs)
	var args := PackedStringArray(["pack", ProjectSettings.globalize_path(asset_path), "-o", out_abs, "--format", format, "--name", name])
	var output: Array = []
	var code := OS.execute(executable(), args, output, true)
	if code == -1 or code == 127:   # 127: the shell found no such command
		return "lcsn: cannot run '%s' (project setting %s): not found or not executable %s" % [executable(), EXECUTABLE_SETTING, "".join(PackedStringArray(output)).strip_edges()]
	if code != 0:
		return "lcsn: `%s %s` failed (exit %d): %s" % [executable(), " ".join(args), code, "".join(PackedStringArray(output)).strip_edges()]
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
		push_error("lcsn: %s: layout_version %s (this loader reads %d)" % [tex_json_path, str(meta.get("layout_version")), LAYOUT_VERSION])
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


## The N vec4 of NAME.ubo.bin, zero-padded to data_size (the shader's LCSN_DATA_SIZE) when > N.
static func load_vectors(ubo_bin_path: String, data_size: int = 0) -> Array:
	var bytes := FileAccess.get_file_as_bytes(ubo_bin_path)
	if bytes.is_empty() or bytes.size() % 16 != 0:
		push_error("lcsn: %s: size %d is not a positive multiple of 16" % [ubo_bin_path, bytes.size()])
		return []
	var f := bytes.to_float32_array()   # little-endian on every platform Godot 4 runs on
	if int(f[0]) != LAYOUT_VERSION:
		push_error("lcsn: %s: layout version %s (this loader reads %d)" % [ubo_bin_path, str(f[0]), LAYOUT_VERSION])
		return []
	var n := f.size() / 4
	if data_size > 0 and n > data_size:
		push_error("lcsn: %s: %d vec4 exceed LCSN_DATA_SIZE %d; raise it or use the texture path" % [ubo_bin_path, n, data_size])
		return []
	var v: Array = []
	v.resize(max(n, data_size))
	for i in v.size():
		v[i] = Vector4(f[4 * i], f[4 * i + 1], f[4 * i + 2], f[4 * i + 3]) if i < n else Vector4()
	return v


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
	var v: Array = []
	if path.ends_with(".ubo.bin"):
		v = load_vectors(path, data_size)
	elif path.ends_with(".tres") or path.ends_with(".res"):
		var packed := load(path) as ShaderMaterial
		if packed != null:
			var data = packed.get_shader_parameter("lcsn_data")
			if data != null:
				v = Array(data)
	else:
		push_error("lcsn: %s: expected NAME.ubo.bin or NAME.material.tres" % path)
	if v.is_empty():
		push_error("lcsn: no data loaded from %s" % path)
		return false
	material.set_shader_parameter("lcsn_data", v)
	return true


## Picks the path from the file name: .lcsn.json / .tex.json / .image.tres -> texture,
## .ubo.bin / .material.tres -> array.
static func apply(material: ShaderMaterial, path: String, data_size: int = 0) -> bool:
	if path.ends_with(".lcsn.json") or path.ends_with(".tex.json") or path.ends_with(".image.tres"):
		return apply_texture(material, path)
	return apply_array(material, path, data_size)
