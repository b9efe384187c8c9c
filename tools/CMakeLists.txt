# The `lcsn` command line.
file(GLOB LCSN_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lcsn/*.cpp)
add_executable(lcsn ${LCSN_CLI_SOURCES})
target_link_libraries(lcsn PRIVATE lcsn::core lcsn::gl nlohmann_json::nlohmann_json)
target_compile_options(lcsn PRIVATE -Wall -Wextra)
target_compile_definitions(lcsn PRIVATE LCSN_VERSION="${PROJECT_VERSION}")
target_compile_definitions(lcsn PRIVATE LCSN_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
add_subdirectory(view)
