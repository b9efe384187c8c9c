cmake_minimum_required(VERSION 3.22)
project(lcsn VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(LCSN_BUILD_TESTS "Build the test suite" ON)
option(LCSN_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; scripts/fuzz.sh)" OFF)

find_package(glm REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(OpenImageIO REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
find_package(Threads REQUIRED)

# The float evaluation order is part of the specification: no FMA contraction.
set(LCSN_STRICT_FP -ffp-contract=off)

add_subdirectory(authoring)
add_subdirectory(shaderlib)
add_subdirectory(tools)
if(LCSN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
elseif(LCSN_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
