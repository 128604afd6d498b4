# FEM reference (SPEC section 5): FreeFEM scripts, gmsh geometry, runner, tests, gold target.
# Uses GMSH_EXE, FREEFEM_EXE and SPH_CASES from the top-level CMakeLists.txt.

set(FEM_DIR ${CMAKE_CURRENT_SOURCE_DIR})
set(FEM_TESTS ${CMAKE_CURRENT_SOURCE_DIR}/tests)
# femdiff (study, gold-two-level) computes with the harness's sph_compare --series
set(FEM_ENV FF_LOADPATH=/usr/lib/freefem++ GMSH=${GMSH_EXE} FREEFEM=${FREEFEM_EXE}
    SPH_COMPARE=${CMAKE_BINARY_DIR}/validate/sph_compare)

# --- unit tests (label unit: fast, a few seconds each) --------------------------------
# first Piola stress = dpsi/dF and tangent = dP/dF by central differences
add_test(NAME fem_material COMMAND ${FREEFEM_EXE} -nw -ns ${FEM_TESTS}/test-material.edp)
# assembled tangent = derivative of the residual; residual = gradient of the stored energy
add_test(NAME fem_tangent
         COMMAND ${FEM_TESTS}/ff-test test-tangent.edp m=4 grade=2 diag=2 corners=3)
# gmshload labels 1..4 on the right edges, counts, area (uniform and graded, two patterns)
add_test(NAME fem_labels_uniform
         COMMAND ${FEM_TESTS}/ff-test test-labels.edp m=7 -- -m 7)
add_test(NAME fem_labels_graded
         COMMAND ${FEM_TESTS}/ff-test test-labels.edp m=6 grade=3 corners=5 diag=2 W=2 H=0.5
                 -- -m 6 -W 2 -H 0.5)
# Newmark conserves energy (<= 1e-5 relative), implicit Euler loses it monotonically
add_test(NAME fem_energy_newmark COMMAND ${FEM_TESTS}/test-energy newmark)
add_test(NAME fem_energy_euler COMMAND ${FEM_TESTS}/test-energy euler)
# Maxwell (Simo-Miehe): P = dpsi/dF and tangent = dP/dF at fixed Ci by central differences at
# 6 (F, Ci) with det Ci = 1 (1e-6 relative, as fem_material: truncation h^2 |d3psi| ~ 1e-7,
# measured 3e-9; a wrong G term is off by 0.1..1); G = 1 is neo-Hooke (1e-12); sigma
# symmetric and sigma_zz in closed form (1e-11 relative: rounding)
add_test(NAME fem_maxwell_material
         COMMAND ${FREEFEM_EXE} -nw -ns ${FEM_TESTS}/test-maxwell.edp -part material)
# eq. (16) keeps det Ci = 1 to 1e-12 over 200 updates (rounding only: the update renormalises;
# measured 1.6e-15) and Ci positive definite
add_test(NAME fem_maxwell_update
         COMMAND ${FREEFEM_EXE} -nw -ns ${FEM_TESTS}/test-maxwell.edp -part update)
# swing, m = 6, eta = 0.2, 400 steps to T = 1: D increases at every output and
# max |E + D - E0|/E0 <= 1e-5 (measured 3.5e-8, O(dt^2); an O(dt) splitting error is 3.4e-3)
add_test(NAME fem_maxwell_swing COMMAND ${FEM_TESTS}/test-maxwell-swing dissipation)
# materialMaxwell = 1 with eta = 0 writes exactly the elastic data rows (D = 0)
add_test(NAME fem_maxwell_elastic COMMAND ${FEM_TESTS}/test-maxwell-swing elastic)
# run-fem failure paths: non-zero exit, message, no output file
add_test(NAME fem_runfem_errors COMMAND ${FEM_TESTS}/test-runfem-errors)
# study's and gold-two-level's bad input refused before any run, one line, exit 1 or 3
add_test(NAME fem_script_errors COMMAND ${FEM_TESTS}/test-script-errors)
# the study's gold does not depend on --jobs (levels in parallel), wall time printed per run
if(TARGET sphsolid)
  add_test(NAME fem_study_jobs COMMAND ${FEM_TESTS}/test-study-jobs ${SPH_CASES}/swing.ini)
  set_tests_properties(fem_study_jobs PROPERTIES LABELS "unit;fem" TIMEOUT 120
    ENVIRONMENT "${FEM_ENV};SPHSOLID=$<TARGET_FILE:sphsolid>")
