# Generates the validation suites from cases/*.ini (SPEC section 6: cases are data). Per case and per
# suite named in [case] suites (quick, nightly, paper), the tests are
#   fem_<case>_m<M>      FEM on each matched mesh of [fem] meshes      FIXTURES_SETUP, cached
#   fem_<case>_paper     FEM on [fem] paper_mesh, implicit Euler, [fem] paper_steps  (cached)
#   sph_<case>_<N>_<K>   SPH at each [sph] particles x [sph] kernels   FIXTURES_SETUP
#   cmp_<case>_<N>_<K>   sph_compare against the gold reference, the matched mesh and the paper run
#   validate_begin / validate_report   fixture setup / cleanup around all runs and comparisons
#   validate_unit_*      the comparator's own tests, required by every comparison and the report
# and, for a case in suite paper, the variants study (labels paper, variants) at each [sph] particles N:
#   sphvar_<case>_<N>_<K>_<D>_<F>  sphsolid run with kernel K, sph.deformation=D, sph.force=F (cached;
#                        a breakdown is a result: sph-run --breakdown-status/--breakdown-match)
#   var_<case>_<N>_<K>_<D>_<F>     sph_variant: that run against the gold reference, or its breakdown
# The fem_, sph_ and cmp_ tests carry the case's other suites (quick, nightly) only.
# Nothing here names a case.

