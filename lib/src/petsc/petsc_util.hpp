#pragma once
// The PETSc backend's plumbing (internal): error codes to exceptions, owning
// handles, the row distribution, and the seam between sphv's matrices and
// PETSc's (docs/method.md §8).
//
// Row distribution. Rank r owns rows [first, first + local) of every matrix
// and vector (PETSc's contiguous split, row_range(), which is
// parallel_row_block()). A matrix reaches PETSc as LocalRows: the CSR of the
// rank's own rows with global column indices, taken by local_rows() from
// what the solver was given: the whole matrix, or (Solver::compute_rows,
// the distributed assembly) the rank's rows alone. Vectors cross the seam
// whole (to_petsc / gather): the base class's checks need the whole q on
// every rank.
#include <petscksp.h>

// Built with AddressSanitizer (gcc's macro, clang's feature): its
// LeakSanitizer is told what sphv leaves to PETSc on purpose
// (petsc_session.cpp: start-up; abandon(): objects after a failed solve).
#if defined(__SANITIZE_ADDRESS__)
#define SPHV_LEAK_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SPHV_LEAK_SANITIZER 1
#endif
#endif

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "sphv/solvers.hpp"

namespace sphv::petsc {

/// A PETSc call failed: the message is PETSc's own.
struct Error : std::runtime_error {
  using std::runtime_error::runtime_error;
};
/// Throws Error with PETSc's message for the last failing call.
void check(PetscErrorCode code, const char* what);
#define SPHV_PETSC(call) ::sphv::petsc::check((call), #call)

/// PETSc initialised (by a ParallelSession, or now, lazily, for one process).
void ensure_initialized();

/// PETSc leaves the objects a failing KSPSolve or KSPSolveTranspose worked
/// on in an undefined state: after `-mg_levels_pc_type sor` under the AMG
/// solvers' transposed solve (SOR has no transpose for these matrices),
/// destroying the KSP crashed in VecDestroy. A failed solve therefore calls
/// objects_undefined(), and every handle that existed then lets go of its
/// object instead of destroying it: a deliberate leak (the matrix and the
/// hierarchy, once, after an error) rather than a crash. Under
/// LeakSanitizer the object is marked as ignored, with what it reaches.
void objects_undefined();
/// How many times objects_undefined() was called.
unsigned undefined_epoch();
/// Lets go of a PETSc object without destroying it (objects_undefined()).
void abandon(void* object);

/// Owning handles (PETSc objects are reference counted; destroy on scope exit).
template <class T, PetscErrorCode (*Destroy)(T*)>
class Handle {
 public:
  Handle() = default;
  ~Handle() { reset(); }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept : h_(o.h_), epoch_(o.epoch_) { o.h_ = nullptr; }
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      h_ = o.h_;
      epoch_ = o.epoch_;
      o.h_ = nullptr;
    }
    return *this;
  }
  void reset() {
    // After PetscFinalize the object is gone with PETSc (a solver that
    // outlived the ParallelSession): nothing to destroy.
    if (h_ && !PetscFinalizeCalled) {
      if (epoch_ == undefined_epoch()) Destroy(&h_);
      else abandon(h_);
    }
    h_ = nullptr;
  }
  T* out() {
    reset();
    epoch_ = undefined_epoch();
    return &h_;
  }
  T get() const { return h_; }
  operator T() const { return h_; }
  explicit operator bool() const { return h_ != nullptr; }

 private:
  T h_ = nullptr;
  unsigned epoch_ = 0;  ///< undefined_epoch() when the object was made
};
using OwnedMat = Handle<Mat, MatDestroy>;
using OwnedVec = Handle<Vec, VecDestroy>;
using OwnedKsp = Handle<KSP, KSPDestroy>;
using OwnedPc = Handle<PC, PCDestroy>;

struct RowRange {
  PetscInt first = 0, local = 0, global = 0;
  bool owns(PetscInt i) const { return i >= first && i < first + local; }
};
/// This rank's rows of an n-row object (PETSc's PETSC_DECIDE split).
RowRange row_range(PetscInt n);

/// The CSR of a rank's own rows: row_starts[0] = 0, global column indices.
struct LocalRows {
  RowRange range;
  std::vector<PetscInt> row_starts, columns;
  std::vector<PetscScalar> values;
};
/// Rows of A that this rank owns, each multiplied by row_scale[i] (empty:
/// 1); `pin` >= 0 replaces that row by the identity row (docs/method.md §8),
/// and with drop_pinned_column also removes column `pin` from every row (the
/// symmetric pinning of CG; valid because q_pin = 0). A's row 0 is global
/// row a_first: 0 for the whole matrix, range.first for the rank's rows.
LocalRows local_rows(const SparseMatrixR& A, const RowRange& range, const std::vector<double>& row_scale,
                     PetscInt pin, bool drop_pinned_column, Eigen::Index a_first);
/// -scale (row k of A)^T as a whole vector on every rank (the right-hand
/// side of the left null vector's solves); its owner sends it.
Eigen::VectorXd minus_row(const SparseMatrixR& A, Eigen::Index a_first, Eigen::Index k, double scale);
/// An AIJ matrix (SeqAIJ on one rank, MPIAIJ on several) from local rows.
OwnedMat make_matrix(const LocalRows& rows);

/// A PETSc vector laid out like the rows, filled from a whole vector.
OwnedVec to_petsc(const Eigen::VectorXd& v, const RowRange& range);
/// The whole vector on every rank (VecScatterCreateToAll).
Eigen::VectorXd gather(Vec v);

/// The KSPConvergedReason name without its prefix, e.g. "DIVERGED_PC_FAILED".
std::string reason_name(KSPConvergedReason r);

/// A user's options string (SolverOptions::petsc_options) in its own PETSc
/// options database. While an Active guard lives, that database is PETSc's
/// default (PetscOptionsPush), so KSPSetFromOptions and KSPSolve read it;
/// popped afterwards, options never leak from one solver to the next.
class OptionsDb {
 public:
  explicit OptionsDb(const std::string& text);  ///< throws Error when PETSc cannot parse it
  ~OptionsDb();
  OptionsDb(const OptionsDb&) = delete;
  OptionsDb& operator=(const OptionsDb&) = delete;
  /// The options nothing has read, "-name value" separated by spaces.
  std::string unused() const;

  class Active {
   public:
    explicit Active(const OptionsDb& db);
    ~Active();
    Active(const Active&) = delete;
    Active& operator=(const Active&) = delete;
  };

 private:
  PetscOptions opts_ = nullptr;
};

/// Bytes of a PETSc matrix's local storage (MatGetInfo).
double matrix_bytes(Mat m);

}  // namespace sphv::petsc
