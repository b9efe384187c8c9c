@tool
extends EditorImportPlugin
## Imports lcsn assets (NAME.lcsn.json) as the packed data texture the shaders read
## (lcsn_data_tex, LCSN_DATA_TEXTURE 1): the editor runs `lcsn pack --format texture` (the lcsn
## executable, project setting lcsn/executable) and saves the ImageTexture (FORMAT_RGBAF, floats
## kept exact) in the import cache, so exported games carry the data and need no executable.
## load("res://NAME.lcsn.json") then returns that texture; LcsnLoader.apply() accepts the path.
## Needs importers for multi-dot extensions (godotengine/godot#100086, merged after 4.4: Godot 4.5+;
## not verified here, the tests run no editor); older
## versions: LcsnLoader.apply() packs on the spot, or pack by hand (lcsn pack --format godot).
## Not executed by the tests (docs/integrations/godot.md).

# preload, not the global class name LcsnLoader (see lcsn_plugin.gd).
const Loader := preload("res://addons/lcsn/lcsn_loader.gd")


func _get_importer_name() -> String:
	return "lcsn.asset"


func _get_visible_name() -> String:
	return "lcsn data texture"


func _get_recognized_extensions() -> PackedStringArray:
	return PackedStringArray(["lcsn.json"])


func _get_save_extension() -> String:
	return "res"


func _get_resource_type() -> String:
	return "ImageTexture"


func _get_preset_count() -> int:
	return 1


func _get_preset_name(_preset_index: int) -> String:
	return "Default"


func _get_import_options(_path: String, _preset_index: int) -> Array[Dictionary]:
	return []


func _get_option_visibility(_path: String, _option_name: StringName, _options: Dictionary) -> bool:
	return true


func _get_priority() -> float:
	return 1.0


func _get_import_order() -> int:
	return 0


# OS.execute and ResourceSaver from the main thread only.
func _can_import_threaded() -> bool:
	return false


func _import(source_file: String, save_path: String, _options: Dictionary,
		_platform_variants: Array[String], _gen_files: Array[String]) -> Error:
	var dir := "user://lcsn_import/%s" % source_file.md5_text()
	var err := Loader.run_pack(source_file, dir, "texture", "asset")
	if not err.is_empty():
		push_error(err)
		return ERR_COMPILATION_FAILED
	var tex := Loader.load_texture(dir.path_join("asset.tex.json"))
	if tex == null:
		return ERR_FILE_CORRUPT
	return ResourceSaver.save(tex, "%s.%s" % [save_path, _get_save_extension()])
