// op^T and M^-T as PETSc shells (petsc_transposed.hpp).
#include "petsc_transposed.hpp"

namespace sphv::petsc {
namespace {

PetscErrorCode mult_by_transpose(Mat shell, Vec x, Vec y) {
  Mat op = nullptr;
  PetscCall(MatShellGetContext(shell, &op));
  PetscCall(MatMultTranspose(op, x, y));
  return 0;
}

PetscErrorCode mult_by_original(Mat shell, Vec x, Vec y) {
  Mat op = nullptr;
  PetscCall(MatShellGetContext(shell, &op));
  PetscCall(MatMult(op, x, y));
  return 0;
}

PetscErrorCode apply_transpose(PC shell, Vec x, Vec y) {
  void* inner = nullptr;
  PetscCall(PCShellGetContext(shell, &inner));
  PetscCall(PCApplyTranspose(static_cast<PC>(inner), x, y));
  return 0;
}

PetscErrorCode apply_original(PC shell, Vec x, Vec y) {
  void* inner = nullptr;
  PetscCall(PCShellGetContext(shell, &inner));
  PetscCall(PCApply(static_cast<PC>(inner), x, y));
  return 0;
}

}  // namespace

OwnedMat transposed_operator(Mat op) {
  PetscInt m = 0, n = 0, M = 0, N = 0;
  SPHV_PETSC(MatGetLocalSize(op, &m, &n));
  SPHV_PETSC(MatGetSize(op, &M, &N));
  MPI_Comm comm = MPI_COMM_NULL;
  SPHV_PETSC(PetscObjectGetComm(reinterpret_cast<PetscObject>(op), &comm));
  OwnedMat shell;
  SPHV_PETSC(MatCreateShell(comm, n, m, N, M, op, shell.out()));
  SPHV_PETSC(MatShellSetOperation(shell, MATOP_MULT, reinterpret_cast<void (*)(void)>(mult_by_transpose)));
  SPHV_PETSC(
      MatShellSetOperation(shell, MATOP_MULT_TRANSPOSE, reinterpret_cast<void (*)(void)>(mult_by_original)));
  return shell;
}

OwnedPc transposed_preconditioner(PC pc) {
  MPI_Comm comm = MPI_COMM_NULL;
  SPHV_PETSC(PetscObjectGetComm(reinterpret_cast<PetscObject>(pc), &comm));
  OwnedPc shell;
  SPHV_PETSC(PCCreate(comm, shell.out()));
  SPHV_PETSC(PCSetType(shell, PCSHELL));
  SPHV_PETSC(PCShellSetContext(shell, pc));
  SPHV_PETSC(PCShellSetApply(shell, apply_transpose));
  SPHV_PETSC(PCShellSetApplyTranspose(shell, apply_original));
  SPHV_PETSC(PCShellSetName(shell, "transposed preconditioner"));
  return shell;
}

}  // namespace sphv::petsc
