# `sphv project` (docs/formats.md) as a user runs it:
#  - crosscheck.projection: q, grad q, v and the divergences agree with an
#    independent dense assembly + least-squares solve of docs/method.md §4
#    (verification/crosscheck/projection_crosscheck.py) to 1e-6 relative, for
#    both Laplacians and the solvers cgnr, spqr, cholmod, on a lattice + band,
#    a jittered lattice + band and a 3D lattice + band;
#  - a solver that does not converge exits with status 3 and writes nothing,
#    unless --accept-unconverged; unknown solvers are usage errors (2);
#  - `sphv list solvers` names every solver;
#  - auto says what it chose; --write-system writes the system sphv solved;
#    AMG fails honestly on the band rows and converges on an M-matrix;
#    --petsc-options reaches PETSc; mpirun -n 2 gives the same q;
#  - --boundary mirror (docs/method.md §8.2): fluid unknowns only, AMG
#    converges on the thesis's layout, one and two ranks agree.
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
  PASS_REGULAR_EXPRESSION "auto.*cgnr.*gauss-seidel.*gauss-seidel-normal.*cholmod.*spqr.*bicgstab.*gmres.*cg ")

# ---- the solver family at scale (docs/method.md §8) -----------------------
# The vector field "sin(3*x)*y;cos(2*y)+x*x", ';' spelled \073 as above.
set(_proj_w "\"$(printf 'sin(3*x)*y\\073cos(2*y)+x*x')\"")
set(_proj_check "${CMAKE_CURRENT_LIST_DIR}/scripts/check_written_system.py")
# A fluid-only jittered set (no band): Brookshaw rows are an M-matrix there.
set(_proj_mlayout "$<TARGET_FILE:sphv_cli> layout --dx 0.025 --jitter 0.3 --seed 3 --kernel wendland-c2 --h 0.075 --out M.csv")
set(_proj_m "$<TARGET_FILE:sphv_cli> project --particles M.csv --kernel wendland-c2 --h 0.075 --laplacian brookshaw --velocity ${_proj_w}")

# --solver auto is the default and says what it chose and why.
add_test(NAME cli.project_auto_says_which
  COMMAND /bin/sh -c "cd '${_proj_work}' && rm -rf auto && mkdir auto && cd auto && ${_proj_layout} && $<TARGET_FILE:sphv_cli> project --particles P.csv --kernel poly6 --h 0.2 --velocity ${_proj_w} --out R.csv --report S.json 2> err.txt && grep -q 'auto chose cholmod: N = 729 <= 20000' err.txt && grep -q '\"selection\": \"auto chose cholmod' S.json")
set_tests_properties(cli.project_auto_says_which PROPERTIES LABELS unit)

# --write-system: A.mtx, b.mtx, unknowns.csv, read back by SciPy, are the
# system whose least-squares solution (NumPy) is R.csv's q.
add_test(NAME cli.project_write_system
  COMMAND /bin/sh -c "cd '${_proj_work}' && rm -rf ws && mkdir ws && cd ws && ${_proj_layout} && $<TARGET_FILE:sphv_cli> project --particles P.csv --kernel poly6 --h 0.2 --velocity ${_proj_w} --solver spqr --write-system sys --out R.csv --report S.json && /usr/bin/python3 '${_proj_check}' sys P.csv R.csv S.json")
set_tests_properties(cli.project_write_system PROPERTIES LABELS unit)

