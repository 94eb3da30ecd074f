# `sphv project` (interfaces.md) as a user runs it:
#  - crosscheck.projection: q, grad q, v and the divergences agree with an
#    independent dense assembly + least-squares solve of method.md §4
#    (verification/crosscheck/projection_crosscheck.py) to 1e-6 relative, for
#    both Laplacians and the solvers cgnr, spqr, cholmod, on a lattice + band,
#    a jittered lattice + band and a 3D lattice + band;
#  - a solver that does not converge exits with status 3 and writes nothing,
#    unless --accept-unconverged; unknown solvers are usage errors (2);
#  - `sphv list solvers` names every solver.
set(_proj_work "${CMAKE_CURRENT_BINARY_DIR}/project_cli")
file(MAKE_DIRECTORY "${_proj_work}")
set(_proj_fail "${CMAKE_CURRENT_LIST_DIR}/expect_failure.cmake")

add_test(NAME crosscheck.projection
  COMMAND /usr/bin/python3 "${PROJECT_SOURCE_DIR}/verification/crosscheck/projection_crosscheck.py"
          $<TARGET_FILE:sphv_cli> "${_proj_work}/crosscheck")
# One thread: these matrices are small, and Eigen's threaded products only
# slow them down on a shared machine.
set_tests_properties(crosscheck.projection PROPERTIES LABELS crosscheck TIMEOUT 600
  ENVIRONMENT OMP_NUM_THREADS=1)

# The thesis's layout (19 x 19, band 0.2); gauss-seidel meets a zero pivot in
# the Neumann rows, so it cannot converge (solver_gauss_seidel.cpp).
set(_proj_layout "$<TARGET_FILE:sphv_cli> layout --dx 0.05263157894736842 --band 0.2 --kernel poly6 --h 0.2 --out P.csv")
# The vector field "x*y;-y" is spelled with printf's \073 for ';', which
# CMake would otherwise take as a list separator.
set(_proj_gs "$<TARGET_FILE:sphv_cli> project --particles P.csv --kernel poly6 --h 0.2 --velocity \"$(printf 'x*y\\073-y')\" --solver gauss-seidel --out R.csv --report S.json")

add_test(NAME cli.project_not_converged_exits_3
  COMMAND ${CMAKE_COMMAND} "-DCMD=${_proj_layout} && ${_proj_gs}" "-DWORKDIR=${_proj_work}/not_converged"
          "-DSTDERR_REGEX=did not converge.*no output written" -DEXIT=3
          "-DABSENT=${_proj_work}/not_converged/R.csv|${_proj_work}/not_converged/S.json"
          -P "${_proj_fail}")
set_tests_properties(cli.project_not_converged_exits_3 PROPERTIES LABELS unit)

add_test(NAME cli.project_unknown_solver_is_usage_error
  COMMAND ${CMAKE_COMMAND}
          "-DCMD=${_proj_layout} && $<TARGET_FILE:sphv_cli> project --particles P.csv --kernel poly6 --h 0.2 --velocity \"$(printf 'x\\073y')\" --solver magic --out R.csv"
          "-DWORKDIR=${_proj_work}/unknown_solver" "-DSTDERR_REGEX=--solver.*magic|magic.*not in"
          -DEXIT=2 "-DABSENT=${_proj_work}/unknown_solver/R.csv" -P "${_proj_fail}")
set_tests_properties(cli.project_unknown_solver_is_usage_error PROPERTIES LABELS unit)

add_test(NAME cli.project_accept_unconverged_writes
  COMMAND /bin/sh -c "cd '${_proj_work}' && ${_proj_layout} && ${_proj_gs} --accept-unconverged && grep -q '\"converged\": false' S.json && grep -v '^#' R.csv | head -1 | grep -qx 'x,y,q,gradq_x,gradq_y,v_x,v_y,div_before,div_after'")
set_tests_properties(cli.project_accept_unconverged_writes PROPERTIES LABELS unit)

add_test(NAME cli.list_solvers COMMAND $<TARGET_FILE:sphv_cli> list solvers)
set_tests_properties(cli.list_solvers PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "cgnr.*gauss-seidel.*gauss-seidel-normal.*cholmod.*spqr.*bicgstab.*gmres.*cg ")
