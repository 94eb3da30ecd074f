# verify.cmake — the verification studies in ctest.
#
#  verify_quick_check       sphv verify --study quick --check: every theory check of
#                           the quick study and its stored baseline (labels verification;quick)
#  verify_default_check     the default study, the same (label slow: minutes)
#  verify.full_check        the full study (every kernel), the same (label slow: about 4
#                           minutes on 2 idle cores, one process); the summary prints the not-applicable and
#                           excluded counts of every check
#  verify_detects_mutation  proves the checks can fail: with the hidden developer option
#                           --mutate drop-grad-rho (the difference Laplacian without its
#                           grad rho term, harness/mutants.hpp) the quick study must exit 4
#                           and name the failing case; the stored baselines stay unchanged
#  verify_user_study        an example study file from verification/studies runs and checks
#  verify_bad_study         a malformed study file is refused with a message naming it
#
# OMP_WAIT_POLICY=passive: the studies alternate parallel operator loops with
# serial bookkeeping; spinning OpenMP workers would steal the shared cores.
set(_sphv_verify_env "OMP_WAIT_POLICY=passive")
set(_sphv_verify_dir "${CMAKE_CURRENT_BINARY_DIR}/verify")
set(_sphv_baselines "${PROJECT_SOURCE_DIR}/verification/baselines")

add_test(NAME verify_quick_check
  COMMAND sphv_cli verify --study quick --check --no-tables --out "${_sphv_verify_dir}/quick"
          --baselines "${_sphv_baselines}")
set_tests_properties(verify_quick_check PROPERTIES
  LABELS "verification;quick" TIMEOUT 600 ENVIRONMENT "${_sphv_verify_env}"
  PASS_REGULAR_EXPRESSION "verify --check: all [0-9]+ theory checks passed")

add_test(NAME verify_default_check
  COMMAND sphv_cli verify --check --no-tables --out "${_sphv_verify_dir}/default"
          --baselines "${_sphv_baselines}")
set_tests_properties(verify_default_check PROPERTIES
  LABELS "verification;slow" TIMEOUT 1800 ENVIRONMENT "${_sphv_verify_env}"
  PASS_REGULAR_EXPRESSION "verify --check: all [0-9]+ theory checks passed")

add_test(NAME verify.full_check
  COMMAND sphv_cli verify --study full --check --no-tables --out "${_sphv_verify_dir}/full"
          --baselines "${_sphv_baselines}")
set_tests_properties(verify.full_check PROPERTIES
  LABELS "verification;slow" TIMEOUT 5400 ENVIRONMENT "${_sphv_verify_env}"
  PASS_REGULAR_EXPRESSION "verify --check: all [0-9]+ theory checks passed \\([0-9]+ cases passed, [0-9]+ not applicable, [0-9]+ excluded\\)")

add_test(NAME verify_detects_mutation
  COMMAND ${CMAKE_COMMAND}
    "-DCMD=OMP_WAIT_POLICY=passive $<TARGET_FILE:sphv_cli> verify --study ${PROJECT_SOURCE_DIR}/verification/studies/mutation-sensitivity.json --mutate drop-grad-rho --check --quiet --out out --baselines ${_sphv_baselines}"
    "-DWORKDIR=${_sphv_verify_dir}/mutation"
    -DEXIT=4
    "-DSTDERR_REGEX=verify --check: [1-9][0-9]* theory check\\(s\\) failed"
    "-DSTDOUT_REGEX=FAIL difference-laplacian-is-the-thesis-derivation laplacian-derivation/difference/poly6/quadratic/jittered-0.3/band/fixed-ratio-2/2d level 0"
    "-DUNCHANGED=${_sphv_baselines}"
    -P "${CMAKE_CURRENT_SOURCE_DIR}/expect_failure.cmake")
set_tests_properties(verify_detects_mutation PROPERTIES LABELS "verification;quick" TIMEOUT 600)

# The same study without the mutation passes: the failure above is the mutation's.
add_test(NAME verify_mutation_study_passes_unmutated
  COMMAND sphv_cli verify --study "${PROJECT_SOURCE_DIR}/verification/studies/mutation-sensitivity.json"
          --check --no-tables --out "${_sphv_verify_dir}/mutation-control" --baselines "${_sphv_baselines}")
set_tests_properties(verify_mutation_study_passes_unmutated PROPERTIES
  LABELS "verification;quick" TIMEOUT 600 ENVIRONMENT "${_sphv_verify_env}"
  PASS_REGULAR_EXPRESSION "verify --check: all [0-9]+ theory checks passed")

