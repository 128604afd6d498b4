# Writes sph_version.h with the git description of the source tree; touches it only on change.
execute_process(COMMAND git -C ${SRC} describe --always --dirty --abbrev=10
                OUTPUT_VARIABLE v OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE rc)
if(NOT rc EQUAL 0 OR v STREQUAL "")
  set(v "unknown")
endif()
set(txt "#define SPH_CODE_VERSION \"${v}\"\n#define SPH_GMSH_VERSION \"${GMSH_VERSION}\"\n#define SPH_FREEFEM_VERSION \"${FREEFEM_VERSION}\"\n")
if(EXISTS ${OUT})
  file(READ ${OUT} old)
endif()
if(NOT "${old}" STREQUAL "${txt}")
  file(WRITE ${OUT} "${txt}")
endif()
