@tool
extends EditorPlugin
## Registers the .lcsn.json import plugin and the project setting lcsn/executable (the lcsn
## command line the importer and LcsnLoader run to pack assets). The include, the example shaders
## and LcsnLoader work without enabling the plugin.

# preload, not the global class name LcsnLoader: on a project's first open (no .godot cache) the
# plugin can be parsed before the global class list is built.
const Loader := preload("res://addons/lcsn/lcsn_loader.gd")

var _importer: EditorImportPlugin


func _enter_tree() -> void:
	if not ProjectSettings.has_setting(Loader.EXECUTABLE_SETTING):
		ProjectSettings.set_setting(Loader.EXECUTABLE_SETTING, "lcsn")
	ProjectSettings.set_initial_value(Loader.EXECUTABLE_SETTING, "lcsn")
	ProjectSettings.add_property_info({
		"name": Loader.EXECUTABLE_SETTING,
		"type": TYPE_STRING,
		"hint": PROPERTY_HINT_GLOBAL_FILE,
	})
	# Shown without "Advanced Settings" (set_as_basic: Godot 4.0+; guarded for forks without it).
	if ProjectSettings.has_method("set_as_basic"):
		ProjectSettings.set_as_basic(Loader.EXECUTABLE_SETTING, true)
	_importer = preload("res://addons/lcsn/lcsn_import_plugin.gd").new()
	add_import_plugin(_importer)


func _exit_tree() -> void:
	remove_import_plugin(_importer)
	_importer = null
