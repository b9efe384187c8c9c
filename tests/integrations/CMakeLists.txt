# Engine integrations (integrations/): the shipped copies of the shader library are byte-identical
# to shaderlib/, and the engine-side HLSL (Unity Custom Function wrappers and sample shader, Unreal
# .ush files) compiles with glslang's HLSL front end, through every data path the wrappers offer.
# ctest label: integrations. A missing glslangValidator is a failure, never a skip.
# No engine runs here: Unity, Unreal and Godot themselves are not exercised (docs/integrations/).

find_program(LCSN_INTEGRATIONS_GLSLANG glslangValidator)   # $LCSN_GLSLANG overrides at test time

set(lcsn_int_src ${PROJECT_SOURCE_DIR}/integrations)
set(lcsn_int_tests ${CMAKE_CURRENT_SOURCE_DIR})
set(lcsn_int_out ${CMAKE_CURRENT_BINARY_DIR})

# --- byte-identical copies --------------------------------------------------------------------
function(lcsn_copy_test name original copy)
  add_test(NAME integrations.copy.${name}
           COMMAND ${CMAKE_COMMAND} -DORIGINAL=${original} -DCOPY=${copy} -P ${lcsn_int_tests}/check_copy.cmake)
  set_tests_properties(integrations.copy.${name} PROPERTIES LABELS integrations TIMEOUT 30)
endfunction()
lcsn_copy_test(unity_hlsl ${PROJECT_SOURCE_DIR}/shaderlib/hlsl/lcsn.hlsl ${lcsn_int_src}/unity/Runtime/Shaders/lcsn.hlsl)
lcsn_copy_test(unreal_ush ${PROJECT_SOURCE_DIR}/shaderlib/hlsl/lcsn.hlsl ${lcsn_int_src}/unreal/LcsnSpotNoise/Shaders/Private/lcsn.ush)
lcsn_copy_test(godot_gdshaderinc ${PROJECT_SOURCE_DIR}/shaderlib/godot/lcsn.gdshaderinc ${lcsn_int_src}/godot/addons/lcsn/lcsn.gdshaderinc)

# --- glslang HLSL compiles --------------------------------------------------------------------
# lcsn_hlsl_test(NAME SRC ENTRY INCLUDES DEFINES [extra -D args]); INCLUDES and DEFINES '|'-separated.
function(lcsn_hlsl_test name src entry includes defines)
  add_test(NAME integrations.hlsl.${name}
           COMMAND ${CMAKE_COMMAND} -DGLSLANG=${LCSN_INTEGRATIONS_GLSLANG} -DSRC=${src} -DENTRY=${entry}
                   "-DINCLUDES=${includes}" "-DDEFINES=${defines}" -DOUT=${lcsn_int_out}/spv/${name}.spv
                   ${ARGN} -P ${lcsn_int_tests}/glslang_compile.cmake)
  set_tests_properties(integrations.hlsl.${name} PROPERTIES LABELS integrations TIMEOUT 60)
endfunction()

set(unity_shaders ${lcsn_int_src}/unity/Runtime/Shaders)
set(unreal_shaders ${lcsn_int_src}/unreal/LcsnSpotNoise/Shaders/Private)

# Unity: every Shader Graph Custom Function entry point, texture and vector-array paths, and with
# the optional features compiled out.
lcsn_hlsl_test(unity_shadergraph_texture ${lcsn_int_tests}/hlsl/unity_shadergraph.hlsl main ${unity_shaders} "LCSN_DATA_TEXTURE=1")
lcsn_hlsl_test(unity_shadergraph_array ${lcsn_int_tests}/hlsl/unity_shadergraph.hlsl main ${unity_shaders} "LCSN_DATA_TEXTURE=0|LCSN_DATA_SIZE=256")
lcsn_hlsl_test(unity_shadergraph_minimal ${lcsn_int_tests}/hlsl/unity_shadergraph.hlsl main ${unity_shaders}
               "LCSN_DATA_TEXTURE=0|LCSN_DATA_SIZE=128|LCSN_ENABLE_LRP=0|LCSN_ENABLE_DENSITY_LAYERS=0|LCSN_MAX_IMPULSES=16|LCSN_MAX_GAUSSIANS=4")

