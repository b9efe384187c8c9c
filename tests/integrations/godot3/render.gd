# Run by run_godot3.py: godot3 --video-driver GLES3 --path PROJECT -s render.gd. Reads
# res://lcsn_test.json, renders
#   1. the readback viewport: readback.shader.in (flattened by the addon's LcsnLoader) on a
#      ColorRect, data from lcsn pack's NAME.tex.f32 through LcsnLoader.load_texture; saved raw
#      (RGBA8, row 0 at the top) as readback.rgba8, and as readback.png for people;
#   2. when "pack_shader" is set: lcsn pack's NAME.godot3.shader, and the addon's template
#      example_spatial.shader.in through LcsnLoader.make_shader, each on a lit quad in a 3D viewport
#      (they compile and run in Godot 3's spatial pipeline), saved as pack_shader.rgba8 / .png and
#      example_shader.rgba8 / .png;
# then prints LCSN_GODOT3_DONE. Godot's own errors go to the log the driver checks.
extends SceneTree

func _init():
	var f = File.new()
	f.open("res://lcsn_test.json", File.READ)
	var cfg = parse_json(f.get_as_text())
	f.close()
	var loader = load("res://addons/lcsn/lcsn_loader.gd")
	var w = int(cfg["width"])
	var h = int(cfg["height"])
	var tex = loader.load_texture(cfg["data"])
	if tex == null:
		quit()
		return

	var vp = Viewport.new()
	vp.size = Vector2(4 * w, h)
	vp.usage = Viewport.USAGE_2D
	vp.hdr = false                       # RGBA8: the bytes written are the bytes read
	vp.render_target_update_mode = Viewport.UPDATE_ALWAYS
	var rect = ColorRect.new()
	rect.rect_size = Vector2(4 * w, h)
	var mat = ShaderMaterial.new()
	mat.shader = loader.make_shader("res://readback.shader.in")
	mat.set_shader_param("lcsn_data_tex", tex)
	mat.set_shader_param("lcsn_test_origin", Vector2(cfg["origin"][0], cfg["origin"][1]))
	mat.set_shader_param("lcsn_test_scale", float(cfg["scale"]))
	mat.set_shader_param("lcsn_test_width", w)
	mat.set_shader_param("lcsn_test_height", h)
	rect.material = mat
	vp.add_child(rect)
	get_root().add_child(vp)

	var vp3 = null
	var vpx = null
	if cfg["pack_shader"] != "":
		vp3 = spatial_viewport(load(cfg["pack_shader"]), tex)
		get_root().add_child(vp3)
		vpx = spatial_viewport(loader.make_shader("res://addons/lcsn/example_spatial.shader.in"), tex)
		get_root().add_child(vpx)

	yield(self, "idle_frame")
	yield(self, "idle_frame")
	save(vp, "readback")
	if vp3 != null:
		save(vp3, "pack_shader")
		save(vpx, "example_shader")
	print("LCSN_GODOT3_DONE")
	quit()

func save(viewport, name):
	var img = viewport.get_texture().get_data()
	img.flip_y()                         # render targets come back bottom row first
	img.convert(Image.FORMAT_RGBA8)
	var out = File.new()
	out.open("res://%s.rgba8" % name, File.WRITE)
	out.store_buffer(img.get_data())
	out.close()
	img.save_png("res://%s.png" % name)

func spatial_viewport(shader, tex):
	var vp3 = Viewport.new()
	vp3.size = Vector2(64, 64)
	vp3.render_target_update_mode = Viewport.UPDATE_ALWAYS
	vp3.own_world = true
	var cam = Camera.new()
	cam.translation = Vector3(0, 0, 1.2)
	vp3.add_child(cam)
	var light = DirectionalLight.new()
	vp3.add_child(light)
	var quad = MeshInstance.new()
	quad.mesh = QuadMesh.new()
	var mat3 = ShaderMaterial.new()
	mat3.shader = shader
	mat3.set_shader_param("lcsn_data_tex", tex)
	quad.material_override = mat3
	vp3.add_child(quad)
	return vp3
