# The C++ core, in two static libraries:
#   lcsn_model (lcsn::model)  model, asset format, compiler, statistics, CPU reference evaluator,
#                             renderer, GPU packing and packed files: everything validate, info,
#                             pack and the GL runtime need
#   lcsn_core  (lcsn::core)   lcsn_model + by-example fitting and image files (fit_*, image_io)
# The full build links OpenImageIO and OpenCV into both (density-profile images and the EXR in
# lcsn_model, the DFT of the statistics). The lean build (LCSN_LEAN) builds lcsn_model alone with
# authoring/lean/include standing in for those two (README.md there): C++17 and header-only libraries.
file(GLOB LCSN_ALL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
set(LCSN_FIT_IMAGE_REGEX "/(fit_[^/]*|image_io)\\.cpp$")
set(LCSN_MODEL_SOURCES ${LCSN_ALL_SOURCES})
list(FILTER LCSN_MODEL_SOURCES EXCLUDE REGEX ${LCSN_FIT_IMAGE_REGEX})
set(LCSN_FIT_IMAGE_SOURCES ${LCSN_ALL_SOURCES})
list(FILTER LCSN_FIT_IMAGE_SOURCES INCLUDE REGEX ${LCSN_FIT_IMAGE_REGEX})

add_library(lcsn_model STATIC ${LCSN_MODEL_SOURCES})
add_library(lcsn::model ALIAS lcsn_model)
target_include_directories(lcsn_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(lcsn_model PUBLIC glm::glm Threads::Threads PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(lcsn_model PRIVATE ${LCSN_STRICT_FP} -Wall -Wextra)
if(LCSN_LEAN)
  # Before the system folders: <OpenImageIO/imageio.h> and <opencv2/core.hpp> are the stand-ins.
  target_include_directories(lcsn_model BEFORE PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/lean/include)
  target_compile_definitions(lcsn_model PUBLIC LCSN_LEAN=1)
else()
  target_link_libraries(lcsn_model PRIVATE OpenImageIO::OpenImageIO ${OpenCV_LIBS})
  target_include_directories(lcsn_model PRIVATE ${OpenCV_INCLUDE_DIRS})

  add_library(lcsn_core STATIC ${LCSN_FIT_IMAGE_SOURCES})
  add_library(lcsn::core ALIAS lcsn_core)
  target_link_libraries(lcsn_core
    PUBLIC lcsn_model
    PRIVATE nlohmann_json::nlohmann_json OpenImageIO::OpenImageIO ${OpenCV_LIBS})
  target_include_directories(lcsn_core PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_compile_options(lcsn_core PRIVATE ${LCSN_STRICT_FP} -Wall -Wextra)
endif()