# Unity: the HLSLPROGRAM block of the sample shader LCSN/Unlit (fragment entry frag), both keyword
# variants, with a stub UnityCG.cginc and the package visible as Packages/com.lcsn.spotnoise.
set(unity_pkg_root ${lcsn_int_out}/unity_packages)
file(MAKE_DIRECTORY ${unity_pkg_root}/Packages)
file(CREATE_LINK ${lcsn_int_src}/unity ${unity_pkg_root}/Packages/com.lcsn.spotnoise SYMBOLIC)
foreach(variant texture array)
  set(defs "")
  if(variant STREQUAL "array")
    set(defs "LCSN_USE_ARRAY=1")
  endif()
  lcsn_hlsl_test(unity_unlit_shader_${variant} none frag ${unity_pkg_root} "${defs}"
                 -DUNITY_SHADER=${unity_shaders}/LcsnUnlit.shader -DSTUB_DIR=${lcsn_int_tests}/unity_stub)
endforeach()

# Unreal: the .ush as it is (a global shader's use), both data paths; and the Custom-node wrappers
# with the default global texture and with a material-style texture name (Additional Defines).
lcsn_hlsl_test(unreal_ush_texture ${lcsn_int_tests}/hlsl/unreal_ush.hlsl main ${unreal_shaders} "LCSN_DATA_TEXTURE=1")
lcsn_hlsl_test(unreal_ush_array ${lcsn_int_tests}/hlsl/unreal_ush.hlsl main ${unreal_shaders} "LCSN_DATA_TEXTURE=0|LCSN_DATA_SIZE=256")
lcsn_hlsl_test(unreal_material_customnode ${lcsn_int_tests}/hlsl/unreal_material.hlsl main ${unreal_shaders} "LCSN_UE_RELATIVE_INCLUDE=1")
lcsn_hlsl_test(unreal_material_named_texture ${lcsn_int_tests}/hlsl/unreal_material.hlsl main ${unreal_shaders}
               "LCSN_UE_RELATIVE_INCLUDE=1|LCSN_UE_TEST_NAMED_TEXTURE=1")

# The check itself must fail on broken code: a wrapper calling an entry point that does not exist.
# (EXPECT_FAIL: passes only when glslangValidator runs and rejects the call to LcsnEval_float.)
lcsn_hlsl_test(rejects_broken_wrapper ${lcsn_int_tests}/hlsl/broken.hlsl main ${unity_shaders} "LCSN_DATA_TEXTURE=1" -DEXPECT_FAIL=LcsnEval_float)

# Godot 4 example shaders, approximated as GLSL ES 3.00 (not Godot's parser; see the script).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(godot_addon ${lcsn_int_src}/godot/addons/lcsn)
add_test(NAME integrations.godot.examples_as_glsl_es
         COMMAND Python3::Interpreter ${lcsn_int_tests}/godot_as_glsl_es.py "${LCSN_INTEGRATIONS_GLSLANG}"
                 ${godot_addon} ${lcsn_int_out}/godot
                 ${godot_addon}/fabric_spatial.gdshader ${godot_addon}/canvas_item.gdshader ${godot_addon}/baked.gdshader
                 ${godot_addon}/lcsn_spatial.gdshader ${godot_addon}/lcsn_canvas.gdshader)
set_tests_properties(integrations.godot.examples_as_glsl_es PROPERTIES LABELS integrations TIMEOUT 60)

# Real engines: Godot 4.6 (its official web export in headless Chromium) and Godot 3.2 (Debian's
# godot3 under Xvfb).
add_subdirectory(godot)
add_subdirectory(godot4)
add_subdirectory(godot3)
