// The PETSc backend's plumbing (petsc_util.hpp).
#include "petsc_util.hpp"

#include <algorithm>
#include <atomic>
#include <string_view>

#ifdef SPHV_LEAK_SANITIZER
#include <sanitizer/lsan_interface.h>
#endif

namespace sphv::petsc {

namespace {
std::atomic<unsigned> g_undefined_epoch{0};
}  // namespace

void objects_undefined() { ++g_undefined_epoch; }
unsigned undefined_epoch() { return g_undefined_epoch.load(); }

void abandon([[maybe_unused]] void* object) {
#ifdef SPHV_LEAK_SANITIZER
  __lsan_ignore_object(object);
#endif
}

RowRange row_range(PetscInt n) {
  PetscMPIInt rank = 0, size = 1;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  // PetscSplitOwnership's rule: the first n % size ranks get one row more.
  const PetscInt base = n / size, extra = n % size;
  RowRange r;
  r.global = n;
  r.local = base + (rank < extra ? 1 : 0);
  r.first = rank * base + std::min<PetscInt>(rank, extra);
  return r;
}

LocalRows local_rows(const SparseMatrixR& A, const RowRange& range, const std::vector<double>& row_scale,
                     PetscInt pin, bool drop_pinned_column) {
  LocalRows L;
  L.range = range;
  L.row_starts.reserve(static_cast<std::size_t>(range.local) + 1);
  L.row_starts.push_back(0);
  for (PetscInt i = range.first; i < range.first + range.local; ++i) {
    if (i == pin) {
      L.columns.push_back(i);
      L.values.push_back(1.0);
    } else {
      const double s = row_scale.empty() ? 1.0 : row_scale[static_cast<std::size_t>(i)];
      for (SparseMatrixR::InnerIterator it(A, i); it; ++it) {
        if (drop_pinned_column && it.col() == pin) continue;
        L.columns.push_back(static_cast<PetscInt>(it.col()));
        L.values.push_back(s * it.value());
      }
    }
    L.row_starts.push_back(static_cast<PetscInt>(L.columns.size()));
  }
  return L;
}

OwnedMat make_matrix(const LocalRows& rows) {
  OwnedMat M;
  SPHV_PETSC(MatCreate(PETSC_COMM_WORLD, M.out()));
  SPHV_PETSC(MatSetSizes(M, rows.range.local, rows.range.local, rows.range.global, rows.range.global));
  SPHV_PETSC(MatSetType(M, MATAIJ));
  // Both preallocations are called; PETSc uses the one of the actual type
  // (SeqAIJ on one rank, MPIAIJ on several). They copy and assemble.
  SPHV_PETSC(MatSeqAIJSetPreallocationCSR(M, rows.row_starts.data(), rows.columns.data(), rows.values.data()));
  SPHV_PETSC(MatMPIAIJSetPreallocationCSR(M, rows.row_starts.data(), rows.columns.data(), rows.values.data()));
  return M;
}

OwnedVec to_petsc(const Eigen::VectorXd& v, const RowRange& range) {
  OwnedVec x;
  SPHV_PETSC(VecCreateMPI(PETSC_COMM_WORLD, range.local, range.global, x.out()));
  PetscScalar* a = nullptr;
  SPHV_PETSC(VecGetArray(x, &a));
  for (PetscInt i = 0; i < range.local; ++i) a[i] = v[range.first + i];
  SPHV_PETSC(VecRestoreArray(x, &a));
  return x;
}

Eigen::VectorXd gather(Vec v) {
  VecScatter scatter = nullptr;
  Vec all = nullptr;
  SPHV_PETSC(VecScatterCreateToAll(v, &scatter, &all));
  SPHV_PETSC(VecScatterBegin(scatter, v, all, INSERT_VALUES, SCATTER_FORWARD));
  SPHV_PETSC(VecScatterEnd(scatter, v, all, INSERT_VALUES, SCATTER_FORWARD));
  PetscInt n = 0;
  SPHV_PETSC(VecGetSize(all, &n));
  const PetscScalar* a = nullptr;
  SPHV_PETSC(VecGetArrayRead(all, &a));
  Eigen::VectorXd out = Eigen::Map<const Eigen::VectorXd>(a, n);
  SPHV_PETSC(VecRestoreArrayRead(all, &a));
  VecScatterDestroy(&scatter);
  VecDestroy(&all);
  return out;
}

std::string reason_name(KSPConvergedReason r) {
  // KSPConvergedReasons is indexed by the (possibly negative) reason and
  // spelled "KSP_DIVERGED_..."; its range is the enum's.
  if (r < KSP_DIVERGED_PC_FAILED || r > KSP_CONVERGED_ATOL_NORMAL)
    return "reason " + std::to_string(static_cast<int>(r));
  std::string_view s = KSPConvergedReasons[r];
  if (s.starts_with("KSP_")) s.remove_prefix(4);
  return std::string(s);
}

OptionsDb::OptionsDb(const std::string& text) {
  SPHV_PETSC(PetscOptionsCreate(&opts_));
  if (!text.empty()) {
    const PetscErrorCode e = PetscOptionsInsertString(opts_, text.c_str());
    if (e) {
      PetscOptionsDestroy(&opts_);
      check(e, ("PetscOptionsInsertString(\"" + text + "\")").c_str());
    }
  }
}

OptionsDb::~OptionsDb() {
  if (opts_) PetscOptionsDestroy(&opts_);
}

std::string OptionsDb::unused() const {
  PetscInt n = 0;
  char** names = nullptr;
  char** values = nullptr;
  SPHV_PETSC(PetscOptionsLeftGet(opts_, &n, &names, &values));
  std::string out;
  for (PetscInt i = 0; i < n; ++i) {
    if (!out.empty()) out += ' ';
    out += '-';
    out += names[i];
    if (values[i]) {
      out += ' ';
      out += values[i];
    }
  }
  PetscOptionsLeftRestore(opts_, &n, &names, &values);
  return out;
}

OptionsDb::Active::Active(const OptionsDb& db) { SPHV_PETSC(PetscOptionsPush(db.opts_)); }
OptionsDb::Active::~Active() { PetscOptionsPop(); }

double matrix_bytes(Mat m) {
  MatInfo info{};
  if (MatGetInfo(m, MAT_LOCAL, &info) != 0) return 0.0;
  return info.memory;
}

}  // namespace sphv::petsc
