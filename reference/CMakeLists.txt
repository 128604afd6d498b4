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
# the same with the selective rule (isochoric part at 7 points, volumetric at 3)
add_test(NAME fem_tangent_selective
         COMMAND ${FEM_TESTS}/ff-test test-tangent-selective.edp m=4 grade=2 diag=2 corners=3)
# J at the triangles' P2 nodes: equal to det(1 + grad u) there; a fold the 3-point rule does not see
add_test(NAME fem_nodal_j
         COMMAND ${FEM_TESTS}/ff-test test-nodal-j.edp m=4 grade=2 diag=2 corners=3)
# gmshload labels 1..4 on the right edges, counts, area (uniform and graded, two patterns)
add_test(NAME fem_labels_uniform
         COMMAND ${FEM_TESTS}/ff-test test-labels.edp m=7 -- -m 7)
add_test(NAME fem_labels_graded
         COMMAND ${FEM_TESTS}/ff-test test-labels.edp m=6 grade=3 corners=5 diag=2 W=2 H=0.5
                 -- -m 6 -W 2 -H 0.5)
# Newmark conserves energy (<= 1e-5 relative), implicit Euler loses it monotonically
add_test(NAME fem_energy_newmark COMMAND ${FEM_TESTS}/test-energy newmark)
add_test(NAME fem_energy_euler COMMAND ${FEM_TESTS}/test-energy euler)
add_test(NAME fem_energy_midpoint COMMAND ${FEM_TESTS}/test-energy midpoint)
add_test(NAME fem_energy_midpoint_selective COMMAND ${FEM_TESTS}/test-energy midpoint s)
# the tangent's spectrum (reference/spectrum.edp): eigenpairs equal to the FD derivative of R, positive near rest
add_test(NAME fem_spectrum COMMAND ${FEM_TESTS}/test-spectrum)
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
# corner.geo: edges of h / f next to the refined corners, of h (within [0.5, 1.5]) farther than R + h,
# the sides' labels, more triangles with larger f
add_test(NAME fem_corner_mesh COMMAND ${FEM_TESTS}/test-corner-mesh)
# code_version: the commit at the start, -dirty for changed code, not for rewritten golds
add_test(NAME fem_code_version COMMAND ${FEM_TESTS}/test-code-version)
set_tests_properties(fem_code_version PROPERTIES SKIP_RETURN_CODE 77)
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
# the gold's error estimate on known inputs: Richardson, the unconfirmed order below 1, the difference
add_test(NAME fem_estimate COMMAND ${FEM_TESTS}/test-estimate)
set_tests_properties(fem_estimate PROPERTIES LABELS "unit;fem" TIMEOUT 60)
# femmap: the level differences' maps on three synthetic levels whose differences halve, corners marked, PNG
# written; bad input refused with nothing written
add_test(NAME fem_femmap COMMAND ${FEM_TESTS}/test-femmap ${SPH_CASES}/swing.ini
         ${CMAKE_CURRENT_BINARY_DIR}/test-femmap)
set_tests_properties(fem_femmap PROPERTIES LABELS "unit;fem" TIMEOUT 60 ENVIRONMENT "${FEM_ENV}")
# the committed gold file is complete (101 rows, error estimate keys)
add_test(NAME fem_gold_file COMMAND ${FEM_TESTS}/test-gold-file ${FEM_DIR}/gold/swing.csv)

