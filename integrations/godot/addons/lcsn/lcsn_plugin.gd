@tool
extends EditorPlugin
## Registers the .lcsn.json import plugin and the project setting lcsn/executable (the lcsn
## command line the importer and LcsnLoader run to pack assets). The include, the example shaders
## and LcsnLoader work without enabling the plugin.

var _importer: EditorImportPlugin


func _enter_tree() -> void:
	if not ProjectSettings.has_setting(LcsnLoader.EXECUTABLE_SETTING):
		ProjectSettings.set_setting(LcsnLoader.EXECUTABLE_SETTING, "lcsn")
	ProjectSettings.set_initial_value(LcsnLoader.EXECUTABLE_SETTING, "lcsn")
	ProjectSettings.add_property_info({
		"name": LcsnLoader.EXECUTABLE_SETTING,
		"type": TYPE_STRING,
		"hint": PROPERTY_HINT_GLOBAL_FILE,
	})
	_importer = preload("res://addons/lcsn/lcsn_import_plugin.gd").new()
	add_import_plugin(_importer)


func _exit_tree() -> void:
	remove_import_plugin(_importer)
	_importer = null
