# The demo's committed data (integrations/godot/demo/lcsn_data/NAME.image.tres) is what
# `lcsn pack --format godot` writes today. -DLCSN=binary -DASSET=... -DCOMMITTED=... -DOUT=dir
file(REMOVE_RECURSE ${OUT})
execute_process(COMMAND ${LCSN} pack ${ASSET} -o ${OUT} --format godot RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "lcsn pack ${ASSET} failed (${rc}): ${err}")
endif()
get_filename_component(name ${COMMITTED} NAME)
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${OUT}/${name} ${COMMITTED} RESULT_VARIABLE diff)
if(NOT diff EQUAL 0)
  message(FATAL_ERROR "${COMMITTED} differs from `lcsn pack ${ASSET} --format godot`'s ${name}: regenerate it (integrations/godot/demo/README.md)")
endif()
