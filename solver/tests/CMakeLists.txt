# Unit tests (cmocka, label unit) and short runs (label short) of the solver.
foreach(t kernel correct material pair case model fields rk3)
  add_executable(test_${t} test_${t}.c)
  target_link_libraries(test_${t} PRIVATE sph PkgConfig::CMOCKA)
  add_test(NAME solver.${t} COMMAND test_${t})
  set_tests_properties(solver.${t} PROPERTIES LABELS unit ENVIRONMENT OMP_NUM_THREADS=1)
endforeach()
foreach(t run rate exact lattice)
  add_executable(test_${t} test_${t}.c)
  target_link_libraries(test_${t} PRIVATE sph PkgConfig::CMOCKA)
  add_test(NAME solver.${t} COMMAND test_${t})
  # one thread per test: ctest -j runs tests side by side on the 2 cores
  set_tests_properties(solver.${t} PROPERTIES LABELS short ENVIRONMENT OMP_NUM_THREADS=1)
endforeach()

add_test(NAME solver.cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli-test $<TARGET_FILE:sphsolid> ${CMAKE_CURRENT_SOURCE_DIR}/cli-case.ini)
set_tests_properties(solver.cli PROPERTIES LABELS unit ENVIRONMENT OMP_NUM_THREADS=1)

# every committed case file is parsed by solver.case
file(GLOB sph_case_files CONFIGURE_DEPENDS ${SPH_CASES}/*.ini)
string(REPLACE ";" "|" sph_case_files "${sph_case_files}")
target_compile_definitions(test_case PRIVATE SPH_TEST_CASE_FILES="${sph_case_files}")
target_compile_definitions(test_lattice PRIVATE SPH_TEST_CASES_DIR="${SPH_CASES}")
target_compile_definitions(test_fields PRIVATE SPH_TEST_CASES_DIR="${SPH_CASES}")

# hostile input of the command line and the case files, one class a line of badinput/commands.tsv
add_test(NAME solver.badinput COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/badinput-test $<TARGET_FILE:sphsolid>
         ${CMAKE_CURRENT_SOURCE_DIR}/badinput ${SPH_CASES})
set_tests_properties(solver.badinput PROPERTIES LABELS unit ENVIRONMENT OMP_NUM_THREADS=1 TIMEOUT 300)
