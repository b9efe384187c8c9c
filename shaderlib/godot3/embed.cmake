# cmake -DIN=lcsn.godot3.glsl -DOUT=godot3_library.inc -P embed.cmake: a generated library file's text
# as a C++ raw string literal, #included by authoring/src/pack.cpp (lcsn pack --format godot3) and
# authoring/src/specialize.cpp (the specialised shaders), so the tool always writes the committed,
# generated files and nothing else (shaderlib/CMakeLists.txt lists them).
file(READ "${IN}" text)
set(delim "lcsn_godot3")
string(FIND "${text}" ")${delim}\"" clash)
if(NOT clash EQUAL -1)
  message(FATAL_ERROR "${IN} contains the raw-string delimiter )${delim}\"")
endif()
file(WRITE "${OUT}.tmp" "// GENERATED from ${IN} by shaderlib/godot3/embed.cmake -- do not edit.\nR\"${delim}(${text})${delim}\"\n")
file(RENAME "${OUT}.tmp" "${OUT}")
