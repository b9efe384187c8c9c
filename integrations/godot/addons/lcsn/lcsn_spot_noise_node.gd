@tool
class_name VisualShaderNodeLcsnSpotNoise
extends VisualShaderNodeCustom
## "LCSN Spot Noise" VisualShader node: UV in; value, gradient and normal out. Its shader code lives
## in lcsn_spot_noise_node.gdshaderinc (the tests compile it in Godot 4.6, with the call below).
## The data: the node's shader gets the uniform lcsn_data_tex; drag an asset's NAME.image.tres onto
## it in the ShaderMaterial. The class_name is what makes Godot list a custom node in the
## VisualShader editor (Textures > Noise); nothing else in the addon uses it.

const CALL := "lcsn_node_spot_noise(%s, %s, %s, %s, %s, %s);"


func _get_name() -> String:
	return "LCSN Spot Noise"


func _get_category() -> String:
	return "Textures/Noise"


func _get_description() -> String:
	return (
		"Locally Controlled Spot Noise (lcsn): value, gradient (per UV unit) and a NORMAL_MAP normal"
		+ " at UV. Set the material's lcsn_data_tex to an asset's .image.tres."
	)


func _get_return_icon_type() -> VisualShaderNode.PortType:
	return PORT_TYPE_SCALAR


func _get_input_port_count() -> int:
	return 3


func _get_input_port_name(port: int) -> String:
	return ["uv", "uv_scale", "bump"][port]


func _get_input_port_type(port: int) -> VisualShaderNode.PortType:
	return PORT_TYPE_VECTOR_2D if port == 0 else PORT_TYPE_SCALAR


func _get_output_port_count() -> int:
	return 3


func _get_output_port_name(port: int) -> String:
	return ["value", "gradient", "normal"][port]


func _get_output_port_type(port: int) -> VisualShaderNode.PortType:
	return [PORT_TYPE_SCALAR, PORT_TYPE_VECTOR_2D, PORT_TYPE_VECTOR_3D][port]


func _get_global_code(_mode: Shader.Mode) -> String:
	return '#include "res://addons/lcsn/lcsn_spot_noise_node.gdshaderinc"\n'


func _get_code(
	input_vars: Array[String], output_vars: Array[String], _mode: Shader.Mode,
	_type: VisualShader.Type
) -> String:
	# Unconnected inputs: UV, 8 texture units per UV unit, bump 0.02.
	var uv := input_vars[0] if not input_vars[0].is_empty() else "UV"
	var uv_scale := input_vars[1] if not input_vars[1].is_empty() else "8.0"
	var bump := input_vars[2] if not input_vars[2].is_empty() else "0.02"
	return CALL % [uv, uv_scale, bump, output_vars[0], output_vars[1], output_vars[2]]
