# Unit tests (cmocka, label unit) and short runs (label short) of the solver.
foreach(t kernel correct material case model)
  add_executable(test_${t} test_${t}.c)
  target_link_libraries(test_${t} PRIVATE sph PkgConfig::CMOCKA)
  add_test(NAME solver.${t} COMMAND test_${t})
  set_tests_properties(solver.${t} PROPERTIES LABELS unit ENVIRONMENT OMP_NUM_THREADS=1)
endforeach()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test_run.c)
  add_executable(test_run test_run.c)
  target_link_libraries(test_run PRIVATE sph PkgConfig::CMOCKA)
  add_test(NAME solver.run COMMAND test_run)
  # one thread per test: ctest -j runs tests side by side on the 2 cores
  set_tests_properties(solver.run PROPERTIES LABELS short ENVIRONMENT OMP_NUM_THREADS=1)
endif()

add_test(NAME solver.cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli-test $<TARGET_FILE:sphsolid> ${CMAKE_CURRENT_SOURCE_DIR}/cli-case.ini)
set_tests_properties(solver.cli PROPERTIES LABELS unit ENVIRONMENT OMP_NUM_THREADS=1)