endif()
# run-fem --fields: every grid point at every field time, equal to the probes at the P2 nodes (1e-9),
# v(0) = (0.5 Y, 0) exactly; --fields without a grid refused
if(TARGET sphsolid)
  add_test(NAME fem_fields COMMAND ${FEM_TESTS}/test-fields $<TARGET_FILE:sphsolid>)
  set_tests_properties(fem_fields PROPERTIES LABELS "unit;fem" TIMEOUT 120 ENVIRONMENT "${FEM_ENV}")
endif()
# every committed gold field file is complete: header, grid, six estimates, every point at every field time
add_test(NAME fem_gold_fields COMMAND ${FEM_TESTS}/test-gold-fields ${FEM_DIR}/gold)
set_tests_properties(fem_gold_fields PROPERTIES LABELS "unit;fem" TIMEOUT 60)
# the committed gold file is complete (101 rows, error estimate keys)
add_test(NAME fem_gold_file COMMAND ${FEM_TESTS}/test-gold-file ${FEM_DIR}/gold/swing.csv)

set(fem_unit_tests fem_material fem_tangent fem_labels_uniform fem_labels_graded
    fem_energy_newmark fem_energy_euler fem_runfem_errors fem_script_errors fem_gold_file
    fem_maxwell_material fem_maxwell_update fem_maxwell_swing fem_maxwell_elastic)
# exact (manufactured) cases, the include from sphsolid export-freefem (README "Exact cases"):
# u* in P2 with a* = 0 is reproduced at every node to 1e-9 (Newmark m = 3, Euler on a graded
# m = 4 mesh; measured 4e-14 .. 1e-12), and on cases/mms.ini (m = 4, Newmark, 400 steps)
# max |E + D + Whg - Wext - E0| / max E <= 3e-5 (measured 8.5e-6; O(dt^2): 3.05e-5 at 200 steps)
if(TARGET sphsolid)
  add_test(NAME fem_mms_patch COMMAND ${FEM_TESTS}/test-mms patch $<TARGET_FILE:sphsolid>)
  add_test(NAME fem_mms_balance COMMAND ${FEM_TESTS}/test-mms balance $<TARGET_FILE:sphsolid>)
  list(APPEND fem_unit_tests fem_mms_patch fem_mms_balance)
endif()
set_tests_properties(${fem_unit_tests} PROPERTIES LABELS "unit;fem" ENVIRONMENT "${FEM_ENV}"
                     TIMEOUT 120)

# --- the reference study and the gold file (long: about 25 min of one core) --------------
# `make reference` (reference/regenerate: fem_gold and fem_gold_maxwell side by side) = fem_gold reruns the gold ladder (the 7-point
# rule, which removes the 3-point rule's late corner event: reference/README.md; two runs at a
# time, the finest level first; m = 56 with 3200 steps is 1300 s of cpu) and rewrites
# reference/gold/swing.csv and the study table in the build tree. The time, graded and Euler
# ladders of the study are not part of the gold: reference/study without --gold-only runs them.
if(TARGET sphsolid)
  set(FEM_CASE_ARGS --sphsolid $<TARGET_FILE:sphsolid>)
  set(FEM_DEPENDS sphsolid)
else()
  set(FEM_CASE_ARGS --case-idp ${FEM_TESTS}/swing-case.idp)
  set(FEM_DEPENDS "")
