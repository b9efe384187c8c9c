# `lcsn-view ASSET`: an interactive GLFW viewer of an asset, rendered by lcsn::gl::GpuRenderer.
# Needs GLFW 3.3 (Debian: libglfw3-dev); windowed tests run under Xvfb (xvfb-run, packages xvfb xauth).
find_package(glfw3 3.3 REQUIRED)
add_executable(lcsn-view ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
target_link_libraries(lcsn-view PRIVATE lcsn::gl lcsn::core glfw)
target_compile_options(lcsn-view PRIVATE -Wall -Wextra)
