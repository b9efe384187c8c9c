@tool
extends EditorPlugin
# The addon needs no editor integration: the include, the example shaders and LcsnLoader
# (lcsn_loader.gd, a global class) work as plain files. This script only exists because
# plugin.cfg requires one.
