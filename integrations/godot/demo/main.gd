extends Node3D
## Gives the fabric material its packed data (lcsn pack --format godot output, committed in
## lcsn_data/). Any of LcsnLoader's inputs works here: NAME.tex.json, or the asset
## res://.../NAME.lcsn.json itself when the addon's importer is enabled (Godot 4.5+).

const DATA := "res://lcsn_data/fig6-fabric-weave.image.tres"
# preload, not the global class name LcsnLoader: it resolves on the project's first open too.
const Loader := preload("res://addons/lcsn/lcsn_loader.gd")


func _ready() -> void:
	var mat := $Plane.material_override as ShaderMaterial   # shared with $Sphere
	if not Loader.apply(mat, DATA):
		push_error("lcsn demo: could not load %s" % DATA)


## F toggles the anti-aliasing (the shader's anti_alias uniform: filtered by each pixel's footprint
## or point-sampled; watch the plane's far edge).
func _unhandled_input(event: InputEvent) -> void:
	if event is InputEventKey and event.pressed and not event.echo and event.keycode == KEY_F:
		var mat := $Plane.material_override as ShaderMaterial
		var v = mat.get_shader_parameter("anti_alias")  # null until set: the shader's default, true
		var on: bool = true if v == null else bool(v)
		mat.set_shader_parameter("anti_alias", not on)
		print("lcsn demo: anti_alias %s" % ("off" if on else "on"))
