find_package(GTest REQUIRED)
include(GoogleTest)

# Tests that start an external program (Godot, Chromium, Xvfb, npm) run it through hermetic.sh: its own
# temporary HOME, XDG folders, TMPDIR (browser profiles) and npm cache.
set(LCSN_HERMETIC sh ${CMAKE_CURRENT_SOURCE_DIR}/common/hermetic.sh)

# Unit tests: every tests/unit/test_*.cpp goes into one GoogleTest binary.
file(GLOB LCSN_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
add_executable(lcsn_unit_tests ${LCSN_UNIT_TESTS})
target_link_libraries(lcsn_unit_tests PRIVATE lcsn::core GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_options(lcsn_unit_tests PRIVATE ${LCSN_STRICT_FP})
target_compile_definitions(lcsn_unit_tests PRIVATE
  LCSN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  LCSN_CLI="$<TARGET_FILE:lcsn>")
add_dependencies(lcsn_unit_tests lcsn)
gtest_discover_tests(lcsn_unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
add_subdirectory(gpu)
add_subdirectory(integrations)
add_subdirectory(web)
add_subdirectory(lean)
add_subdirectory(fuzz)