set(fem_unit_tests fem_material fem_tangent fem_tangent_selective fem_nodal_j fem_labels_uniform fem_labels_graded
    fem_energy_newmark fem_energy_euler fem_energy_midpoint fem_energy_midpoint_selective fem_spectrum fem_runfem_errors
    fem_corner_mesh
    fem_code_version fem_script_errors fem_gold_file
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

# the regeneration check itself: identical files pass, a 0.1 % change of one value or a missing
# column fails naming the column
add_test(NAME fem_gold_check COMMAND ${FEM_TESTS}/test-gold-check ${FEM_DIR}/gold-check ${FEM_DIR}/gold/swing-maxwell-5.csv)
set_tests_properties(fem_gold_check PROPERTIES LABELS "unit;fem" TIMEOUT 60)


# --- the gold files (long; `make reference` = reference/regenerate) --------------------------
# Every case file with a gold recipe gets a target fem_gold_<case> that rewrites
# reference/gold/<case>.csv and <case>.fields.csv, a nightly test fem_regen_<case> (label regen) that
# makes the gold again in the build tree and checks that it reproduces the committed files, and a line
# of golds.txt: `make reference` runs those commands two at a time, the costliest first (by the cpu
# time the committed gold records), each level run after run on one core. The recipe, from the case:
#  [fem] gold_levels (with gold_quad and [thresholds] window): the study's gold ladder on those levels
#    (reference/study; the error from the level differences); with gold_graded_levels (gold_grading,
#    gold_graded_corners) also a graded ladder, from which the study may take u and sigma;
#  [material] model = maxwell without gold_levels: the same on m:N = 12:800 24:1600 48:3200;
#  [fem] gold = two-level: gold-two-level on m = 12 / 800 and m = 24 / 1600 steps (their difference);
#  [period] component = ux|uy: gold-two-level on 3 and 5 square cells across the thickness with 1000
#    and 2000 steps (dt = 1e-3 fails in Newton at t = 0.025 on m = 5 at Vf = 0.05), then gold-period
#    (the period and amplitude-decay estimates from the same two levels).
# In a command, @GOLD@ is the gold file written, @WORK@ the working directory and @JOBS@ the runs at
# a time (2 for a target alone; 1 in make reference and in the nightly tests, which run two golds at
# a time, the costliest first: CTest's COST).
file(GLOB FEM_CASE_FILES ${SPH_CASES}/*.ini)
set(FEM_MAXWELL_LEVELS "12:800 24:1600 48:3200")
string(REPLACE ";" " " FEM_ENV_SH "${FEM_ENV}")
set(FEM_GOLD_LIST "")
foreach(ini IN LISTS FEM_CASE_FILES)
  file(STRINGS ${ini} model_line REGEX "^[ \t]*model[ \t]*=[ \t]*maxwell")
  file(STRINGS ${ini} two_level_line REGEX "^[ \t]*gold[ \t]*=[ \t]*two-level")
  file(STRINGS ${ini} levels_line REGEX "^[ \t]*gold_levels[ \t]*=[ \t]*[0-9]")
  file(STRINGS ${ini} quad_line REGEX "^[ \t]*gold_quad[ \t]*=[ \t]*[25s]")
  file(STRINGS ${ini} glevels_line REGEX "^[ \t]*gold_graded_levels[ \t]*=[ \t]*[0-9]")
  file(STRINGS ${ini} grading_line REGEX "^[ \t]*gold_grading[ \t]*=[ \t]*[0-9]")
  file(STRINGS ${ini} gcorners_line REGEX "^[ \t]*gold_graded_corners[ \t]*=[ \t]*[0-9]")
  file(STRINGS ${ini} window_line REGEX "^[ \t]*window[ \t]*=[ \t]*[0-9]")
  file(STRINGS ${ini} period_line REGEX "^[ \t]*component[ \t]*=[ \t]*u[xy]")
  get_filename_component(stem ${ini} NAME_WE)
  set(gold_cmd "")
  if(levels_line OR model_line)
    set(levels ${FEM_MAXWELL_LEVELS})
    if(levels_line)
      string(REGEX REPLACE "^[ \t]*gold_levels[ \t]*=[ \t]*([0-9: ]*[0-9]).*" "\\1" levels "${levels_line}")
    endif()
    set(quad 2)
    if(quad_line)
      string(REGEX REPLACE "^[ \t]*gold_quad[ \t]*=[ \t]*([25s]).*" "\\1" quad "${quad_line}")
    endif()
    set(window_sh "")
    if(window_line)
      string(REGEX REPLACE "^[ \t]*window[ \t]*=[ \t]*([0-9.eE+-]+).*" "\\1" window "${window_line}")
      set(window_sh "--window ${window}")
    endif()
    set(graded_sh "")
    if(glevels_line)
      string(REGEX REPLACE "^[ \t]*gold_graded_levels[ \t]*=[ \t]*([0-9: ]*[0-9]).*" "\\1" glevels "${glevels_line}")
      set(graded_sh "--graded-levels '${glevels}'")
      if(grading_line)
        string(REGEX REPLACE "^[ \t]*gold_grading[ \t]*=[ \t]*([0-9.eE+]+).*" "\\1" grading "${grading_line}")
        string(APPEND graded_sh " --grading ${grading}")
      endif()
      if(gcorners_line)
        string(REGEX REPLACE "^[ \t]*gold_graded_corners[ \t]*=[ \t]*([0-9]+).*" "\\1" gcorners "${gcorners_line}")
        string(APPEND graded_sh " --graded-corners ${gcorners}")
      endif()
    endif()
    set(gold_cmd "${FEM_DIR}/study ${ini} --work @WORK@ --gold @GOLD@ --levels '${levels}' ${graded_sh} --quad ${quad} ${window_sh} --gold-only --jobs @JOBS@")
  elseif(two_level_line)
    set(gold_cmd "${FEM_DIR}/gold-two-level ${ini} --coarse 12:800 --fine 24:1600 --work @WORK@ -o @GOLD@")
  elseif(period_line)
    string(REGEX REPLACE ".*=[ \t]*(u[xy]).*" "\\1" comp "${period_line}")
    set(gold_cmd "${FEM_DIR}/gold-two-level ${ini} --coarse 3:1000 --fine 5:2000 --work @WORK@ -o @GOLD@ && ${FEM_DIR}/gold-period @GOLD@ --component ${comp} --coarse @WORK@/${stem}_m3_n1000.csv")
    # the committed gold is complete: the period keys, the output grid, Newmark's energy
    add_test(NAME fem_gold_${stem} COMMAND ${FEM_TESTS}/test-gold-period ${FEM_DIR}/gold/${stem}.csv ${ini}
             $<TARGET_FILE:sphsolid>)
    set_tests_properties(fem_gold_${stem} PROPERTIES LABELS "unit;fem" TIMEOUT 60)
  endif()
  if(gold_cmd)
    set(gold ${FEM_DIR}/gold/${stem}.csv)
    # the cost: the cpu seconds of the committed gold's finest run (0 for a new gold)
    set(cost 0)
    if(EXISTS ${gold})
      file(STRINGS ${gold} cpu_line REGEX "^# cpu_time_s: [0-9]")
      if(cpu_line)
        string(REGEX REPLACE "^# cpu_time_s: ([0-9]+).*" "\\1" cost "${cpu_line}")
      endif()
    endif()
    string(REPLACE "@GOLD@" "${gold}" target_cmd "${gold_cmd}")
    string(REPLACE "@WORK@" "${CMAKE_CURRENT_BINARY_DIR}/gold-work/${stem}" target_cmd "${target_cmd}")
    string(REPLACE "@JOBS@" "1" pool_cmd "${target_cmd}")
    string(REPLACE "@JOBS@" "2" target_cmd "${target_cmd}")
    add_custom_target(fem_gold_${stem}
      COMMAND ${CMAKE_COMMAND} -E env ${FEM_ENV} SPHSOLID=$<TARGET_FILE:sphsolid> sh -c "${target_cmd}"
      USES_TERMINAL COMMENT "FEM gold file of ${stem} (long)")
    add_dependencies(fem_gold_${stem} sphsolid)
    string(APPEND FEM_GOLD_LIST "${cost}\t${stem}\t${gold}\texport ${FEM_ENV_SH} SPHSOLID=$<TARGET_FILE:sphsolid>; ${pool_cmd}\n")
    # make nightly: the gold again in the build tree, checked against the committed files
    set(regen ${CMAKE_CURRENT_BINARY_DIR}/regen/${stem}.csv)
    string(REPLACE "@GOLD@" "${regen}" regen_cmd "${gold_cmd}")
    string(REPLACE "@WORK@" "${CMAKE_CURRENT_BINARY_DIR}/regen/${stem}" regen_cmd "${regen_cmd}")
    string(REPLACE "@JOBS@" "1" regen_cmd "${regen_cmd}")   # ctest -j runs two of them at a time
    add_test(NAME fem_regen_${stem}
      COMMAND sh -c "${regen_cmd} && ${FEM_DIR}/gold-check ${regen} ${gold} && ${FEM_DIR}/gold-check ${CMAKE_CURRENT_BINARY_DIR}/regen/${stem}.fields.csv ${FEM_DIR}/gold/${stem}.fields.csv"
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    # COST: the costliest start first; the timeout allows a loaded machine 3x the committed cpu time
    math(EXPR regen_timeout "3600 + 3 * ${cost}")
    set_tests_properties(fem_regen_${stem} PROPERTIES LABELS "nightly;fem;regen" COST ${cost}
      TIMEOUT ${regen_timeout} ENVIRONMENT "${FEM_ENV};SPHSOLID=$<TARGET_FILE:sphsolid>")
  endif()
endforeach()
# golds.txt: cost <TAB> case <TAB> gold file <TAB> the command that makes it (reference/regenerate)
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/golds.txt CONTENT "${FEM_GOLD_LIST}")
