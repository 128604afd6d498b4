add_library(sph STATIC
  src/sph_kernel.c src/sph_correct.c src/sph_cells.c src/sph_lattice.c
  src/sph_material.c src/sph_operator.c src/sph_stencil.c src/sph_verlet.c src/sph_hourglass.c src/sph_force.c src/sph_model.c
  src/sph_form_referential.c src/sph_form_rate.c src/sph_system.c src/sph_expm.c src/sph_rk3.c src/sph_freefem.c
  src/sph_exact.c src/sph_load.c src/sph_run.c src/sph_output.c src/sph_fields.c src/sph_cli.c)
target_include_directories(sph PUBLIC src ${CMAKE_BINARY_DIR})
target_compile_definitions(sph PUBLIC _POSIX_C_SOURCE=200809L _DEFAULT_SOURCE)
target_link_libraries(sph PUBLIC sph_common PkgConfig::GSL PkgConfig::INIH PkgConfig::MATHEVAL m)
if(OpenMP_C_FOUND)
  target_link_libraries(sph PUBLIC OpenMP::OpenMP_C)
endif()
add_dependencies(sph sph_version)
# the rate form's kernel loop vectorises with sqrt that sets no errno (its argument is a squared distance)
# and both pieces of the spline evaluated (no trap on the division of the piece not selected); neither
# option changes a result
set_source_files_properties(src/sph_verlet.c PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")

add_executable(sphsolid main.c)
target_link_libraries(sphsolid PRIVATE sph)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tests/CMakeLists.txt)
  add_subdirectory(tests)
endif()

add_executable(sph_bench bench.c)
target_link_libraries(sph_bench PRIVATE sph)

add_executable(sph_move_jump move_jump.c)
target_link_libraries(sph_move_jump PRIVATE sph)
