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

# The flattened Godot 3 library (generated, committed) embedded in lcsn_model as a string for
# `lcsn pack --format godot3`: the tool writes exactly shaderlib/godot3/lcsn.godot3.glsl.
if(TARGET lcsn_model AND NOT TARGET lcsn_godot3_library)
  set(lcsn_godot3_glsl ${CMAKE_CURRENT_LIST_DIR}/godot3/lcsn.godot3.glsl)
  set(lcsn_godot3_inc ${CMAKE_CURRENT_BINARY_DIR}/generated/lcsn/godot3_library.inc)
  add_custom_command(OUTPUT ${lcsn_godot3_inc}
                     COMMAND ${CMAKE_COMMAND} -DIN=${lcsn_godot3_glsl} -DOUT=${lcsn_godot3_inc}
                             -P ${CMAKE_CURRENT_LIST_DIR}/godot3/embed.cmake
                     DEPENDS ${lcsn_godot3_glsl} ${CMAKE_CURRENT_LIST_DIR}/godot3/embed.cmake
                     COMMENT "Embedding the Godot 3 shader library")
  add_custom_target(lcsn_godot3_library DEPENDS ${lcsn_godot3_inc})
  add_dependencies(lcsn_model lcsn_godot3_library)
  target_include_directories(lcsn_model PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
endif()
