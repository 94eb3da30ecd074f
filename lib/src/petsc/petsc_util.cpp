// The PETSc backend's plumbing (petsc_util.hpp).
#include "petsc_util.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <string_view>

#include "../solver_impl.hpp"
#include "sphv/parallel.hpp"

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
                     PetscInt pin, bool drop_pinned_column, Eigen::Index a_first) {
  if (a_first > range.first || a_first + A.rows() < range.first + range.local)
    throw Error("local_rows: the matrix holds rows [" + std::to_string(a_first) + ", " +
                std::to_string(a_first + A.rows()) + "), not this rank's [" + std::to_string(range.first) +
                ", " + std::to_string(range.first + range.local) + ")");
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
      for (SparseMatrixR::InnerIterator it(A, i - a_first); it; ++it) {
        if (drop_pinned_column && it.col() == pin) continue;
        L.columns.push_back(static_cast<PetscInt>(it.col()));
        L.values.push_back(s * it.value());
      }
    }
    L.row_starts.push_back(static_cast<PetscInt>(L.columns.size()));
  }
  return L;
}

Eigen::VectorXd minus_row(const SparseMatrixR& A, Eigen::Index a_first, Eigen::Index k, double scale) {
  Eigen::VectorXd g = Eigen::VectorXd::Zero(A.cols());
  if (k >= a_first && k < a_first + A.rows())
    for (SparseMatrixR::InnerIterator it(A, k - a_first); it; ++it) g[it.col()] = -scale * it.value();
  // Held by one rank when A is distributed, by all when it is whole.
  if (A.rows() != A.cols()) sum_over_ranks(g);
  return g;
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

namespace sphv {

double detail::distributed_relative_asymmetry(const SparseMatrixR& rows, Eigen::Index first_row) {
  using namespace petsc;
  ensure_initialized();
  const RowRange range = row_range(static_cast<PetscInt>(rows.cols()));
  OwnedMat M = make_matrix(local_rows(rows, range, {}, -1, false, first_row));
  OwnedMat T;
  SPHV_PETSC(MatTranspose(M, MAT_INITIAL_MATRIX, T.out()));
  SPHV_PETSC(MatAXPY(T, -1.0, M, DIFFERENT_NONZERO_PATTERN));  // T = A^T - A
  double scale = 0.0, asym = 0.0;
  for (Eigen::Index e = 0; e < rows.nonZeros(); ++e) scale = std::max(scale, std::abs(rows.valuePtr()[e]));
  for (PetscInt i = range.first; i < range.first + range.local; ++i) {
    PetscInt n = 0;
    const PetscScalar* v = nullptr;
    SPHV_PETSC(MatGetRow(T, i, &n, nullptr, &v));
    for (PetscInt e = 0; e < n; ++e) asym = std::max(asym, std::abs(v[e]));
    SPHV_PETSC(MatRestoreRow(T, i, &n, nullptr, &v));
  }
  scale = max_over_ranks(scale);
  asym = max_over_ranks(asym);
  return scale > 0.0 ? asym / scale : 0.0;
}

}  // namespace sphv
