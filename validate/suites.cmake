# The validation suites quick / nightly / paper, generated from cases/*.ini by sph_suites
# (validate/suites.c), which reads each case with the case library the solver uses: the tests, their
# labels and fixtures, and the report's manifest are written at build time into suites-tests.cmake,
# which CTest includes. Nothing here names a case.

set(SPH_VALIDATE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
if(TARGET sphsolid)
  set(SPH_SOLVER $<TARGET_FILE:sphsolid>)
else()
  set(SPH_SOLVER ${CMAKE_BINARY_DIR}/solver/sphsolid)
endif()
if(NOT DEFINED ENV{FF_LOADPATH})
  set(SPH_FF_LOADPATH /usr/lib/freefem++)
else()
  set(SPH_FF_LOADPATH $ENV{FF_LOADPATH})
endif()
execute_process(COMMAND dpkg-query -W -f=\${Version} freefem++ OUTPUT_VARIABLE SPH_FF_VERSION
                OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)

file(GLOB SPH_CASE_FILES CONFIGURE_DEPENDS ${SPH_CASES}/*.ini)
list(SORT SPH_CASE_FILES)

# No comparison and no report from a comparator that fails its own tests.
set_tests_properties(validate_unit_compare validate_unit_report validate_unit_variants PROPERTIES
  LABELS "unit;quick;nightly;paper;variants" FIXTURES_SETUP validate_comparator)

add_executable(sph_suites suites.c)
target_link_libraries(sph_suites PRIVATE sph_common)

# Runs of other codes graded beside sphsolid's (make validate RUNS="CASE.ini:RUN.csv[:NAME] ..."): written
# only when the list changes, so that a new list regenerates the suites.
set(SPH_GRADE_RUNS "" CACHE STRING "runs of other codes to grade: CASE.ini:RUN.csv[:NAME], blank-separated")
set(SPH_GRADE_RUNS_FILE ${CMAKE_CURRENT_BINARY_DIR}/grade-runs.txt)
string(REPLACE ";" " " SPH_GRADE_RUNS_TEXT "${SPH_GRADE_RUNS}")
file(CONFIGURE OUTPUT ${SPH_GRADE_RUNS_FILE} CONTENT "${SPH_GRADE_RUNS_TEXT}\n")

set(SPH_SUITES_TESTS ${CMAKE_CURRENT_BINARY_DIR}/suites-tests.cmake)
set(SPH_MANIFEST ${CMAKE_CURRENT_BINARY_DIR}/manifest.tsv)
add_custom_command(OUTPUT ${SPH_SUITES_TESTS} ${SPH_MANIFEST}
  COMMAND sph_suites --out ${SPH_SUITES_TESTS} --manifest ${SPH_MANIFEST} --solver ${SPH_SOLVER}
          --compare $<TARGET_FILE:sph_compare> --variant $<TARGET_FILE:sph_variant> --table $<TARGET_FILE:sph_table>
          --report $<TARGET_FILE:sph_report> --run-fem ${CMAKE_SOURCE_DIR}/reference/run-fem
          --validate ${SPH_VALIDATE_DIR} --runs ${CMAKE_CURRENT_BINARY_DIR}/runs --cache ${CMAKE_CURRENT_BINARY_DIR}/cache
          --reports ${CMAKE_SOURCE_DIR}/reports --source ${CMAKE_SOURCE_DIR} --binary ${CMAKE_CURRENT_BINARY_DIR}
          --freefem ${FREEFEM_EXE} --gmsh ${GMSH_EXE} --ff-version "${SPH_FF_VERSION}" --ff-loadpath ${SPH_FF_LOADPATH}
          --gnuplot ${GNUPLOT_EXE} --grade-runs ${SPH_GRADE_RUNS_FILE} ${SPH_CASE_FILES}
  DEPENDS sph_suites ${SPH_CASE_FILES} ${SPH_GRADE_RUNS_FILE}
  COMMENT "Generating the validation suites from the case files"
  VERBATIM)
add_custom_target(sph_suites_tests ALL DEPENDS ${SPH_SUITES_TESTS})
# every run of the variants study is a combination of keys the solver accepts (sphsolid check)
add_test(NAME validate_unit_variants_accepted COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/test-variants-accepted.sh
         ${SPH_SUITES_TESTS} ${SPH_SOLVER})
set_tests_properties(validate_unit_variants_accepted PROPERTIES LABELS unit TIMEOUT 120)

# CTest reads the generated list; before the build it reports that the suites are not generated yet.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/suites-include.cmake
  "if(EXISTS \"${SPH_SUITES_TESTS}\")\n  include(\"${SPH_SUITES_TESTS}\")\nelse()\n"
  "  add_test(validate_suites_not_built \"${CMAKE_COMMAND}\" -E echo \"build first: the suites are generated at build time\")\n"
  "  set_tests_properties(validate_suites_not_built PROPERTIES WILL_FAIL TRUE LABELS \"quick;nightly;paper\")\nendif()\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_BINARY_DIR}/suites-include.cmake)