endif()
add_custom_target(fem_gold
  COMMAND ${CMAKE_COMMAND} -E env ${FEM_ENV}
          nice -n 10 ${FEM_DIR}/study ${SPH_CASES}/swing.ini ${FEM_CASE_ARGS}
          --work ${CMAKE_CURRENT_BINARY_DIR}/study --gold ${FEM_DIR}/gold/swing.csv
          --quad 5 --levels "14:800 28:1600 56:3200" --gold-only --window 3.5 --jobs 2
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  USES_TERMINAL
  COMMENT "FEM reference study and gold file (long)")
if(FEM_DEPENDS)
  add_dependencies(fem_gold ${FEM_DEPENDS})
endif()
# make nightly: the gold ladder again into the build tree (the reference with its estimate),
# checked against the committed gold; started first (COST), ~25 min of one core
string(REPLACE ";" " " FEM_CASE_ARGS_SH "${FEM_CASE_ARGS}")
add_test(NAME fem_regen_swing
  COMMAND sh -c "${FEM_DIR}/study ${SPH_CASES}/swing.ini ${FEM_CASE_ARGS_SH} --work ${CMAKE_CURRENT_BINARY_DIR}/regen/study --gold ${CMAKE_CURRENT_BINARY_DIR}/regen/swing.csv --quad 5 --levels '14:800 28:1600 56:3200' --gold-only --window 3.5 --jobs 2 && ${FEM_DIR}/gold-check ${CMAKE_CURRENT_BINARY_DIR}/regen/swing.csv ${FEM_DIR}/gold/swing.csv && ${FEM_DIR}/gold-check ${CMAKE_CURRENT_BINARY_DIR}/regen/swing.fields.csv ${FEM_DIR}/gold/swing.fields.csv"
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(fem_regen_swing PROPERTIES LABELS "nightly;fem;regen" COST 100000 TIMEOUT 5400
  ENVIRONMENT "${FEM_ENV}")
# the regeneration check itself: identical files pass, a 0.1 % change of one value or a missing
# column fails naming the column
add_test(NAME fem_gold_check COMMAND ${FEM_TESTS}/test-gold-check ${FEM_DIR}/gold-check ${FEM_DIR}/gold/swing-maxwell-5.csv)
set_tests_properties(fem_gold_check PROPERTIES LABELS "unit;fem" TIMEOUT 60)

# Gold files of the Maxwell cases (every case file with [material] model = maxwell): the study's gold
# ladder, three Newmark levels m:N = 12:800, 24:1600, 48:3200 (3-point rule), the error the last level
# difference (reference/study); of every case with [fem] gold_levels (swing-large): the study's gold
# ladder on those levels with [fem] gold_quad; and of every case with [fem] gold = two-level: two
# levels, m = 12 / 800 and m = 24 / 1600 steps, the error their difference (gold-two-level).
# `make reference` runs these beside fem_gold.
file(GLOB FEM_CASE_FILES ${SPH_CASES}/*.ini)
set(FEM_TWO_LEVEL_COMMANDS "")
set(FEM_MAXWELL_LEVELS "12:800 24:1600 48:3200")
foreach(ini IN LISTS FEM_CASE_FILES)
  file(STRINGS ${ini} model_line REGEX "^[ \t]*model[ \t]*=[ \t]*maxwell")
  file(STRINGS ${ini} two_level_line REGEX "^[ \t]*gold[ \t]*=[ \t]*two-level")
  file(STRINGS ${ini} levels_line REGEX "^[ \t]*gold_levels[ \t]*=[ \t]*[0-9]")
  file(STRINGS ${ini} quad_line REGEX "^[ \t]*gold_quad[ \t]*=[ \t]*[25]")
  file(STRINGS ${ini} window_line REGEX "^[ \t]*window[ \t]*=[ \t]*[0-9]")
  get_filename_component(stem ${ini} NAME_WE)
  set(regen_cmd "")
  if(levels_line) # [fem] gold_levels (and gold_quad, [thresholds] window): the study's gold ladder on them
    string(REGEX REPLACE "^[ \t]*gold_levels[ \t]*=[ \t]*([0-9: ]*[0-9]).*" "\\1" levels "${levels_line}")
    set(quad 2)
    if(quad_line)
      string(REGEX REPLACE "^[ \t]*gold_quad[ \t]*=[ \t]*([25]).*" "\\1" quad "${quad_line}")
    endif()
    set(window_args "")
    if(window_line)
      string(REGEX REPLACE "^[ \t]*window[ \t]*=[ \t]*([0-9.eE+-]+).*" "\\1" window "${window_line}")
      set(window_args --window ${window})
    endif()
    string(REPLACE ";" " " window_sh "${window_args}")
    list(APPEND FEM_TWO_LEVEL_COMMANDS
      COMMAND ${CMAKE_COMMAND} -E env ${FEM_ENV} SPHSOLID=$<TARGET_FILE:sphsolid>
              ${FEM_DIR}/study ${ini} --work ${CMAKE_CURRENT_BINARY_DIR}/gold-study/${stem}
              --gold ${FEM_DIR}/gold/${stem}.csv --levels ${levels} --quad ${quad} ${window_args} --gold-only --jobs 2)
    set(regen_cmd "${FEM_DIR}/study ${ini} --work ${CMAKE_CURRENT_BINARY_DIR}/regen/${stem} --gold ${CMAKE_CURRENT_BINARY_DIR}/regen/${stem}.csv --levels '${levels}' --quad ${quad} ${window_sh} --gold-only --jobs 2")
  elseif(model_line)
    list(APPEND FEM_TWO_LEVEL_COMMANDS
      COMMAND ${CMAKE_COMMAND} -E env ${FEM_ENV} SPHSOLID=$<TARGET_FILE:sphsolid>
              ${FEM_DIR}/study ${ini} --work ${CMAKE_CURRENT_BINARY_DIR}/gold-maxwell/${stem}
              --gold ${FEM_DIR}/gold/${stem}.csv --levels ${FEM_MAXWELL_LEVELS} --gold-only --jobs 2)
    set(regen_cmd "${FEM_DIR}/study ${ini} --work ${CMAKE_CURRENT_BINARY_DIR}/regen/${stem} --gold ${CMAKE_CURRENT_BINARY_DIR}/regen/${stem}.csv --levels '${FEM_MAXWELL_LEVELS}' --gold-only --jobs 2")
  elseif(two_level_line)
    list(APPEND FEM_TWO_LEVEL_COMMANDS
      COMMAND ${CMAKE_COMMAND} -E env ${FEM_ENV} SPHSOLID=$<TARGET_FILE:sphsolid>
              ${FEM_DIR}/gold-two-level ${ini} --coarse 12:800 --fine 24:1600
              --work ${CMAKE_CURRENT_BINARY_DIR}/gold-two-level -o ${FEM_DIR}/gold/${stem}.csv)
    set(regen_cmd "${FEM_DIR}/gold-two-level ${ini} --coarse 12:800 --fine 24:1600 --work ${CMAKE_CURRENT_BINARY_DIR}/regen/work -o ${CMAKE_CURRENT_BINARY_DIR}/regen/${stem}.csv")
  endif()
  if(regen_cmd)
    # make nightly regenerates each gold beside the committed file and checks that it is reproduced
    add_test(NAME fem_regen_${stem}
      COMMAND sh -c "${regen_cmd} && ${FEM_DIR}/gold-check ${CMAKE_CURRENT_BINARY_DIR}/regen/${stem}.csv ${FEM_DIR}/gold/${stem}.csv && ${FEM_DIR}/gold-check ${CMAKE_CURRENT_BINARY_DIR}/regen/${stem}.fields.csv ${FEM_DIR}/gold/${stem}.fields.csv")
    set_tests_properties(fem_regen_${stem} PROPERTIES LABELS "nightly;fem;regen" COST 300 TIMEOUT 3600
      ENVIRONMENT "${FEM_ENV};SPHSOLID=$<TARGET_FILE:sphsolid>")
  endif()
endforeach()
# Gold files of the oscillating cases (a case file with [period] component = ux or uy: the plate):
# gold-two-level on 3 and 5 square cells across the thickness with 1000 and 2000 Newmark steps
# (dt = 1e-3, 5e-4; with dt = 1e-3 Newton fails at t = 0.025 on m = 5 at Vf = 0.05), then gold-period
# adds the period and amplitude-decay estimates from the same two levels; about 5.5 min of one core
# per case.
foreach(ini IN LISTS FEM_CASE_FILES)
  file(STRINGS ${ini} period_line REGEX "^[ \t]*component[ \t]*=[ \t]*u[xy]")
  if(period_line)
    get_filename_component(stem ${ini} NAME_WE)
    string(REGEX REPLACE ".*=[ \t]*(u[xy]).*" "\\1" comp "${period_line}")
    set(gold_cmd ${FEM_DIR}/gold-two-level ${ini} --coarse 3:1000 --fine 5:2000)
    list(APPEND FEM_TWO_LEVEL_COMMANDS
      COMMAND ${CMAKE_COMMAND} -E env ${FEM_ENV} SPHSOLID=$<TARGET_FILE:sphsolid>
              ${gold_cmd} --work ${CMAKE_CURRENT_BINARY_DIR}/gold-two-level -o ${FEM_DIR}/gold/${stem}.csv
      COMMAND ${CMAKE_COMMAND} -E env ${FEM_ENV}
              ${FEM_DIR}/gold-period ${FEM_DIR}/gold/${stem}.csv --component ${comp}
              --coarse ${CMAKE_CURRENT_BINARY_DIR}/gold-two-level/${stem}_m3_n1000.csv)
    string(REPLACE ";" " " gold_sh "${gold_cmd}")
    add_test(NAME fem_regen_${stem}
      COMMAND sh -c "${gold_sh} --work ${CMAKE_CURRENT_BINARY_DIR}/regen/work -o ${CMAKE_CURRENT_BINARY_DIR}/regen/${stem}.csv && ${FEM_DIR}/gold-period ${CMAKE_CURRENT_BINARY_DIR}/regen/${stem}.csv --component ${comp} --coarse ${CMAKE_CURRENT_BINARY_DIR}/regen/work/${stem}_m3_n1000.csv && ${FEM_DIR}/gold-check ${CMAKE_CURRENT_BINARY_DIR}/regen/${stem}.csv ${FEM_DIR}/gold/${stem}.csv && ${FEM_DIR}/gold-check ${CMAKE_CURRENT_BINARY_DIR}/regen/${stem}.fields.csv ${FEM_DIR}/gold/${stem}.fields.csv")
    set_tests_properties(fem_regen_${stem} PROPERTIES LABELS "nightly;fem;regen" COST 300 TIMEOUT 3600
      ENVIRONMENT "${FEM_ENV};SPHSOLID=$<TARGET_FILE:sphsolid>")
    # the committed gold is complete: the period keys, the output grid, Newmark's energy
    add_test(NAME fem_gold_${stem} COMMAND ${FEM_TESTS}/test-gold-period ${FEM_DIR}/gold/${stem}.csv ${ini}
             $<TARGET_FILE:sphsolid>)
    set_tests_properties(fem_gold_${stem} PROPERTIES LABELS "unit;fem" TIMEOUT 60)
  endif()
endforeach()
if(FEM_TWO_LEVEL_COMMANDS)
  add_custom_target(fem_gold_maxwell ${FEM_TWO_LEVEL_COMMANDS}
    USES_TERMINAL COMMENT "FEM gold files of the Maxwell cases (three levels), swing-large and the oscillating cases (two levels)")
  add_dependencies(fem_gold_maxwell sphsolid)
endif()
