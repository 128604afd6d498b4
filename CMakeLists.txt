cmake_minimum_required(VERSION 3.25)
project(sphsolid VERSION 0.1 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# The instruction set: x86-64-v3 (AVX2) where the building machine has it, else x86-64-v2, and no FMA
# either way (-mno-fma: gcc 12 fuses a multiply-add in a vectorised loop tail even in ISO C mode), so
# that both builds give the same numbers bit for bit (README "Benchmark"); the binaries run where they
# are built. -DSPH_MARCH="..." chooses the flags.
if(NOT DEFINED SPH_MARCH)
  include(CheckCSourceRuns)
  check_c_source_runs("int main(void) { __builtin_cpu_init(); return !__builtin_cpu_supports(\"x86-64-v3\"); }"
                      SPH_CPU_X86_64_V3)
  if(SPH_CPU_X86_64_V3)
    set(SPH_MARCH "-march=x86-64-v3 -mno-fma")
  else()
    set(SPH_MARCH "-march=x86-64-v2")
  endif()
endif()
set(CMAKE_C_FLAGS_RELEASE "-O3 ${SPH_MARCH} -DNDEBUG")
add_compile_options(-Wall -Wextra -pedantic)

find_package(PkgConfig REQUIRED)
pkg_check_modules(GSL REQUIRED IMPORTED_TARGET gsl)
pkg_check_modules(INIH REQUIRED IMPORTED_TARGET inih)
pkg_check_modules(MATHEVAL REQUIRED IMPORTED_TARGET libmatheval)
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)
find_package(OpenMP COMPONENTS C)
find_program(GMSH_EXE gmsh REQUIRED)
find_program(FREEFEM_EXE FreeFem++ REQUIRED)
find_program(GNUPLOT_EXE gnuplot REQUIRED)

# Tool versions recorded in every output (SPEC section 8).
execute_process(COMMAND ${GMSH_EXE} --version OUTPUT_VARIABLE GMSH_VERSION ERROR_VARIABLE GMSH_VERSION
                OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_STRIP_TRAILING_WHITESPACE)
execute_process(COMMAND dpkg-query -W -f=${Version} freefem++ OUTPUT_VARIABLE FREEFEM_VERSION
                OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
string(STRIP "${GMSH_VERSION}" GMSH_VERSION)

# Code version, regenerated at every build (git describe, dirty flag included).
add_custom_target(sph_version ALL
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${CMAKE_BINARY_DIR}/sph_version.h
          -DGMSH_VERSION=${GMSH_VERSION} -DFREEFEM_VERSION=${FREEFEM_VERSION}
          -P ${CMAKE_SOURCE_DIR}/tools/version.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/sph_version.h)

enable_testing()
set(SPH_CASES ${CMAKE_SOURCE_DIR}/cases)
add_subdirectory(common)
add_subdirectory(solver)
if(EXISTS ${CMAKE_SOURCE_DIR}/reference/CMakeLists.txt)
  add_subdirectory(reference)
endif()
if(EXISTS ${CMAKE_SOURCE_DIR}/validate/CMakeLists.txt)
  add_subdirectory(validate)
endif()
option(SPH_FUZZ "build the libFuzzer targets (clang, make fuzz)" OFF)
add_subdirectory(fuzz)