set(SPH_VALIDATE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
set(SPH_RUNS ${CMAKE_CURRENT_BINARY_DIR}/runs)
set(SPH_CACHE ${CMAKE_CURRENT_BINARY_DIR}/cache)
set(SPH_REPORTS ${CMAKE_SOURCE_DIR}/reports)
set(SPH_RUN_FEM ${CMAKE_SOURCE_DIR}/reference/run-fem)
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

# sph_ini_read(<file> <prefix>): sets <prefix>_<section>_<key> for every key (comments stripped).
function(sph_ini_read file prefix)
  file(READ ${file} text)
  string(REGEX REPLACE "[;#][^\n]*" "" text "${text}")
  string(REPLACE "\n" ";" lines "${text}")
  set(section "")
  foreach(line IN LISTS lines)
    string(STRIP "${line}" line)
    if(line MATCHES "^\\[([^]]+)\\]$")
      set(section ${CMAKE_MATCH_1})
    elseif(line MATCHES "^([^=]+)=(.*)$")
      string(STRIP "${CMAKE_MATCH_1}" key)
      string(STRIP "${CMAKE_MATCH_2}" value)
      set(${prefix}_${section}_${key} "${value}" PARENT_SCOPE)
    endif()
  endforeach()
endfunction()

# sph_ini_list(<var> <value>): "a, b ,c" -> a;b;c
function(sph_ini_list var value)
  string(REPLACE "," ";" items "${value}")
  set(out "")
  foreach(i IN LISTS items)
    string(STRIP "${i}" i)
    if(NOT i STREQUAL "")
      list(APPEND out ${i})
    endif()
  endforeach()
  set(${var} "${out}" PARENT_SCOPE)
endfunction()

set(SPH_SUITES quick nightly paper)
set(SPH_MANIFEST "")
set(SPH_ALL_LABELS "")

file(GLOB SPH_CASE_FILES CONFIGURE_DEPENDS ${SPH_CASES}/*.ini)
list(SORT SPH_CASE_FILES)
string(REPLACE ";" "|" sph_case_files_joined "${SPH_CASE_FILES}")
target_compile_definitions(test_sph_compare PRIVATE SPH_CASE_FILES="${sph_case_files_joined}")
foreach(ini IN LISTS SPH_CASE_FILES)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${ini})
  get_filename_component(stem ${ini} NAME_WE)
  set(C CI_${stem})
  sph_ini_read(${ini} ${C})
  set(case ${stem})
  if(DEFINED ${C}_case_name AND NOT "${${C}_case_name}" STREQUAL "")
    set(case ${${C}_case_name})
  endif()
  sph_ini_list(suites "${${C}_case_suites}")
  set(labels "")
  set(variants OFF)
  foreach(s IN LISTS suites)
    if(s STREQUAL "paper")
      set(variants ON)
    elseif(s IN_LIST SPH_SUITES)
      list(APPEND labels ${s})
    else()
      message(WARNING "${ini}: [case] suites names unknown suite '${s}' (known: ${SPH_SUITES})")
    endif()
  endforeach()
  if(NOT labels AND NOT variants)
    continue()
  endif()
  sph_ini_list(particles "${${C}_sph_particles}")
  sph_ini_list(kernels "${${C}_sph_kernels}")
  sph_ini_list(meshes "${${C}_fem_meshes}")
  if(NOT kernels)
    set(kernels corrected)
  endif()
  set(paper_fem OFF)
  if(DEFINED ${C}_fem_paper_mesh AND DEFINED ${C}_fem_paper_steps)
    set(paper_fem ON)
  endif()
  if(NOT labels)
    # suite paper only: the variants study, no pass/fail runs and no FEM
    set(meshes "")
    set(kernels "")
    set(paper_fem OFF)
  endif()
  set(scheme euler)
  if(DEFINED ${C}_fem_scheme)
    set(scheme ${${C}_fem_scheme})
  endif()
  set(steps ${${C}_fem_steps})
  set(dir ${SPH_RUNS}/${case})
  set(gold ${CMAKE_SOURCE_DIR}/reference/gold/${case}.csv)
  # An exact case's reference is its exact solution (sphsolid exact), generated here.
  file(STRINGS ${ini} exact_section REGEX "^[ \t]*\\[exact\\]")
  set(gold_fixture "")
  if(exact_section)
    set(gold ${dir}/exact.csv)
    set(gold_fixture exact_${case})
    add_test(NAME exact_${case} COMMAND sh -c "mkdir -p '${dir}' && '${SPH_SOLVER}' exact '${ini}' -o '${gold}'")
    set_tests_properties(exact_${case} PROPERTIES LABELS "${SPH_SUITES}" FIXTURES_SETUP exact_${case} TIMEOUT 120)
  endif()
  set(fem_hash
    --cache ${SPH_CACHE}/fem --hash-dir ${CMAKE_SOURCE_DIR}/reference --hash-file ${ini}
    --hash-file ${FREEFEM_EXE} --hash-file ${GMSH_EXE} --hash-text "freefem ${SPH_FF_VERSION}"
    --hash-export ${SPH_SOLVER} ${ini})
  set(manifest "case\t${case}\t${ini}\ngold\t${case}\t${gold}\n")

  # FEM: matched meshes, then the paper's configuration.
  set(fem_runs "")
  foreach(m IN LISTS meshes)
    list(APPEND fem_runs "m${m}|${m}|${scheme}|${steps}|m=${m} ${scheme} ${steps}")
  endforeach()
  if(paper_fem)
    list(APPEND fem_runs "paper|${${C}_fem_paper_mesh}|euler|${${C}_fem_paper_steps}|paper m=${${C}_fem_paper_mesh} euler ${${C}_fem_paper_steps}")
  endif()
  foreach(run IN LISTS fem_runs)
    string(REPLACE "|" ";" f "${run}")
    list(GET f 0 tag)
    list(GET f 1 m)
    list(GET f 2 sch)
    list(GET f 3 nst)
    list(GET f 4 title)
    string(STRIP "${title}" title)
    set(out ${dir}/fem-${tag}.csv)
    set(fem_args --mesh ${m} --scheme ${sch})
    if(NOT nst STREQUAL "")
      list(APPEND fem_args --steps ${nst})
    endif()
    add_test(NAME fem_${case}_${tag}
      COMMAND ${SPH_VALIDATE_DIR}/sph-run --label "${case} fem ${title}" --out ${out} ${fem_hash}
              -- ${SPH_RUN_FEM} ${ini} ${fem_args})
    set_tests_properties(fem_${case}_${tag} PROPERTIES LABELS "${labels};fem" FIXTURES_SETUP fem_${case}_${tag}
      FIXTURES_REQUIRED validate_report
      TIMEOUT 3600 ENVIRONMENT "FF_LOADPATH=${SPH_FF_LOADPATH};OMP_NUM_THREADS=1;SPHSOLID=${SPH_SOLVER}")
    string(APPEND manifest "fem\t${case}\t${title}\t${out}\n")
  endforeach()

  foreach(n IN LISTS particles)
    # matched mesh: an m x m grid of P2 triangles has (2m + 1)^2 nodes = n
    set(matched "")
    foreach(m IN LISTS meshes)
      math(EXPR nodes "(2 * ${m} + 1) * (2 * ${m} + 1)")
      if(nodes EQUAL n)
        set(matched ${m})
      endif()
    endforeach()
    foreach(k IN LISTS kernels)
      set(id ${case}_${n}_${k})
      set(out ${dir}/sph-${n}-${k}.csv)
      add_test(NAME sph_${id}
        COMMAND ${SPH_VALIDATE_DIR}/sph-run --label "${case} sph ${n} ${k}" --out ${out}
                --cache ${SPH_CACHE}/sph --hash-file ${SPH_SOLVER} --hash-file ${ini}
                -- ${SPH_SOLVER} run ${ini} --particles ${n} --kernel ${k})
      set_tests_properties(sph_${id} PROPERTIES LABELS "${labels};sph" FIXTURES_SETUP sph_${id}
        FIXTURES_REQUIRED validate_report
        TIMEOUT 3600 ENVIRONMENT "OMP_NUM_THREADS=1")
      string(APPEND manifest "sph\t${case}\t${n}\t${k}\t${out}\n")

      set(rows ${dir}/cmp-${n}-${k}.rows.csv)
      set(args --case ${ini} --run ${out} --gold ${gold} --particles ${n} --kernel ${k} -o ${rows})
      set(needs sph_${id})
      if(NOT matched STREQUAL "")
        list(APPEND args --matched ${dir}/fem-m${matched}.csv --matched-label "fem m=${matched} ${scheme} ${steps}")
        list(APPEND needs fem_${case}_m${matched})
      endif()
      if(DEFINED ${C}_fem_paper_mesh AND DEFINED ${C}_fem_paper_steps)
        list(APPEND args --paper ${dir}/fem-paper.csv --paper-label "fem paper m=${${C}_fem_paper_mesh} euler ${${C}_fem_paper_steps}")
        list(APPEND needs fem_${case}_paper)
      endif()
      list(APPEND needs validate_report validate_comparator ${gold_fixture})
      add_test(NAME cmp_${id} COMMAND sph_compare ${args})
      set_tests_properties(cmp_${id} PROPERTIES LABELS "${labels};compare" FIXTURES_REQUIRED "${needs}" TIMEOUT 120)
      string(APPEND manifest "rows\t${case}\t${n}\t${k}\t${rows}\n")
    endforeach()
  endforeach()

  # The variants study: [sph] particles x kernels x deformation forms x force forms, the lists from
  # [sph] variants_kernels, variants_deformation and variants_force (default: every mode).
  if(variants)
    set(vkernels standard corrected corrected-fd)
    set(vdeform referential rate)
    set(vforce adjoint collocation)
    foreach(key IN ITEMS kernels deformation force)
      if(DEFINED ${C}_sph_variants_${key} AND NOT "${${C}_sph_variants_${key}}" STREQUAL "")
        sph_ini_list(list "${${C}_sph_variants_${key}}")
        if(key STREQUAL "kernels")
          set(vkernels ${list})
        elseif(key STREQUAL "deformation")
          set(vdeform ${list})
        else()
          set(vforce ${list})
        endif()
      endif()
    endforeach()
    foreach(n IN LISTS particles)
      foreach(k IN LISTS vkernels)
        foreach(d IN LISTS vdeform)
          foreach(fo IN LISTS vforce)
            set(id ${case}_${n}_${k}_${d}_${fo})
            set(out ${dir}/var-${n}-${k}-${d}-${fo}.csv)
            set(vrow ${dir}/var-${n}-${k}-${d}-${fo}.row.csv)
            # A breakdown: the solver stops at a step with exit 2 (J <= 0, NaN) or 1 (a singular kernel
            # correction in the rate form) and "step N, t = T" in its message; bad input (also exit 1)
            # fails before any step and stays a failure.
            add_test(NAME sphvar_${id}
              COMMAND ${SPH_VALIDATE_DIR}/sph-run --label "${case} variant ${n} ${k} ${d} ${fo}" --out ${out}
                      --cache ${SPH_CACHE}/sph --hash-file ${SPH_SOLVER} --hash-file ${ini}
                      --breakdown-status 1,2 --breakdown-match "step [0-9]+, t = "
                      -- ${SPH_SOLVER} run ${ini} --particles ${n} --kernel ${k}
                         --set sph.deformation=${d} --set sph.force=${fo})
            set_tests_properties(sphvar_${id} PROPERTIES LABELS "paper;variants;sph" FIXTURES_SETUP sphvar_${id}
              FIXTURES_REQUIRED validate_report TIMEOUT 3600 ENVIRONMENT "OMP_NUM_THREADS=1")
            add_test(NAME var_${id}
              COMMAND sph_variant --case ${ini} --run ${out} --gold ${gold} --particles ${n} --kernel ${k}
                      --deformation ${d} --force ${fo} -o ${vrow})
            set_tests_properties(var_${id} PROPERTIES LABELS "paper;variants;compare"
              FIXTURES_REQUIRED "sphvar_${id};validate_report;validate_comparator;${gold_fixture}" TIMEOUT 120)
            string(APPEND manifest "vsph\t${case}\t${n}\t${k}/${d}/${fo}\t${out}\n")
            string(APPEND manifest "variant\t${case}\t${n}\t${k}/${d}/${fo}\t${vrow}\n")
          endforeach()
        endforeach()
      endforeach()
    endforeach()
    list(APPEND labels paper variants)
  endif()
  # The refinement ladder ([ladder]; labels nightly and paper): SPH at [ladder] particles x kernels,
  # FEM (Newmark) at [ladder] meshes with [ladder] steps, each compared with the gold (or exact)
  # reference, then sph-ladder's tables and, for the orders stated in [ladder] expected, the check.
  if(DEFINED ${C}_ladder_particles AND NOT "${${C}_ladder_particles}" STREQUAL "")
    sph_ini_list(lpart "${${C}_ladder_particles}")
    set(lkern corrected)
    if(DEFINED ${C}_ladder_kernels)
      sph_ini_list(lkern "${${C}_ladder_kernels}")
    endif()
    sph_ini_list(lmesh "${${C}_ladder_meshes}")
    sph_ini_list(lsteps "${${C}_ladder_steps}")
    set(lgrad "")
    if(DEFINED ${C}_ladder_grading)
      string(REPLACE " " ";" lgrad "${${C}_ladder_grading}")
    endif()
    set(lexp "")
    if(DEFINED ${C}_ladder_expected)
      set(lexp "${${C}_ladder_expected}")
    endif()
    set(lfemexp "")
    if(DEFINED ${C}_ladder_fem_expected)
      set(lfemexp --fem-expected "${${C}_ladder_fem_expected}")
    endif()
    set(lfrom 0)
    if(DEFINED ${C}_ladder_fit_from)
      set(lfrom ${${C}_ladder_fit_from})
    endif()
    set(specs "")
    set(lspecs "")
    set(llong "")
    if(DEFINED ${C}_ladder_long_particles)
      sph_ini_list(llong "${${C}_ladder_long_particles}")
    endif()
    foreach(n IN LISTS lpart llong)
      set(llabels "nightly;paper;ladder")
      set(lfix ladder_${case})
      if(n IN_LIST llong)
        set(llabels "paper;ladder;long")
        set(lfix ladder_long_${case})
      endif()
      foreach(k IN LISTS lkern)
        set(id ${case}_${n}_${k})
        set(out ${dir}/ladder-sph-${n}-${k}.csv)
        set(rows ${dir}/ladder-cmp-${n}-${k}.rows.csv)
        add_test(NAME lsph_${id}
          COMMAND ${SPH_VALIDATE_DIR}/sph-run --label "${case} ladder sph ${n} ${k}" --out ${out}
                  --cache ${SPH_CACHE}/sph --hash-file ${SPH_SOLVER} --hash-file ${ini}
                  -- ${SPH_SOLVER} run ${ini} --particles ${n} --kernel ${k} --quiet)
        set_tests_properties(lsph_${id} PROPERTIES LABELS "${llabels};sph" FIXTURES_SETUP lsph_${id}
          TIMEOUT 3600 ENVIRONMENT "OMP_NUM_THREADS=1")
        add_test(NAME lcmp_${id} COMMAND sph_compare --case ${ini} --run ${out} --gold ${gold} --particles ${n}
                 --kernel ${k} --verdicts info -o ${rows})
        set_tests_properties(lcmp_${id} PROPERTIES LABELS "${llabels};compare"
          FIXTURES_REQUIRED "lsph_${id};validate_comparator;${gold_fixture}" FIXTURES_SETUP ${lfix} TIMEOUT 120)
        if(n IN_LIST llong)
          list(APPEND lspecs "SPH ${k}|${n}|${n}|${rows}|${out}")
        else()
          list(APPEND specs "SPH ${k}|${n}|${n}|${rows}|${out}")
        endif()
      endforeach()
    endforeach()
    list(LENGTH lmesh nmesh)
    if(nmesh GREATER 0)
      math(EXPR last "${nmesh} - 1")
      foreach(i RANGE ${last})
        list(GET lmesh ${i} m)
        list(GET lsteps ${i} st)
        math(EXPR nodes "(2 * ${m} + 1) * (2 * ${m} + 1)")
        set(out ${dir}/ladder-fem-m${m}.csv)
        set(rows ${dir}/ladder-fcmp-m${m}.rows.csv)
        add_test(NAME lfem_${case}_m${m}
          COMMAND ${SPH_VALIDATE_DIR}/sph-run --label "${case} ladder fem m=${m} newmark ${st}" --out ${out} ${fem_hash}
                  -- ${SPH_RUN_FEM} ${ini} --mesh ${m} --scheme newmark --steps ${st} ${lgrad})
        set_tests_properties(lfem_${case}_m${m} PROPERTIES LABELS "nightly;paper;ladder;fem" FIXTURES_SETUP lfem_${case}_m${m}
          TIMEOUT 3600 ENVIRONMENT "FF_LOADPATH=${SPH_FF_LOADPATH};OMP_NUM_THREADS=1;SPHSOLID=${SPH_SOLVER}")
        add_test(NAME lfcmp_${case}_m${m} COMMAND sph_compare --case ${ini} --run ${out} --gold ${gold}
                 --particles ${nodes} --kernel fem --verdicts info -o ${rows})
        set_tests_properties(lfcmp_${case}_m${m} PROPERTIES LABELS "nightly;paper;ladder;compare"
          FIXTURES_REQUIRED "lfem_${case}_m${m};validate_comparator;${gold_fixture}" FIXTURES_SETUP ladder_${case} TIMEOUT 120)
        list(APPEND specs "FEM P2 newmark|${nodes}|${nodes}|${rows}|${out}")
      endforeach()
    endif()
    # h: the spacing, W / (sqrt(N) - 1) for N particles or nodes on a square lattice
    set(hspecs "")
    set(hlong "")
    foreach(sp IN LISTS specs lspecs)
      string(REPLACE "|" ";" f "${sp}")
      list(GET f 1 res)
      list(GET f 0 meth)
      list(GET f 3 rws)
      list(GET f 4 run)
      execute_process(COMMAND awk "BEGIN { printf \"%.12g\", ${${C}_geometry_W} / (sqrt(${res}) - 1) }"
                      OUTPUT_VARIABLE hval)
      if(sp IN_LIST lspecs)
        list(APPEND hlong "${meth}|${res}|${hval}|${rws}|${run}")
      else()
        list(APPEND hspecs "${meth}|${res}|${hval}|${rws}|${run}")
      endif()
    endforeach()
    set(check "")
    if(NOT lexp STREQUAL "")
      set(check --check --expected ${lexp} ${lfemexp} --fit-from ${lfrom})
    endif()
    add_test(NAME ladder_${case}
      COMMAND ${SPH_VALIDATE_DIR}/sph-ladder --case ${case} --out ${CMAKE_CURRENT_BINARY_DIR}/ladder/${case}
              --table $<TARGET_FILE:sph_table> ${check} -- ${hspecs})
    set_tests_properties(ladder_${case} PROPERTIES LABELS "nightly;paper;ladder" FIXTURES_REQUIRED ladder_${case}
      TIMEOUT 120)
    if(hlong)
      # make paper only: the same tables and checks with the long levels ([ladder] long_particles) added
      add_test(NAME ladder_long_${case}
        COMMAND ${SPH_VALIDATE_DIR}/sph-ladder --case ${case} --out ${CMAKE_CURRENT_BINARY_DIR}/ladder/${case}
                --table $<TARGET_FILE:sph_table> ${check} -- ${hspecs} ${hlong})
      set_tests_properties(ladder_long_${case} PROPERTIES LABELS "paper;ladder;long" DEPENDS ladder_${case}
        FIXTURES_REQUIRED "ladder_${case};ladder_long_${case}" TIMEOUT 120)
    endif()
  endif()
  string(APPEND SPH_MANIFEST "${manifest}")
  list(APPEND SPH_ALL_LABELS ${labels})
endforeach()

# One report per CTest invocation: it holds the comparisons that ran (whatever the label
# selection), and fails if one that should have produced rows did not.
if(SPH_ALL_LABELS)
  list(REMOVE_DUPLICATES SPH_ALL_LABELS)
  set(manifest ${CMAKE_CURRENT_BINARY_DIR}/manifest.tsv)
  file(WRITE ${manifest} "${SPH_MANIFEST}")
  add_test(NAME validate_begin COMMAND ${SPH_VALIDATE_DIR}/sph-report --begin --manifest ${manifest})
  set_tests_properties(validate_begin PROPERTIES LABELS "${SPH_ALL_LABELS}" FIXTURES_SETUP validate_report)
  add_test(NAME validate_report
    COMMAND ${SPH_VALIDATE_DIR}/sph-report --manifest ${manifest} --reports ${SPH_REPORTS}
            --source ${CMAKE_SOURCE_DIR} --exe $<TARGET_FILE:sph_report> --gnuplot ${GNUPLOT_EXE}
            --plots ${SPH_VALIDATE_DIR}/plots)
  set_tests_properties(validate_report PROPERTIES LABELS "${SPH_ALL_LABELS}" FIXTURES_CLEANUP validate_report
    FIXTURES_REQUIRED validate_comparator TIMEOUT 300)
  # No comparison and no report from a comparator that fails its own tests.
  set_tests_properties(validate_unit_compare validate_unit_report validate_unit_variants PROPERTIES
    LABELS "unit;${SPH_ALL_LABELS}" FIXTURES_SETUP validate_comparator)
endif()
