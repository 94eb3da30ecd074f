# Runs the sphv command line once and checks what a user would see
# (used by ../eval_cli.cmake; run with cmake -P).
#
#   -DCLI=path/to/sphv
#   -DARGS=eval|--particles|P.csv|...   arguments separated by '|' ("@SEMI@" stands for ';')
#   -DOUT=path                          the --out file (removed first)
#   -DEXPECT_EXIT=0|nonzero|N           expected exit status
#   -DEXPECT_OUTPUT=0|1                 whether OUT must exist afterwards
#   -DSTDERR_REGEX=...                  optional, must match stderr
#   -DSTDOUT_REGEX=...                  optional, must match stdout
#   -DOUT_REGEX=...                     optional, must match the content of OUT
if(NOT DEFINED CLI OR NOT DEFINED ARGS)
  message(FATAL_ERROR "run_cli.cmake needs -DCLI and -DARGS")
endif()
string(REPLACE "|" ";" args "${ARGS}")
string(REPLACE "@SEMI@" "\\;" args "${args}")
if(DEFINED OUT)
  file(REMOVE "${OUT}")
endif()
execute_process(COMMAND "${CLI}" ${args} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "exit ${rc}\nstdout: ${out}\nstderr: ${err}")

if(EXPECT_EXIT STREQUAL "nonzero")
  if(rc EQUAL 0)
    message(FATAL_ERROR "expected a non-zero exit status, got 0")
  endif()
elseif(DEFINED EXPECT_EXIT)
  if(NOT rc EQUAL EXPECT_EXIT)
    message(FATAL_ERROR "expected exit status ${EXPECT_EXIT}, got ${rc}")
  endif()
endif()
if(DEFINED STDERR_REGEX AND NOT err MATCHES "${STDERR_REGEX}")
  message(FATAL_ERROR "stderr does not match '${STDERR_REGEX}'")
endif()
if(DEFINED STDOUT_REGEX AND NOT out MATCHES "${STDOUT_REGEX}")
  message(FATAL_ERROR "stdout does not match '${STDOUT_REGEX}'")
endif()
if(DEFINED OUT AND DEFINED EXPECT_OUTPUT)
  if(EXPECT_OUTPUT AND NOT EXISTS "${OUT}")
    message(FATAL_ERROR "no output file ${OUT}")
  endif()
  if(NOT EXPECT_OUTPUT AND EXISTS "${OUT}")
    message(FATAL_ERROR "an output file ${OUT} was written although the run failed")
  endif()
  # No temporary file may be left beside it either.
  get_filename_component(dir "${OUT}" DIRECTORY)
  get_filename_component(name "${OUT}" NAME)
  file(GLOB leftovers "${dir}/${name}.tmp-*")
  if(leftovers)
    message(FATAL_ERROR "temporary files left behind: ${leftovers}")
  endif()
endif()
if(DEFINED OUT_REGEX)
  file(READ "${OUT}" content)
  if(NOT content MATCHES "${OUT_REGEX}")
    message(FATAL_ERROR "${OUT} does not match '${OUT_REGEX}'")
  endif()
endif()
