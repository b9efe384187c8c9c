# cmake -DIN=lcsn.godot3.glsl -DOUT=godot3_library.inc -P embed.cmake: the Godot 3 library text as a
# C++ raw string literal, #included by authoring/src/pack.cpp (lcsn pack --format godot3), so the
# tool always writes the committed, generated file and nothing else.
file(READ "${IN}" text)
set(delim "lcsn_godot3")
string(FIND "${text}" ")${delim}\"" clash)
if(NOT clash EQUAL -1)
  message(FATAL_ERROR "${IN} contains the raw-string delimiter )${delim}\"")
endif()
file(WRITE "${OUT}.tmp" "// GENERATED from ${IN} by shaderlib/godot3/embed.cmake -- do not edit.\nR\"${delim}(${text})${delim}\"\n")
file(RENAME "${OUT}.tmp" "${OUT}")
