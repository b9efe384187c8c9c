# Fuzz targets (docs/reliability.md): asset, asset_full, image, pack_read, serve (fuzz_NAME.cpp says
# what each checks; asset_full is fuzz_asset.cpp with LCSN_FUZZ_ASSET_FULL: no bound on the models
# compiled). Built two ways:
#  - LCSN_FUZZ=ON, by clang (scripts/fuzz.sh: its own build folder build/fuzz, every file compiled with
#    -fsanitize=fuzzer-no-link,address,undefined): libFuzzer binaries lcsn_fuzz_NAME;
#  - in the tests build (g++): the same targets with standalone_main.cpp, which replay the seeds and
#    every kept finding (ctest fuzz.replay.NAME, label fuzz-replay, seconds); and ctest label `fuzz`:
#    fuzz.build (scripts/fuzz.sh --build) then fuzz.run.NAME (scripts/fuzz.sh NAME 20, 20 s each).
set(fuzz_dir ${CMAKE_CURRENT_SOURCE_DIR})
set(LCSN_FUZZ_TARGETS asset asset_full image pack_read serve)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LCSN_FUZZ_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

foreach(name ${LCSN_FUZZ_TARGETS})
  set(t lcsn_fuzz_${name})
  if(name STREQUAL "asset_full")
    add_executable(${t} ${fuzz_dir}/fuzz_asset.cpp)
    target_compile_definitions(${t} PRIVATE LCSN_FUZZ_ASSET_FULL=1)
  else()
    add_executable(${t} ${fuzz_dir}/fuzz_${name}.cpp)
  endif()
  target_link_libraries(${t} PRIVATE lcsn::core nlohmann_json::nlohmann_json OpenImageIO::OpenImageIO)
  target_compile_options(${t} PRIVATE ${LCSN_STRICT_FP})
  if(LCSN_FUZZ)
    target_link_options(${t} PRIVATE -fsanitize=fuzzer)
  else()
    target_sources(${t} PRIVATE ${fuzz_dir}/standalone_main.cpp)
  endif()
endforeach()
# The server target runs `lcsn serve`'s own EditorServer (and `lcsn info`'s texture_info).
target_sources(lcsn_fuzz_serve PRIVATE ${PROJECT_SOURCE_DIR}/tools/lcsn/serve_server.cpp
                                       ${PROJECT_SOURCE_DIR}/tools/lcsn/cmd_info.cpp
                                       ${PROJECT_SOURCE_DIR}/tools/lcsn/cli.cpp)
target_include_directories(lcsn_fuzz_serve PRIVATE ${PROJECT_SOURCE_DIR}/tools/lcsn)
target_link_libraries(lcsn_fuzz_serve PRIVATE PkgConfig::LCSN_FUZZ_HTTPLIB)

if(NOT LCSN_FUZZ)
  # Replays: the committed seeds, the examples (asset) and every finding kept in regressions/NAME.
  foreach(name ${LCSN_FUZZ_TARGETS})
    set(inputs ${fuzz_dir}/seeds/${name} ${fuzz_dir}/regressions/${name})
    if(name MATCHES "^asset")
      set(inputs ${fuzz_dir}/seeds/asset ${fuzz_dir}/regressions/asset ${PROJECT_SOURCE_DIR}/examples)
    endif()
    add_test(NAME fuzz.replay.${name} COMMAND lcsn_fuzz_${name} ${inputs})
    set_tests_properties(fuzz.replay.${name} PROPERTIES LABELS fuzz-replay TIMEOUT 300
                         ENVIRONMENT "TMPDIR=${CMAKE_CURRENT_BINARY_DIR}")
  endforeach()
  # libFuzzer runs, 20 s per target, in scripts/fuzz.sh's own clang build (built once by fuzz.build).
  add_test(NAME fuzz.build COMMAND ${LCSN_HERMETIC} bash ${PROJECT_SOURCE_DIR}/scripts/fuzz.sh --build)
  set_tests_properties(fuzz.build PROPERTIES LABELS fuzz FIXTURES_SETUP lcsn_fuzz_build TIMEOUT 3000)
  foreach(name ${LCSN_FUZZ_TARGETS})
    add_test(NAME fuzz.run.${name} COMMAND ${LCSN_HERMETIC} bash ${PROJECT_SOURCE_DIR}/scripts/fuzz.sh ${name} 20)
    set_tests_properties(fuzz.run.${name} PROPERTIES LABELS fuzz FIXTURES_REQUIRED lcsn_fuzz_build TIMEOUT 300)
  endforeach()
endif()
