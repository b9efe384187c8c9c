# lcsn in a real Godot 3.2 (Debian's godot3, GLES3 under xvfb-run; llvmpipe here): run_godot3.py packs
# an asset with `lcsn pack --format godot3`, renders it through the addon integrations/godot3/addons/lcsn
# and compares value and gradient with `lcsn render --reference`, float32 bit for bit read back
# (docs/integrations/godot3.md, "What is tested"). ctest label: integrations. A missing godot3 or
# xvfb-run is a failure, never a skip.
find_package(Python3 REQUIRED COMPONENTS Interpreter)

set(lcsn_g3_run ${CMAKE_CURRENT_SOURCE_DIR}/run_godot3.py)
# lcsn_godot3_test(NAME ASSET [run_godot3.py options])
function(lcsn_godot3_test name asset)
  add_test(NAME integrations.godot3.${name}
           COMMAND ${LCSN_HERMETIC} ${Python3_EXECUTABLE} ${lcsn_g3_run} --lcsn $<TARGET_FILE:lcsn>
                   --asset ${PROJECT_SOURCE_DIR}/examples/${asset} --work ${CMAKE_CURRENT_BINARY_DIR}/${name} ${ARGN})
  set_tests_properties(integrations.godot3.${name} PROPERTIES LABELS integrations TIMEOUT 180)
endfunction()

# LRP + spot layers, 4 kernels (Fig. 6; also: lcsn pack's own spatial shader on a 3D quad, and the
# same render against the asset at seed + 1, which must fail: the comparison can fail); density-layer
# fields (Fig. 8); Poisson impulses (Fig. 3a). Negative origins: negative cells, the integer split.
lcsn_godot3_test(fabric_weave fig6-fabric-weave.lcsn.json --origin=-4,-2 --scale 0.125 --pack-shader --also-wrong-seed)
lcsn_godot3_test(density_field fig8-two-kernels-density-field.lcsn.json --origin=-8,4 --scale 0.5 --size 32x32)
lcsn_godot3_test(poisson_irregular fig3a-irregular.lcsn.json --origin=-2.5,1.25 --scale 0.0625)
# The specialised shaders of lcsn pack (NAME.godot3.glsl: structure and data as constants), same checks.
lcsn_godot3_test(specialized_fabric_weave fig6-fabric-weave.lcsn.json --origin=-4,-2 --scale 0.125 --specialized --also-wrong-seed)
lcsn_godot3_test(specialized_density_field fig8-two-kernels-density-field.lcsn.json --origin=-8,4 --scale 0.5 --size 32x32 --specialized)

# Without Godot the test fails, and says why (here: $LCSN_GODOT3 names no program).
lcsn_godot3_test(missing_godot3_fails fig6-fabric-weave.lcsn.json)
set_tests_properties(integrations.godot3.missing_godot3_fails PROPERTIES
                     ENVIRONMENT LCSN_GODOT3=${CMAKE_CURRENT_BINARY_DIR}/no-such-godot3
                     PASS_REGULAR_EXPRESSION "godot3 test: FAIL: godot3 not found")

# The log filter drops only the known lines, by their exact text (a first-run line only before the banner).
add_test(NAME integrations.godot3.log_filter COMMAND ${Python3_EXECUTABLE} ${lcsn_g3_run} --self-test)
set_tests_properties(integrations.godot3.log_filter PROPERTIES LABELS integrations TIMEOUT 30)

# The addon's copy of the library is the generated file, byte for byte.
lcsn_copy_test(godot3_library ${PROJECT_SOURCE_DIR}/shaderlib/godot3/lcsn.godot3.glsl
               ${PROJECT_SOURCE_DIR}/integrations/godot3/addons/lcsn/lcsn.godot3.glsl)
