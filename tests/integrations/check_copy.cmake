# Fails unless COPY is byte-for-byte identical to ORIGINAL: the engine integrations ship copies of
# the generated shader library (shaderlib/), which must not drift. The message gives the cp
# command that refreshes the copy.
#   cmake -DORIGINAL=a -DCOPY=b -P check_copy.cmake
cmake_minimum_required(VERSION 3.16)
foreach(f ORIGINAL COPY)
  if(NOT EXISTS "${${f}}")
    message(FATAL_ERROR "${f} ${${f}} does not exist")
  endif()
endforeach()
file(SHA256 "${ORIGINAL}" a)
file(SHA256 "${COPY}" b)
file(SIZE "${ORIGINAL}" sa)
file(SIZE "${COPY}" sb)
if(NOT a STREQUAL b)
  message(FATAL_ERROR "${COPY} (${sb} bytes) differs from ${ORIGINAL} (${sa} bytes): the copy has drifted.\n"
                      "Refresh it with:  cp '${ORIGINAL}' '${COPY}'")
endif()
message(STATUS "identical: ${COPY} == ${ORIGINAL} (${sa} bytes)")
