cmake_minimum_required(VERSION 3.22)
project(lcsn VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(LCSN_BUILD_TESTS "Build the test suite" ON)
# The lean lcsn: validate, info and pack only, from a C++17 compiler and header-only libraries
# (GLM, nlohmann-json, CLI11); no OpenImageIO, OpenCV, GL, glslang or tests (docs/building.md).
option(LCSN_LEAN "Build only the lean lcsn tool (validate, info, pack)" OFF)
option(LCSN_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; scripts/fuzz.sh)" OFF)

find_package(glm REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Threads REQUIRED)
if(NOT LCSN_LEAN)
  find_package(OpenImageIO REQUIRED)
  find_package(OpenCV REQUIRED COMPONENTS core imgproc)
endif()

# The float evaluation order is part of the specification: no FMA contraction.
set(LCSN_STRICT_FP -ffp-contract=off)

add_subdirectory(authoring)
add_subdirectory(shaderlib)
add_subdirectory(tools)
if(LCSN_BUILD_TESTS AND NOT LCSN_LEAN)
  enable_testing()
  add_subdirectory(tests)
elseif(LCSN_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
