# GPU parity harness (docs/shaderlib.md, "The parity harness"). Every test here FAILS (never skips)
# when a compiler, driver or tool is missing: glslangValidator, spirv-cross, EGL with an OpenGL 4.x
# core and an OpenGL ES 3.0 context (Mesa llvmpipe through EGL_PLATFORM_SURFACELESS_MESA here).
if(NOT TARGET lcsn_gl)
  add_subdirectory(${PROJECT_SOURCE_DIR}/shaderlib ${CMAKE_BINARY_DIR}/shaderlib)
endif()

# The generated dialects must match shaderlib/src/lcsn.lcsl (the generator regenerates into a temp folder).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME shaderlib.generated_files_up_to_date
         COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/shaderlib/generate.py --check)

# The library's GLSL dialect rendered as C++ (test only; see test_shader_on_cpu.cpp).
set(LCSN_SHADER_CPP ${CMAKE_CURRENT_BINARY_DIR}/generated/lcsn_shader.hpp)
add_custom_command(OUTPUT ${LCSN_SHADER_CPP}
  COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/shaderlib/generate.py --cpp ${LCSN_SHADER_CPP}
  DEPENDS ${PROJECT_SOURCE_DIR}/shaderlib/src/lcsn.lcsl ${PROJECT_SOURCE_DIR}/shaderlib/generate.py
  COMMENT "shaderlib: C++ rendition of the GLSL dialect for the shader-on-CPU test")

file(GLOB LCSN_GPU_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(lcsn_gpu_tests ${LCSN_GPU_TESTS} ${LCSN_SHADER_CPP})
target_include_directories(lcsn_gpu_tests PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(lcsn_gpu_tests PRIVATE lcsn::gl lcsn::core GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_options(lcsn_gpu_tests PRIVATE ${LCSN_STRICT_FP})
target_compile_definitions(lcsn_gpu_tests PRIVATE LCSN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The C++ rendition of the library (lcsn_shader.hpp) with both per-point kernel loops compiled in
# beside the per-impulse ones (off in the library by default), so that ShaderOnCpu's bit-exact and
# filtered checks cover both, chosen per layer; every file of this target sees the same macros.
target_compile_definitions(lcsn_gpu_tests PRIVATE LCSN_KERNEL_HOIST=1 LCSN_FILTER_HOIST=1)
# Mesa's shader cache goes to the build tree, never to the user's HOME (scripts/test.sh checks).
gtest_discover_tests(lcsn_gpu_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS gpu
                     ENVIRONMENT "XDG_CACHE_HOME=${CMAKE_CURRENT_BINARY_DIR}/cache")
# test_render_backend.cpp runs the built `lcsn` binary.
target_compile_definitions(lcsn_gpu_tests PRIVATE LCSN_CLI="$<TARGET_FILE:lcsn>")
add_dependencies(lcsn_gpu_tests lcsn)
# test_viewer.cpp runs the built `lcsn-view` under xvfb-run.
target_compile_definitions(lcsn_gpu_tests PRIVATE LCSN_VIEW="$<TARGET_FILE:lcsn-view>")
add_dependencies(lcsn_gpu_tests lcsn-view)
