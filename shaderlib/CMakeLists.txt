# lcsn GL runtime: headless EGL contexts, a GL entry-point loader, shader programs with file/line
# error reports, data upload paths and GpuRenderer (see runtime/include/lcsn/gl/*.hpp).
# Used by tests/gpu; the tools (lcsn render --backend gl, lcsn-view, lcsn bench --backend gl) can
# add_subdirectory(shaderlib) and link lcsn::gl. Needs the EGL and GL headers (libegl-dev, libgl-dev).
# Links lcsn::model only: a GL benchmark or parity binary needs EGL/GL and no OpenImageIO / OpenCV
# when lcsn_model is the lean one.
if(NOT TARGET lcsn_gl AND NOT LCSN_LEAN)
  find_package(OpenGL REQUIRED COMPONENTS EGL)
  add_library(lcsn_gl STATIC ${CMAKE_CURRENT_LIST_DIR}/runtime/src/gl.cpp ${CMAKE_CURRENT_LIST_DIR}/runtime/src/shaderlib.cpp)
  add_library(lcsn::gl ALIAS lcsn_gl)
  target_include_directories(lcsn_gl PUBLIC ${CMAKE_CURRENT_LIST_DIR}/runtime/include)
  target_link_libraries(lcsn_gl PUBLIC lcsn::model OpenGL::EGL)
  target_compile_definitions(lcsn_gl PRIVATE LCSN_SHADERLIB_SOURCE_DIR="${CMAKE_CURRENT_LIST_DIR}")
  target_compile_options(lcsn_gl PRIVATE ${LCSN_STRICT_FP} -Wall -Wextra)
endif()

# The generated library files embedded in lcsn_model as strings: the flattened Godot 3 library for
# `lcsn pack --format godot3` (the tool writes exactly shaderlib/godot3/lcsn.godot3.glsl), and every
# dialect's file plus the Godot 3 specialisation template for the specialised shaders of
# authoring/src/specialize.cpp (lcsn pack --format glsl|glsl-es|hlsl|godot|godot3), and the Godot addon's
# generic spatial shader, the body of --format godot-project's ready NAME.gdshader. No Python at build
# or run time: the files are the committed, generated ones.
if(TARGET lcsn_model AND NOT TARGET lcsn_godot3_library)
  set(lcsn_embedded
    "godot3/lcsn.godot3.glsl|godot3_library"
    "glsl/lcsn.glsl|library_glsl"
    "glsl/lcsn_es.glsl|library_es"
    "hlsl/lcsn.hlsl|library_hlsl"
    "godot/lcsn.gdshaderinc|library_godot"
    "godot3/lcsn.godot3.template.glsl|library_godot3_template"
    "../integrations/godot/addons/lcsn/lcsn_spatial.gdshader|godot_generic_spatial")
  set(lcsn_embedded_outputs "")
  foreach(entry ${lcsn_embedded})
    string(REPLACE "|" ";" parts "${entry}")
    list(GET parts 0 src)
    list(GET parts 1 inc)
    set(in ${CMAKE_CURRENT_LIST_DIR}/${src})
    set(out ${CMAKE_CURRENT_BINARY_DIR}/generated/lcsn/${inc}.inc)
    add_custom_command(OUTPUT ${out}
                       COMMAND ${CMAKE_COMMAND} -DIN=${in} -DOUT=${out} -P ${CMAKE_CURRENT_LIST_DIR}/godot3/embed.cmake
                       DEPENDS ${in} ${CMAKE_CURRENT_LIST_DIR}/godot3/embed.cmake
                       COMMENT "Embedding shaderlib/${src}")
    list(APPEND lcsn_embedded_outputs ${out})
  endforeach()
  add_custom_target(lcsn_godot3_library DEPENDS ${lcsn_embedded_outputs})
  add_dependencies(lcsn_model lcsn_godot3_library)
  target_include_directories(lcsn_model PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
endif()
