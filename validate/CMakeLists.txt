# The validation harness (SPEC sections 6-8): comparator, its unit tests, and the CTest suites
# quick / nightly / paper generated from cases/*.ini.

add_library(sph_validate STATIC
  src/val_csv.c src/val_series.c src/val_timegrid.c src/val_metrics.c
  src/val_order.c src/val_cli.c src/val_verdict.c src/val_rows.c src/val_compare.c src/val_variant.c
  src/val_period.c src/val_compare_period.c src/val_field.c
  src/val_compare_field.c)
target_include_directories(sph_validate PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(sph_validate PUBLIC sph_common PkgConfig::GSL PkgConfig::INIH m)

add_executable(sph_compare src/val_compare_main.c)
target_link_libraries(sph_compare PRIVATE sph_validate)
target_include_directories(sph_compare PRIVATE ${CMAKE_BINARY_DIR})
add_dependencies(sph_compare sph_version)

add_executable(sph_variant src/val_variant_main.c)
target_link_libraries(sph_variant PRIVATE sph_validate)
target_include_directories(sph_variant PRIVATE ${CMAKE_BINARY_DIR})
add_dependencies(sph_variant sph_version)

# metrics.json through jansson (libjansson-dev): a JSON writer made for it, no hand-escaped strings
pkg_check_modules(JANSSON REQUIRED IMPORTED_TARGET jansson)
add_library(sph_report_lib STATIC
  src/val_report_manifest.c src/val_report_orders.c src/val_report_tables.c src/val_report_plots.c
  src/val_report_variants.c src/val_report_headline.c src/val_report_html.c src/val_report_nightly.c
  src/val_report_fields.c)
target_link_libraries(sph_report_lib PUBLIC sph_validate PkgConfig::JANSSON)

add_executable(sph_report src/val_report_main.c)
target_link_libraries(sph_report PRIVATE sph_report_lib)
target_include_directories(sph_report PRIVATE ${CMAKE_BINARY_DIR})
add_dependencies(sph_report sph_version)

set(SPH_VALIDATE_TESTDATA ${CMAKE_CURRENT_BINARY_DIR}/unit-data)
file(MAKE_DIRECTORY ${SPH_VALIDATE_TESTDATA}/report)
add_executable(test_sph_compare tests/test_sph_compare.c)
target_link_libraries(test_sph_compare PRIVATE sph_validate PkgConfig::CMOCKA)
target_compile_definitions(test_sph_compare PRIVATE
  VAL_TEST_TMPDIR="${SPH_VALIDATE_TESTDATA}")
add_test(NAME validate_unit_compare COMMAND test_sph_compare)

add_executable(test_sph_report tests/test_sph_report.c)
target_link_libraries(test_sph_report PRIVATE sph_report_lib PkgConfig::CMOCKA)
target_compile_definitions(test_sph_report PRIVATE VAL_TEST_TMPDIR="${SPH_VALIDATE_TESTDATA}")
add_test(NAME validate_unit_report COMMAND test_sph_report)

file(MAKE_DIRECTORY ${SPH_VALIDATE_TESTDATA}/variants)
add_executable(test_sph_variants tests/test_sph_variants.c)
target_link_libraries(test_sph_variants PRIVATE sph_report_lib PkgConfig::CMOCKA)
target_compile_definitions(test_sph_variants PRIVATE VAL_TEST_TMPDIR="${SPH_VALIDATE_TESTDATA}/variants")
add_test(NAME validate_unit_variants COMMAND test_sph_variants)
file(MAKE_DIRECTORY ${SPH_VALIDATE_TESTDATA}/period)
add_executable(test_val_period tests/test_val_period.c)
target_link_libraries(test_val_period PRIVATE sph_validate PkgConfig::CMOCKA)
target_compile_definitions(test_val_period PRIVATE VAL_TEST_TMPDIR="${SPH_VALIDATE_TESTDATA}/period")
add_test(NAME validate_unit_period COMMAND test_val_period)
file(MAKE_DIRECTORY ${SPH_VALIDATE_TESTDATA}/field)
add_executable(test_val_field tests/test_val_field.c)
target_link_libraries(test_val_field PRIVATE sph_validate PkgConfig::CMOCKA)
target_compile_definitions(test_val_field PRIVATE VAL_TEST_TMPDIR="${SPH_VALIDATE_TESTDATA}/field")
add_test(NAME validate_unit_field COMMAND test_val_field)
set_tests_properties(validate_unit_compare validate_unit_field validate_unit_report validate_unit_variants validate_unit_period PROPERTIES
  LABELS unit TIMEOUT 60)

# the two-series mode (sph_compare --series, what reference/femdiff runs) on known inputs
add_test(NAME validate_unit_compare_series COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/test-compare-series.sh
         $<TARGET_FILE:sph_compare> ${CMAKE_SOURCE_DIR}/reference/femdiff ${SPH_VALIDATE_TESTDATA}/compare-series)
set_tests_properties(validate_unit_compare_series PROPERTIES LABELS unit TIMEOUT 60)
# the field comparison (sph_compare --fields, the field rows, ROWS.fields.csv) on field files with known errors
# sph-run, sph-probe-average: an output that is not a regular file is refused (exit 3), left as it was
add_test(NAME validate_unit_out_check COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/test-out-check.sh)
set_tests_properties(validate_unit_out_check PROPERTIES LABELS unit TIMEOUT 60)
add_test(NAME validate_unit_compare_fields COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/test-compare-fields.sh
         $<TARGET_FILE:sph_compare> ${SPH_VALIDATE_TESTDATA}/compare-fields)
set_tests_properties(validate_unit_compare_fields PROPERTIES LABELS unit TIMEOUT 60)

# the grade mode (validate/sph-grade, sph_compare --grade) on series with known errors and the error paths,
# and the grade tests and manifest lines sph_suites writes for make validate RUNS=...
add_test(NAME validate_unit_grade COMMAND env SPH_SUITES=$<TARGET_FILE:sph_suites> bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/test-grade.sh
         ${CMAKE_CURRENT_SOURCE_DIR}/sph-grade $<TARGET_FILE:sph_compare> ${SPH_VALIDATE_TESTDATA}/grade
         $<TARGET_FILE:sphsolid> ${CMAKE_SOURCE_DIR})
set_tests_properties(validate_unit_grade PROPERTIES LABELS unit TIMEOUT 60)

# Convergence tables for papers: the ladder rows -> PREFIX.{md,csv,tex} (sph_table).
add_library(sph_table_lib STATIC src/val_table.c)
target_link_libraries(sph_table_lib PUBLIC sph_report_lib)

add_executable(sph_table src/val_table_main.c)
target_link_libraries(sph_table PRIVATE sph_table_lib)
target_include_directories(sph_table PRIVATE ${CMAKE_BINARY_DIR})
add_dependencies(sph_table sph_version)

file(MAKE_DIRECTORY ${SPH_VALIDATE_TESTDATA}/table)
add_executable(test_sph_table tests/test_sph_table.c)
target_link_libraries(test_sph_table PRIVATE sph_table_lib PkgConfig::CMOCKA)
target_compile_definitions(test_sph_table PRIVATE VAL_TEST_TMPDIR="${SPH_VALIDATE_TESTDATA}/table")
add_test(NAME validate_unit_table COMMAND test_sph_table)
set_tests_properties(validate_unit_table PROPERTIES LABELS unit TIMEOUT 60)

include(${CMAKE_CURRENT_SOURCE_DIR}/suites.cmake)

# The nightly accuracy history, baseline, regression check and trend plots (docs/nightly.md):
# shell tests of validate/sph-history, sph-regress, sph-baseline, sph-trend on synthetic inputs
# built in unit-data/nightly/<test>/ (needs bash, jq, gnuplot).
foreach(t history regress baseline trend)
  add_test(NAME validate_unit_nightly_${t}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/test-nightly-${t}.sh ${CMAKE_CURRENT_SOURCE_DIR}
            ${SPH_VALIDATE_TESTDATA}/nightly/${t} ${GNUPLOT_EXE})
  set_tests_properties(validate_unit_nightly_${t} PROPERTIES LABELS unit TIMEOUT 60)
endforeach()

# The report's web pages (sph_report's index.html, sph-collect's nightly page) built from synthetic runs
# through sph-report and sph-collect: well formed, valid, every link a file (xmllint, tidy); under the
# nightly label the same pages in Debian's chromium (headless: a screenshot, every image decoded), and the
# report of the invocation itself (reports/latest, after validate_report; its screenshot beside it).
foreach(t unit nightly)
  if(t STREQUAL unit)
    set(browser "")
  else()
    set(browser chromium)
  endif()
  add_test(NAME validate_${t}_html COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/test-html.sh
           ${CMAKE_CURRENT_SOURCE_DIR} $<TARGET_FILE:sph_compare> $<TARGET_FILE:sph_report> ${GNUPLOT_EXE}
           ${SPH_VALIDATE_TESTDATA}/html-${t} ${CMAKE_SOURCE_DIR} ${browser})
  set_tests_properties(validate_${t}_html PROPERTIES LABELS ${t} TIMEOUT 180)
endforeach()
add_test(NAME validate_nightly_html_report COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sph-html-check
         ${CMAKE_SOURCE_DIR}/reports/latest/index.html --browser chromium)
set_tests_properties(validate_nightly_html_report PROPERTIES LABELS nightly DEPENDS validate_report TIMEOUT 300)

# the ladder's order check on known inputs (validate/sph-ladder)
add_test(NAME validate_unit_ladder COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/test-ladder.sh
         ${CMAKE_CURRENT_SOURCE_DIR}/sph-ladder $<TARGET_FILE:sph_table> ${SPH_VALIDATE_TESTDATA}/ladder)
set_tests_properties(validate_unit_ladder PROPERTIES LABELS unit TIMEOUT 60)
