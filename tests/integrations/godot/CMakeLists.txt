# The Godot 4 addon's files read by real Godot-format parsers, no Godot needed: every GDScript file
# parsed and linted by gdtoolkit 4.5.0, every .tres / .tscn parsed by godot-parser 0.1.7 with
# structure checks, and `lcsn pack --format godot-project` output checked the same way.
# The parsers live in the virtual environment LCSN_PYVENV (scripts/setup.sh installs
# requirements.txt there); a missing one is a failure with a message, never a skip.
set(LCSN_PYVENV ${PROJECT_SOURCE_DIR}/build/pyvenv CACHE PATH "Python virtual environment with gdtoolkit and godot-parser")
set(godot_src ${PROJECT_SOURCE_DIR}/integrations/godot)

# Under hermetic.sh: gdtoolkit caches its compiled grammar in ~/.cache/gdtoolkit.
add_test(NAME integrations.godot.files
         COMMAND ${LCSN_HERMETIC} ${LCSN_PYVENV}/bin/python ${CMAKE_CURRENT_SOURCE_DIR}/check_godot_files.py
                 --lcsn $<TARGET_FILE:lcsn> ${PROJECT_SOURCE_DIR}/examples
                 ${godot_src}/addons/lcsn ${godot_src}/demo)
set_tests_properties(integrations.godot.files PROPERTIES LABELS integrations TIMEOUT 300)

# The addon's ready-made example files (a specialised .gdshader, the packed .image.tres and a
# preview .png per asset in examples/) are what scripts/godot-examples.sh writes today.
add_test(NAME integrations.godot.examples_up_to_date
         COMMAND ${CMAKE_COMMAND} -DSCRIPT=${PROJECT_SOURCE_DIR}/scripts/godot-examples.sh -DLCSN=$<TARGET_FILE:lcsn>
                 -DCOMMITTED=${godot_src}/addons/lcsn/examples -DOUT=${CMAKE_CURRENT_BINARY_DIR}/examples
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_examples.cmake)
set_tests_properties(integrations.godot.examples_up_to_date PROPERTIES LABELS integrations TIMEOUT 300)

# The Asset Library zip (scripts/package-godot-addon.sh): the addon only, complete, versioned.
add_test(NAME integrations.godot.package
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_package.py ${PROJECT_SOURCE_DIR} ${PROJECT_VERSION})
set_tests_properties(integrations.godot.package PROPERTIES LABELS integrations TIMEOUT 60)
