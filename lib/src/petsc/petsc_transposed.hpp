#pragma once
// An operator and a preconditioner applied transposed, as PETSc shells
// (internal). They let a Krylov method solve op^T x = b with KSPSolve, for
// the left null vector (petsc_amg.cpp, docs/method.md §8.4).
//
// Why not KSPSolveTranspose: FGMRES has no transposed variant (its cycle
// calls MatMult itself), and GMRES with right preconditioning rebuilds its
// iterate by applying the preconditioner once more at every convergence
// test (KSPBuildSolution unwinds it), which sphv's backward-error test needs
// at every iteration: that doubled the AMG cycles of the transposed solve.
// FGMRES keeps the preconditioned directions, so its iterate costs one
// linear combination; with a fixed preconditioner it is right-preconditioned
// GMRES, iterate for iterate.
#include "petsc_util.hpp"

namespace sphv::petsc {

/// op^T as a MATSHELL with op's layout transposed: MatMult applies
/// MatMultTranspose(op), and MatMultTranspose MatMult(op). op is not owned
/// and must outlive the shell.
OwnedMat transposed_operator(Mat op);

/// pc applied transposed as a PCSHELL: PCApply is PCApplyTranspose(pc), and
/// the reverse. pc must be set up, is not owned and must outlive the shell;
/// the shell has no set-up of its own, so giving it operators rebuilds
/// nothing.
OwnedPc transposed_preconditioner(PC pc);

}  // namespace sphv::petsc