add_test(NAME verify_user_study
  COMMAND sphv_cli verify --study "${PROJECT_SOURCE_DIR}/verification/studies/example.json"
          --check --no-tables --out "${_sphv_verify_dir}/example" --baselines "${_sphv_baselines}")
set_tests_properties(verify_user_study PROPERTIES
  LABELS "verification;quick" TIMEOUT 600 ENVIRONMENT "${_sphv_verify_env}"
  PASS_REGULAR_EXPRESSION "verify --check: all [0-9]+ theory checks passed")

# docs/method.md §7's figures (the README's table): on 0.3 jitter the standard
# Laplacians diverge and fm-exact converges; the theory checks judge it.
add_test(NAME verify_consistent_laplacians
  COMMAND sphv_cli verify --study "${PROJECT_SOURCE_DIR}/verification/studies/consistent-laplacians.json"
          --check --no-tables --out "${_sphv_verify_dir}/consistent-laplacians" --baselines "${_sphv_baselines}")
set_tests_properties(verify_consistent_laplacians PROPERTIES
  LABELS "verification;quick" TIMEOUT 600 ENVIRONMENT "${_sphv_verify_env}"
  PASS_REGULAR_EXPRESSION "verify --check: all [0-9]+ theory checks passed")

add_test(NAME verify_bad_study
  COMMAND ${CMAKE_COMMAND}
    "-DCMD=printf '{\"name\": \"x\", \"sweeps\": [{\"kernels\": [\"poly7\"], \"layouts\": [], \"paths\": [], \"operators\": []}]}' > bad.json && $<TARGET_FILE:sphv_cli> verify --study bad.json --out out"
    "-DWORKDIR=${_sphv_verify_dir}/bad"
    -DEXIT=1
    "-DSTDERR_REGEX=bad.json: sweep 0: unknown kernel 'poly7'"
    "-DABSENT=out/results.csv"
    -P "${CMAKE_CURRENT_SOURCE_DIR}/expect_failure.cmake")
set_tests_properties(verify_bad_study PROPERTIES LABELS "verification;quick" TIMEOUT 60)

# A study in parts (docs/formats.md §4.3): two shards merged, and two MPI
# ranks, each give the one-process run's tables (cmp of results.csv,
# results.json but for provenance), quick study.
set(_verify_parts "${CMAKE_CURRENT_LIST_DIR}/scripts/check_study_parts.py")
add_test(NAME verify.shards_merge_to_one_run
  COMMAND /usr/bin/python3 "${_verify_parts}" $<TARGET_FILE:sphv_cli> "${CMAKE_CURRENT_BINARY_DIR}/verify_parts/shards" shards)
# no-asan (this test and verify.two_ranks_equal_one_run): three quick studies
# take about 5 minutes under the sanitizers
# (as determinism.verify_quick); the shard and merge code is covered there
# by the bad_input.verify_merge_* cases and the harness unit tests.
set_tests_properties(verify.shards_merge_to_one_run PROPERTIES LABELS "unit;verification;no-asan" TIMEOUT 600
  ENVIRONMENT OMP_NUM_THREADS=1)
if(SPHV_WITH_PETSC)
  add_test(NAME verify.two_ranks_equal_one_run
    COMMAND /usr/bin/python3 "${_verify_parts}" $<TARGET_FILE:sphv_cli> "${CMAKE_CURRENT_BINARY_DIR}/verify_parts/ranks" ranks
            "${SPHV_MPIEXEC}")
  set_tests_properties(verify.two_ranks_equal_one_run PROPERTIES LABELS "unit;verification;mpi;no-asan" TIMEOUT 600
    PROCESSORS 2 ENVIRONMENT "${SPHV_MPI_TEST_ENVIRONMENT};OMP_NUM_THREADS=1")
endif()

# --profile prints where the time went; results.json records every case's time.
add_test(NAME verify.profile
  COMMAND /bin/sh -c "$<TARGET_FILE:sphv_cli> verify --study quick --quiet --profile --out '${CMAKE_CURRENT_BINARY_DIR}/verify_profile' && /usr/bin/python3 -c \"import json; j = json.load(open('${CMAKE_CURRENT_BINARY_DIR}/verify_profile/results.json')); c = j['run']['case_seconds']; assert len(c) > 800 and len({x['case'] for x in c}) == len(c); assert all(x['seconds'] >= 0 for x in c) and sum(x['seconds'] for x in c) <= j['run']['seconds'] * 1.01, j['run']['seconds']\"")
set_tests_properties(verify.profile PROPERTIES LABELS "unit;verification" TIMEOUT 300
  ENVIRONMENT OMP_NUM_THREADS=1 PASS_REGULAR_EXPRESSION "Profile \\(--profile\\): [0-9.]+ s in cases.*slowest cases.*projection/")