if(SPHV_WITH_PETSC)
  # AMG on the thesis's band rows (zero diagonals): exit 3 with PETSc's
  # KSPConvergedReason in words, and no output.
  add_test(NAME cli.project_amg_on_band_rows_exits_3
    COMMAND ${CMAKE_COMMAND} "-DCMD=${_proj_layout} && $<TARGET_FILE:sphv_cli> project --particles P.csv --kernel poly6 --h 0.2 --laplacian brookshaw --velocity ${_proj_w} --solver petsc-gmres-hypre --out R.csv --report S.json"
            "-DWORKDIR=${_proj_work}/amg_band"
            "-DSTDERR_REGEX=solver petsc-gmres-hypre did not converge \\(numerical-issue, PETSc DIVERGED_[A-Z_]+\\)"
            -DEXIT=3 "-DABSENT=${_proj_work}/amg_band/R.csv|${_proj_work}/amg_band/S.json" -P "${_proj_fail}")
  set_tests_properties(cli.project_amg_on_band_rows_exits_3 PROPERTIES LABELS unit)

  # AMG where it belongs: converged in few iterations, q within 1e-8 of the
  # direct solution the report carries (direct_check).
  add_test(NAME cli.project_amg_on_an_m_matrix
    COMMAND /bin/sh -c "cd '${_proj_work}' && rm -rf amg && mkdir amg && cd amg && ${_proj_mlayout} && ${_proj_m} --solver petsc-gmres-hypre --out R.csv --report S.json && /usr/bin/python3 -c \"import json; j = json.load(open('S.json')); d = j['direct_check']; assert j['converged'] and j['iterations'] <= 30 and d['done'] and d['max_relative'] < 1e-8, (j['iterations'], d)\"")
  set_tests_properties(cli.project_amg_on_an_m_matrix PROPERTIES LABELS unit)

  # --petsc-options reaches PETSc: one iteration is not enough (exit 3, DIVERGED_ITS).
  add_test(NAME cli.project_petsc_options
    COMMAND ${CMAKE_COMMAND} "-DCMD=${_proj_mlayout} && ${_proj_m} --solver petsc-gmres-hypre --petsc-options '-ksp_max_it 1' --out R.csv"
            "-DWORKDIR=${_proj_work}/petsc_options"
            "-DSTDERR_REGEX=did not converge \\(numerical-issue, PETSc DIVERGED_ITS\\)|did not converge \\(not-converged, PETSc DIVERGED_ITS\\)"
            -DEXIT=3 "-DABSENT=${_proj_work}/petsc_options/R.csv" -P "${_proj_fail}")
  set_tests_properties(cli.project_petsc_options PROPERTIES LABELS unit)

  # mpirun -n 2: the same q as one rank (to rounding: the ranks' reductions
  # are ordered differently), one report saying 2 ranks, each of which
  # assembled only its own rows (1600 particles: rank 0 the first 800).
  set(_proj_mpi "${SPHV_MPIEXEC} -n 2")
  set(_proj_cmp "/usr/bin/python3 '${CMAKE_CURRENT_LIST_DIR}/scripts/compare_columns.py'")
  add_test(NAME cli.project_mpirun_2_ranks
    COMMAND /bin/sh -c "cd '${_proj_work}' && rm -rf mpi && mkdir mpi && cd mpi && ${_proj_mlayout} && ${_proj_m} --solver petsc-mumps --out R1.csv && ${_proj_mpi} ${_proj_m} --solver petsc-mumps --out R2.csv --report S2.json && ${_proj_cmp} R1.csv R2.csv q 1e-12 && grep -q '\"ranks\": 2' S2.json && grep -q '\"assembly\": \"distributed\"' S2.json && grep -q '\"rank0_rows\": 800' S2.json")
  set_tests_properties(cli.project_mpirun_2_ranks PROPERTIES LABELS "unit;mpi" PROCESSORS 2
    ENVIRONMENT "${SPHV_MPI_TEST_ENVIRONMENT}")

  # --boundary mirror on the thesis's layout (walls: the unit square): the
  # unknowns are the 361 fluid particles, every particle still gets a row of
  # R.csv, AMG converges and agrees with the direct solve; 2 ranks give 1's q.
  # On 2 ranks each assembles its own rows (rank 0: 181), and the rows they
  # gather for --write-system and the direct check are the one rank's system,
  # entry for entry (the same code computes each row, wherever it runs).
  set(_proj_mirror "$<TARGET_FILE:sphv_cli> project --particles P.csv --kernel poly6 --h 0.2 --laplacian brookshaw --velocity ${_proj_w} --boundary mirror --box 0,0,1,1")
  add_test(NAME cli.project_mirror_boundary
    COMMAND /bin/sh -c "cd '${_proj_work}' && rm -rf mirror && mkdir mirror && cd mirror && ${_proj_layout} && ${_proj_mirror} --solver petsc-gmres-hypre --out R.csv --report S.json --write-system sys1 && ${_proj_mpi} ${_proj_mirror} --solver petsc-gmres-hypre --out R2.csv --report S2.json --write-system sys2 && ${_proj_cmp} R.csv R2.csv q 1e-8 && for f in A.mtx b.mtx unknowns.csv; do grep -v '^[%#]' sys1/$f > d1 && grep -v '^[%#]' sys2/$f > d2 && cmp d1 d2 || exit 1; done && /usr/bin/python3 -c \"import json; j = json.load(open('S2.json')); p = j['parallel']; d = j['direct_check']; assert j['converged'] and p['ranks'] == 2 and p['assembly'] == 'distributed' and p['rank0_rows'] == 181 and j['matrix']['rows'] == 361 and d['done'] and d['max_relative'] < 1e-8, (p, d)\" && /usr/bin/python3 -c \"import json; j = json.load(open('S.json')); d = j['direct_check']; b = j['boundary']; assert j['converged'] and d['done'] and d['max_relative'] < 1e-8 and b['treatment'] == 'mirror' and b['unknowns'] == 361 and b['mirror']['copied'] == 368 and j['matrix']['rows'] == 361, (d, b); assert sum(1 for l in open('R.csv') if not l.startswith('#')) == 1 + 729\"")
  set_tests_properties(cli.project_mirror_boundary PROPERTIES LABELS "unit;mpi" PROCESSORS 2
    ENVIRONMENT "${SPHV_MPI_TEST_ENVIRONMENT}")

  # The ranks' unknowns are numbered along a space-filling curve, so each
  # rank's rows are a compact region whatever the particles' order: on a
  # shuffled particle file (2500 fluid particles, h = 2 dx) under 1/40 of
  # A's entries couple to the other rank (a plain split of the shuffled order
  # would give about half), and 2 ranks give 1 rank's q.
  set(_proj_shuffle "/usr/bin/python3 -c \"import random; L = open('P.csv').read().splitlines(True); c = [l for l in L if l.startswith('#')]; d = [l for l in L if not l.startswith('#')]; rows = d[1:]; random.Random(1).shuffle(rows); open('Q.csv', 'w').writelines(c + d[:1] + rows)\"")
  set(_proj_any "$<TARGET_FILE:sphv_cli> project --particles Q.csv --kernel wendland-c2 --h 0.04 --laplacian brookshaw --velocity ${_proj_w} --boundary mirror --box 0,0,1,1 --solver petsc-gmres-gamg")
  add_test(NAME cli.project_2_ranks_any_particle_order
    COMMAND /bin/sh -c "cd '${_proj_work}' && rm -rf shuffled && mkdir shuffled && cd shuffled && $<TARGET_FILE:sphv_cli> layout --dx 0.02 --band 0.06 --kernel wendland-c2 --h 0.04 --jitter 0.1 --out P.csv && ${_proj_shuffle} && ${_proj_any} --out R1.csv && ${_proj_mpi} ${_proj_any} --out R2.csv --report S2.json && ${_proj_cmp} R1.csv R2.csv q 1e-8 && /usr/bin/python3 -c \"import json; p = json.load(open('S2.json'))['parallel']; assert p['assembly'] == 'distributed' and 0 < p['off_rank_fraction'] < 0.04, p\"")
  set_tests_properties(cli.project_2_ranks_any_particle_order PROPERTIES LABELS "unit;mpi" PROCESSORS 2
    ENVIRONMENT "${SPHV_MPI_TEST_ENVIRONMENT}")
