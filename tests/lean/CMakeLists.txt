# The lean lcsn (LCSN_LEAN, docs/building.md) configured and built in a separate folder with the
# optional dependencies disabled, then compared with the full tool's pack output (check_lean.py).
# Label lean; a few minutes on 2 cores (it compiles the model sources again).
add_test(NAME lean.build_and_pack
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_lean.py ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/lean-build $<TARGET_FILE:lcsn> "${CMAKE_CXX_COMPILER_LAUNCHER}")
set_tests_properties(lean.build_and_pack PROPERTIES LABELS lean TIMEOUT 1200)
