# ctest tests that run the `sphv` command line as a user would
# (docs/formats.md §1, §2): malformed particle files and bad options are refused with
# a message naming the problem, a non-zero exit and no output file; good
# runs write their results; every subcommand's --help shows a sample run.
set(_sphv_cli_run "${CMAKE_CURRENT_LIST_DIR}/scripts/run_cli.cmake")
set(_sphv_cli_data "${CMAKE_CURRENT_LIST_DIR}/data")
set(_sphv_cli_out "${CMAKE_CURRENT_BINARY_DIR}/cli_out")
file(MAKE_DIRECTORY "${_sphv_cli_out}")

# sphv_cli_test(NAME ARGS a|b|c [EXIT e] [OUTPUT 0|1] [STDERR re] [STDOUT re] [CONTENT re])
function(sphv_cli_test name)
  cmake_parse_arguments(T "" "ARGS;EXIT;OUTPUT;STDERR;STDOUT;CONTENT" "" ${ARGN})
  set(out "${_sphv_cli_out}/${name}.csv")
  string(REPLACE "@OUT@" "${out}" args "${T_ARGS}")
  set(defs -DCLI=$<TARGET_FILE:sphv_cli> "-DARGS=${args}" "-DOUT=${out}")
  if(DEFINED T_EXIT)
    list(APPEND defs "-DEXPECT_EXIT=${T_EXIT}")
  endif()
  if(DEFINED T_OUTPUT)
    list(APPEND defs "-DEXPECT_OUTPUT=${T_OUTPUT}")
  endif()
  if(DEFINED T_STDERR)
    list(APPEND defs "-DSTDERR_REGEX=${T_STDERR}")
  endif()
  if(DEFINED T_STDOUT)
    list(APPEND defs "-DSTDOUT_REGEX=${T_STDOUT}")
  endif()
  if(DEFINED T_CONTENT)
    list(APPEND defs "-DOUT_REGEX=${T_CONTENT}")
  endif()
  add_test(NAME cli.${name} COMMAND ${CMAKE_COMMAND} ${defs} -P "${_sphv_cli_run}")
  set_tests_properties(cli.${name} PROPERTIES LABELS unit)
endfunction()

# --- every malformed particle file of docs/formats.md §1 (data/README.md) -
# file name -> line the message names and a phrase of the problem.
set(_malformed
  "missing_column|2|missing required column 'mass'"
  "non_numeric|3|'zero' is not a number"
  "non_finite|3|not finite"
  "nan_position|3|not finite"
  "boundary_without_normal|3|boundary particle without a normal"
  "boundary_non_unit_normal|3|not a unit vector"
  "empty||empty file"
  "header_only||no particles"
  "duplicate_position|5|duplicate position: same as line 3"
  "duplicate_position_3d|3|duplicate position"
  "zero_mass|3|mass must be positive"
  "negative_mass|2|mass must be positive"
  "negative_rho|2|rho must be positive"
  "bad_kind|2|is not fluid, boundary, 0 or 1"
  "ragged_row|3|has 2 fields, the header has 3")
foreach(entry IN LISTS _malformed)
  string(REPLACE "|" ";" parts "${entry}")
  list(GET parts 0 file)
  list(GET parts 1 line)
  list(GET parts 2 problem)
  set(path "${_sphv_cli_data}/${file}.csv")
  string(REGEX REPLACE "([][.*+?()^$])" "\\\\\\1" problem_re "${problem}")
  string(REGEX REPLACE "([][.*+?()^$])" "\\\\\\1" path_re "${path}")
  sphv_cli_test(eval_refuses_${file}
    ARGS "eval|--particles|${path}|--kernel|poly6|--h|0.3|--field|x|--out|@OUT@"
    EXIT 1 OUTPUT 0 STDERR "${path_re}:${line}:?.*${problem_re}")
endforeach()
sphv_cli_test(eval_refuses_missing_file
  ARGS "eval|--particles|${_sphv_cli_data}/does_not_exist.csv|--kernel|poly6|--h|0.3|--field|x|--out|@OUT@"
  EXIT 1 OUTPUT 0 STDERR "does_not_exist.csv: cannot open")

# --- bad options: usage errors (exit 2), no output ------------------------
set(_good "${_sphv_cli_out}/good_2d_particles.csv")
add_test(NAME cli.layout_good_2d COMMAND sphv_cli layout --dx 0.1 --band 0.3 --kernel poly6 --h 0.3 --out "${_good}")
set_tests_properties(cli.layout_good_2d PROPERTIES LABELS unit FIXTURES_SETUP sphv_good_2d)
foreach(bad "kernel|poly7" "h|0" "h|-0.2" "h|nan" "h|inf" "h|abc")
  string(REPLACE "|" ";" kv "${bad}")
  list(GET kv 0 opt)
  list(GET kv 1 val)
  set(kernel poly6)
  set(h 0.3)
  set(${opt} ${val})
  string(MAKE_C_IDENTIFIER "${opt}_${val}" id)
  sphv_cli_test(eval_refuses_${id}
    ARGS "eval|--particles|${_good}|--kernel|${kernel}|--h|${h}|--field|x|--out|@OUT@"
    EXIT 2 OUTPUT 0 STDERR "--${opt}")
  set_tests_properties(cli.eval_refuses_${id} PROPERTIES FIXTURES_REQUIRED sphv_good_2d)