endif()

# --solution (docs/formats.md §9): NumPy's least-squares q for the exported
# system is scored converged and within 1e-8 of the direct solution, as CSV
# and as Matrix Market; a perturbed q exits 3 and writes nothing, and its
# reported figures equal NumPy's for the same q.
add_test(NAME cli.project_solution_scores_a_users_q
  COMMAND /usr/bin/python3 "${CMAKE_CURRENT_LIST_DIR}/scripts/check_solution_score.py"
          $<TARGET_FILE:sphv_cli> "${_proj_work}/solution")
set_tests_properties(cli.project_solution_scores_a_users_q PROPERTIES LABELS unit ENVIRONMENT OMP_NUM_THREADS=1)

# sphv's own q, read back from R.csv's 'q' column, is its own solution: the
# same fields to round-off.
add_test(NAME cli.project_solution_own_q
  COMMAND /bin/sh -c "cd '${_proj_work}' && rm -rf own && mkdir own && cd own && ${_proj_layout} && $<TARGET_FILE:sphv_cli> project --particles P.csv --kernel poly6 --h 0.2 --velocity ${_proj_w} --solver spqr --out R0.csv && $<TARGET_FILE:sphv_cli> project --particles P.csv --kernel poly6 --h 0.2 --velocity ${_proj_w} --solver spqr --solution R0.csv --out R.csv --report S.json && /usr/bin/python3 -c \"import json, numpy as np; rd = lambda f: np.genfromtxt([l for l in open(f) if not l.startswith('#')], delimiter=',', names=True); a = rd('R0.csv'); b = rd('R.csv'); j = json.load(open('S.json')); assert j['converged'] and j['solution']['reference']['q_max_relative'] < 1e-14, j['solution']; [np.testing.assert_allclose(b[c], a[c], rtol=0, atol=1e-12 * max(1.0, abs(a[c]).max())) for c in a.dtype.names]\"")
set_tests_properties(cli.project_solution_own_q PROPERTIES LABELS unit)
