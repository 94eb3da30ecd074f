# The scale study (scripts/scale-study.sh, docs/method.md §8.5): every
# solver from N = 10^4 to 10^6 in 2D and 3D, each up to the largest N it
# reaches within 10 minutes. The full sweep takes hours (label slow); the
# smoke run checks the script's rules and output at toy sizes (quick).
set(_scale_script "${PROJECT_SOURCE_DIR}/scripts/scale-study.sh")
set(_scale_check "${CMAKE_CURRENT_SOURCE_DIR}/scripts/check_scale_study.py")

add_test(NAME scale.study_smoke
  COMMAND /bin/sh -c "SIZES_2D='400 900' SIZES_3D=512 SOLVERS='cholmod cgnr cg' LIMIT=120 OUT='${CMAKE_CURRENT_BINARY_DIR}/scale-smoke' '${_scale_script}' '${PROJECT_BINARY_DIR}' > /dev/null && /usr/bin/python3 '${_scale_check}' '${CMAKE_CURRENT_BINARY_DIR}/scale-smoke'")
set_tests_properties(scale.study_smoke PROPERTIES LABELS unit TIMEOUT 300)

add_test(NAME scale.study_skip_rule
  COMMAND /bin/sh -c "SIZES_2D='400 1000000' SIZES_3D=none SOLVERS=cholmod LIMIT=30 OUT='${CMAKE_CURRENT_BINARY_DIR}/scale-skip' '${_scale_script}' '${PROJECT_BINARY_DIR}' > /dev/null && /usr/bin/python3 '${CMAKE_CURRENT_SOURCE_DIR}/scripts/check_scale_skip.py' '${CMAKE_CURRENT_BINARY_DIR}/scale-skip'")
set_tests_properties(scale.study_skip_rule PROPERTIES LABELS unit TIMEOUT 120)

add_test(NAME scale.report_statuses
  COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/scripts/check_scale_statuses.py"
          "${PROJECT_SOURCE_DIR}/scripts/scale-study-report.py" "${CMAKE_CURRENT_BINARY_DIR}/scale-statuses")
set_tests_properties(scale.report_statuses PROPERTIES LABELS unit TIMEOUT 60)

add_test(NAME scale.study
  COMMAND /bin/sh -c "OUT='${PROJECT_BINARY_DIR}/scale-study' '${_scale_script}' '${PROJECT_BINARY_DIR}'")
set_tests_properties(scale.study PROPERTIES LABELS slow TIMEOUT 28800 RUN_SERIAL TRUE)