endforeach()
sphv_cli_test(eval_refuses_bad_field
  ARGS "eval|--particles|${_good}|--kernel|poly6|--h|0.3|--field|sin(x|--out|@OUT@"
  EXIT 2 OUTPUT 0 STDERR "--field: in expression 'sin\\(x' at character 6: missing '\\)'")
sphv_cli_test(eval_refuses_z_in_2d
  ARGS "eval|--particles|${_good}|--kernel|poly6|--h|0.3|--field|x*z|--out|@OUT@"
  EXIT 2 OUTPUT 0 STDERR "variable 'z' is not allowed in 2D")
sphv_cli_test(eval_refuses_vector_field_of_wrong_size
  ARGS "eval|--particles|${_good}|--kernel|poly6|--h|0.3|--vector-field|x@SEMI@y@SEMI@1|--out|@OUT@"
  EXIT 2 OUTPUT 0 STDERR "needs 2 components")
sphv_cli_test(eval_refuses_missing_field
  ARGS "eval|--particles|${_good}|--kernel|poly6|--h|0.3|--out|@OUT@"
  EXIT 2 OUTPUT 0 STDERR "--field")
sphv_cli_test(eval_refuses_unwritable_output
  ARGS "eval|--particles|${_good}|--kernel|poly6|--h|0.3|--field|x|--out|/proc/sphv_no_such_place/r.csv"
  EXIT nonzero STDERR "cannot")
foreach(t eval_refuses_bad_field eval_refuses_z_in_2d eval_refuses_vector_field_of_wrong_size
          eval_refuses_missing_field eval_refuses_unwritable_output)
  set_tests_properties(cli.${t} PROPERTIES FIXTURES_REQUIRED sphv_good_2d)
endforeach()

# --- good runs ------------------------------------------------------------
sphv_cli_test(eval_example ARGS "eval|--example|--out|@OUT@" EXIT 0 OUTPUT 1
  CONTENT "\nx,y,rho,f,grad_exact_x,grad_exact_y,grad_basic_x,grad_basic_y,grad_difference_x,grad_difference_y,grad_symmetric_x,grad_symmetric_y,grad_corrected_x,grad_corrected_y,lap_exact,lap_basic,lap_difference,lap_brookshaw,lap_fatehi_manzari,lap_fm_exact\n")
sphv_cli_test(eval_spiky_basic_laplacian_is_nan_with_a_note
  ARGS "eval|--example|--kernel|spiky|--out|@OUT@" EXIT 0 OUTPUT 1
  STDERR "note: lap_basic with kernel spiky" CONTENT ",nan,")
sphv_cli_test(eval_vector_field
  ARGS "eval|--particles|${_good}|--kernel|cubic|--h|0.3|--vector-field|x*y@SEMI@-y|--out|@OUT@"
  EXIT 0 OUTPUT 1 CONTENT "\nx,y,rho,div_exact,div_basic,div_difference,div_corrected\n")
set_tests_properties(cli.eval_vector_field PROPERTIES FIXTURES_REQUIRED sphv_good_2d)
sphv_cli_test(layout_refuses_bad_box
  ARGS "layout|--dx|0.1|--box|0,0,1|--kernel|poly6|--h|0.2|--out|@OUT@" EXIT 2 OUTPUT 0 STDERR "--box")
sphv_cli_test(layout_refuses_dx_not_fitting
  ARGS "layout|--dx|0.3|--kernel|poly6|--h|0.2|--out|@OUT@" EXIT 1 OUTPUT 0 STDERR "not a whole number")
sphv_cli_test(layout_3d ARGS "layout|--dx|0.25|--box|0,0,0,1,1,1|--band|0.5|--kernel|wendland-c2|--h|0.5|--out|@OUT@"
  EXIT 0 OUTPUT 1 CONTENT "^x,y,z,mass,rho,kind,nx,ny,nz\n")
sphv_cli_test(list_kernels ARGS "list|kernels" EXIT 0
  STDOUT "poly6.*spiky.*cubic.*quintic.*wendland-c2.*wendland-c4.*gaussian")
sphv_cli_test(list_formulas ARGS "list|formulas" EXIT 0
  STDOUT "gradient +basic.*gradient +difference.*gradient +symmetric.*gradient +corrected.*laplacian +basic.*laplacian +difference.*laplacian +brookshaw.*laplacian +fatehi-manzari.*laplacian +fm-exact.*divergence +basic.*divergence +difference.*divergence +corrected")
sphv_cli_test(list_refuses_unknown_topic ARGS "list|colours" EXIT 2)
foreach(cmd eval layout list)
  sphv_cli_test(${cmd}_help_shows_a_sample_run ARGS "${cmd}|--help" EXIT 0 STDOUT "Sample runs?:\n +sphv ${cmd}")
endforeach()

add_test(NAME cli.version_names_the_built_commit
  COMMAND "${CMAKE_COMMAND}" -DCLI=$<TARGET_FILE:sphv_cli> "-DSOURCE_DIR=${PROJECT_SOURCE_DIR}"
          -P "${CMAKE_CURRENT_LIST_DIR}/scripts/check_version_commit.cmake")
set_tests_properties(cli.version_names_the_built_commit PROPERTIES LABELS unit TIMEOUT 30)
