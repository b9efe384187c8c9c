# The `lcsn` command line.

# The lean build (LCSN_LEAN): validate, info and pack only, linking lcsn::model (C++17 + GLM,
# nlohmann-json, CLI11; docs/building.md). Same command sources as the full tool.
if(LCSN_LEAN)
  add_executable(lcsn ${CMAKE_CURRENT_SOURCE_DIR}/lean/main.cpp ${CMAKE_CURRENT_SOURCE_DIR}/lcsn/cli.cpp
                      ${CMAKE_CURRENT_SOURCE_DIR}/lcsn/cmd_info.cpp ${CMAKE_CURRENT_SOURCE_DIR}/lcsn/cmd_pack.cpp
                      ${CMAKE_CURRENT_SOURCE_DIR}/lcsn/cmd_validate.cpp)
  target_link_libraries(lcsn PRIVATE lcsn::model nlohmann_json::nlohmann_json)
  target_compile_options(lcsn PRIVATE -Wall -Wextra)
  target_compile_definitions(lcsn PRIVATE LCSN_VERSION="${PROJECT_VERSION}")
  return()
endif()

find_package(PkgConfig REQUIRED)
# `lcsn serve` (the web editor's local server): Debian's libcpp-httplib-dev (scripts/setup.sh installs it).
pkg_check_modules(CPP_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

# Where the web editor (integrations/web) is built: `lcsn serve`'s default --root, the target below
# and the web tests (tests/web) all use this folder, never the source tree.
set(LCSN_WEB_DIST_DIR ${PROJECT_BINARY_DIR}/web/dist CACHE INTERNAL "web editor build output")

file(GLOB LCSN_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lcsn/*.cpp)
add_executable(lcsn ${LCSN_CLI_SOURCES})
target_link_libraries(lcsn PRIVATE lcsn::core lcsn::gl nlohmann_json::nlohmann_json PkgConfig::CPP_HTTPLIB)
target_compile_options(lcsn PRIVATE -Wall -Wextra)
target_compile_definitions(lcsn PRIVATE LCSN_VERSION="${PROJECT_VERSION}")
target_compile_definitions(lcsn PRIVATE LCSN_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
target_compile_definitions(lcsn PRIVATE LCSN_WEB_DIST_DIR="${LCSN_WEB_DIST_DIR}")

# `cmake --build BUILD --target lcsn_web`: builds the editor into LCSN_WEB_DIST_DIR (needs `npm ci` in
# integrations/web first; scripts/setup.sh runs it). Not part of `all`: the C++ build needs no Node.js.
find_program(LCSN_NPM npm)
if(LCSN_NPM)
  add_custom_target(lcsn_web
    COMMAND ${LCSN_NPM} run build -- --outDir ${LCSN_WEB_DIST_DIR} --emptyOutDir
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/integrations/web
    COMMENT "Building the web editor into ${LCSN_WEB_DIST_DIR}"
    VERBATIM)
endif()
add_subdirectory(view)
