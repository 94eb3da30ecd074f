# `sphv eval` against the independent numpy implementation of method.md §1-3
# (verification/crosscheck): every kernel and formula, 2D and 3D, to 1e-9.
add_test(NAME crosscheck.eval
  COMMAND /usr/bin/python3 "${PROJECT_SOURCE_DIR}/verification/crosscheck/run_crosscheck.py"
          --sphv $<TARGET_FILE:sphv_cli> --workdir "${CMAKE_CURRENT_BINARY_DIR}/crosscheck_work")
set_tests_properties(crosscheck.eval PROPERTIES LABELS "unit;crosscheck" TIMEOUT 600
  FAIL_REGULAR_EXPRESSION "FAILED")
