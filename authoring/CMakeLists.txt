# The C++ core: model, compiler, CPU reference evaluator, renderer, asset format, image I/O.
file(GLOB LCSN_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(lcsn_core STATIC ${LCSN_CORE_SOURCES})
add_library(lcsn::core ALIAS lcsn_core)
target_include_directories(lcsn_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(lcsn_core
  PUBLIC glm::glm Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json OpenImageIO::OpenImageIO ${OpenCV_LIBS})
target_include_directories(lcsn_core PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_options(lcsn_core PRIVATE ${LCSN_STRICT_FP} -Wall -Wextra)
