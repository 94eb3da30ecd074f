// MPI and PETSc start-up and shut-down (parallel.hpp), and PETSc's errors
// turned into exceptions that carry PETSc's own message.
//
// MPI starts at the session only when the process was launched by an MPI
// launcher (mpirun sets OMPI_COMM_WORLD_SIZE, PMI_SIZE or PMIX_RANK):
// MPI's singleton start-up costs seconds (3 s on a loaded VM, against 0.3 s
// for the whole of `sphv --version`), which a serial run that never touches
// a PETSc solver must not pay. Otherwise PETSc (and with it MPI) starts on
// the first use of a PETSc solver and ends with the session, or at exit.
//
// MPI gets the command line; PETSc does not (PetscInitializeNoArguments):
// sphv's options (--tol, --solver...) are not PETSc's, and PETSc options
// reach a solver only through SolverOptions::petsc_options. PETSc's signal
// handlers are switched off (-no_signal_handler): sphv's own SIGINT/SIGTERM
// handlers remove unfinished output files (atomic_file.hpp).
//
// Under LeakSanitizer (the asan and fuzz presets), what MPI and PETSc
// allocate while they start and stop is ignored (ThirdPartyStartup): OpenMPI,
// PMIx and PETSc keep start-up state they never free, which LeakSanitizer
// reports at every exit; sphv's own leaks, and PETSc objects sphv forgets to
// destroy, are allocated later and stay reported. (The allocations of
// OpenMPI's progress threads under mpirun are suppressed by name instead:
// verification/fuzz/lsan.supp, event_base_loop.)
#include <mpi.h>

#include <algorithm>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "petsc_util.hpp"
#include "sphv/parallel.hpp"

#ifdef SPHV_LEAK_SANITIZER
#include <sanitizer/lsan_interface.h>
#endif

namespace sphv {

namespace {

/// While alive, LeakSanitizer ignores this thread's allocations (see the
/// file comment); nothing without the sanitizer.
struct ThirdPartyStartup {
#ifdef SPHV_LEAK_SANITIZER
  ThirdPartyStartup() { __lsan_disable(); }
  ~ThirdPartyStartup() { __lsan_enable(); }
#else
  ThirdPartyStartup() = default;
#endif
  ThirdPartyStartup(const ThirdPartyStartup&) = delete;
  ThirdPartyStartup& operator=(const ThirdPartyStartup&) = delete;
};

/// The first (innermost) message of the failing PETSc call, for check().
thread_local std::string g_last_error;
bool g_we_initialized_mpi = false;
bool g_session = false;  ///< a ParallelSession is alive: it finalises, not atexit

bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(v) != nullptr) return true;
  return false;
}

PetscErrorCode capture_error(MPI_Comm, int line, const char* func, const char* file, PetscErrorCode n,
                             PetscErrorType p, const char* mess, void*) {
  if (p == PETSC_ERROR_INITIAL) {
    g_last_error = std::string(mess ? mess : "") + " (" + (func ? func : "?") + " in " +
                   (file ? file : "?") + ":" + std::to_string(line) + ")";
  }
  return n;
}

void start_petsc() {
  [[maybe_unused]] ThirdPartyStartup third_party;
  // Before PetscInitialize: options set now are read by it.
  PetscOptionsSetValue(nullptr, "-no_signal_handler", nullptr);
  petsc::check(PetscInitializeNoArguments(), "PetscInitializeNoArguments");
  petsc::check(PetscPushErrorHandler(capture_error, nullptr), "PetscPushErrorHandler");
}

void finish_lazily() {
  [[maybe_unused]] ThirdPartyStartup third_party;
  if (PetscInitializeCalled && !PetscFinalizeCalled) PetscFinalize();
}

}  // namespace

ParallelSession::ParallelSession(int& argc, char**& argv) {
  g_session = true;
  if (!launched_by_mpi()) return;  // serial: PETSc starts when a solver needs it
  int mpi_up = 0;
  MPI_Initialized(&mpi_up);
  if (!mpi_up) {
    [[maybe_unused]] ThirdPartyStartup third_party;
    MPI_Init(&argc, &argv);
    g_we_initialized_mpi = true;
  }
  if (!PetscInitializeCalled) start_petsc();
}

ParallelSession::~ParallelSession() {
  [[maybe_unused]] ThirdPartyStartup third_party;
  if (PetscInitializeCalled && !PetscFinalizeCalled) PetscFinalize();
  int up = 0, finalized = 0;
  MPI_Initialized(&up);
  if (up) MPI_Finalized(&finalized);
  if (g_we_initialized_mpi && !finalized) MPI_Finalize();
  g_session = false;
}

namespace {

/// The communicator sphv's ranks share (PETSc's once PETSc is up); false
/// when MPI is not running (one process, or after MPI_Finalize).
bool world_comm(MPI_Comm* comm) {
  int up = 0, down = 0;
  MPI_Initialized(&up);
  MPI_Finalized(&down);
  if (!up || down) return false;
  *comm = PetscInitializeCalled ? PETSC_COMM_WORLD : MPI_COMM_WORLD;
  return true;
}

}  // namespace

int parallel_rank() {
  MPI_Comm comm = MPI_COMM_NULL;
  if (!world_comm(&comm)) return 0;
  int r = 0;
  MPI_Comm_rank(comm, &r);
  return r;
}

int parallel_size() {
  MPI_Comm comm = MPI_COMM_NULL;
  if (!world_comm(&comm)) return 1;
  int s = 1;
  MPI_Comm_size(comm, &s);
  return s;
}

std::vector<std::string> gather_to_rank0(const std::string& text) {
  MPI_Comm comm = MPI_COMM_NULL;
  if (!world_comm(&comm)) return {text};
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  // Sizes first (texts over 2 GB are refused: MPI counts are int).
  if (text.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw std::length_error("gather_to_rank0: a rank's text exceeds 2 GB");
  const int mine = static_cast<int>(text.size());
  std::vector<int> sizes(rank == 0 ? static_cast<std::size_t>(size) : 0u);
  MPI_Gather(&mine, 1, MPI_INT, sizes.data(), 1, MPI_INT, 0, comm);
  std::vector<int> offsets(sizes.size(), 0);
  long total = 0;
  for (std::size_t r = 0; r < sizes.size(); ++r) {
    offsets[r] = static_cast<int>(total);
    total += sizes[r];
    if (total > std::numeric_limits<int>::max())
      throw std::length_error("gather_to_rank0: the ranks' texts exceed 2 GB together");
  }
  std::string all(rank == 0 ? static_cast<std::size_t>(total) : 0u, '\0');
  MPI_Gatherv(text.data(), mine, MPI_CHAR, all.data(), sizes.data(), offsets.data(), MPI_CHAR, 0, comm);
  std::vector<std::string> out;
  for (std::size_t r = 0; r < sizes.size(); ++r)
    out.push_back(all.substr(static_cast<std::size_t>(offsets[r]), static_cast<std::size_t>(sizes[r])));
  return out;
}

namespace {

/// The communicator of the collectives below; false when there is one rank
/// (nothing to communicate).
bool collective_comm(MPI_Comm* comm) {
  if (!world_comm(comm)) return false;
  int size = 1;
  MPI_Comm_size(*comm, &size);
  return size > 1;
}

int mpi_count(std::size_t n, const char* what) {
  if (n > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw std::length_error(std::string(what) + ": more than 2^31 entries on one rank (MPI counts are int)");
  return static_cast<int>(n);
}

template <class T>
std::vector<T> allgather_any(std::span<const T> mine, MPI_Datatype type) {
  MPI_Comm comm = MPI_COMM_NULL;
  if (!collective_comm(&comm)) return {mine.begin(), mine.end()};
  int size = 1;
  MPI_Comm_size(comm, &size);
  const int n = mpi_count(mine.size(), "allgather");
  std::vector<int> counts(static_cast<std::size_t>(size)), offsets(static_cast<std::size_t>(size), 0);
  MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, comm);
  std::size_t total = 0;
  for (std::size_t r = 0; r < counts.size(); ++r) {
    offsets[r] = mpi_count(total, "allgather");
    total += static_cast<std::size_t>(counts[r]);
  }
  std::vector<T> all(total);
  MPI_Allgatherv(mine.data(), n, type, all.data(), counts.data(), offsets.data(), type, comm);
  return all;
}

}  // namespace

RowBlock parallel_row_block(std::size_t n) {
  const auto rank = static_cast<std::size_t>(parallel_rank());
  const auto size = static_cast<std::size_t>(parallel_size());
  RowBlock b;
  b.global = n;
  b.count = n / size + (rank < n % size ? 1 : 0);
  b.first = rank * (n / size) + std::min(rank, n % size);
  return b;
}

std::vector<double> allgather(std::span<const double> mine) { return allgather_any(mine, MPI_DOUBLE); }
std::vector<int> allgather(std::span<const int> mine) { return allgather_any(mine, MPI_INT); }

void sum_over_ranks(std::span<double> values) {
  MPI_Comm comm = MPI_COMM_NULL;
  if (!collective_comm(&comm)) return;
  // A reduction to rank 0 and a broadcast, not MPI_Allreduce: the standard
  // does not promise that every rank of an allreduce gets the same bits, and
  // the solvers' verdicts must be the same on every rank.
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  const int n = mpi_count(values.size(), "sum_over_ranks");
  std::vector<double> total(rank == 0 ? values.size() : 0u);
  MPI_Reduce(values.data(), total.data(), n, MPI_DOUBLE, MPI_SUM, 0, comm);
  if (rank == 0) std::copy(total.begin(), total.end(), values.begin());
  MPI_Bcast(values.data(), n, MPI_DOUBLE, 0, comm);
}

double max_over_ranks(double x) {
  MPI_Comm comm = MPI_COMM_NULL;
  if (!collective_comm(&comm)) return x;
  double m = x;
  MPI_Allreduce(&x, &m, 1, MPI_DOUBLE, MPI_MAX, comm);  // a maximum is exact on every rank
  return m;
}

struct SharedCounter::Impl {
  bool mpi = false;
  MPI_Comm comm = MPI_COMM_NULL;
  MPI_Win win = MPI_WIN_NULL;
  long* base = nullptr;  ///< rank 0: the count; elsewhere an empty window
  long serial = 0;       ///< without MPI
};

SharedCounter::SharedCounter() : impl_(std::make_unique<Impl>()) {
  if (!world_comm(&impl_->comm)) return;
  impl_->mpi = true;
  int rank = 0;
  MPI_Comm_rank(impl_->comm, &rank);
  const MPI_Aint bytes = rank == 0 ? static_cast<MPI_Aint>(sizeof(long)) : 0;
  if (MPI_Win_allocate(bytes, sizeof(long), MPI_INFO_NULL, impl_->comm, &impl_->base, &impl_->win) !=
      MPI_SUCCESS)
    throw std::runtime_error("SharedCounter: MPI_Win_allocate failed");
  if (rank == 0) {  // a local store into a window belongs in an access epoch
    MPI_Win_lock(MPI_LOCK_EXCLUSIVE, 0, 0, impl_->win);
    *impl_->base = 0;
    MPI_Win_unlock(0, impl_->win);
  }
  MPI_Barrier(impl_->comm);  // the zero is in place before any rank asks
}

SharedCounter::~SharedCounter() {
  if (impl_->mpi) MPI_Win_free(&impl_->win);
}

long SharedCounter::next() {
  if (!impl_->mpi) return impl_->serial++;
  const long one = 1;
  long got = 0;
  MPI_Win_lock(MPI_LOCK_SHARED, 0, 0, impl_->win);
  MPI_Fetch_and_op(&one, &got, MPI_LONG, 0, 0, MPI_SUM, impl_->win);
  MPI_Win_unlock(0, impl_->win);
  return got;
}

bool petsc_available() { return true; }

std::string petsc_options_error(const std::string& options) {
  petsc::ensure_initialized();
  try {
    const petsc::OptionsDb parsed(options);
  } catch (const petsc::Error& e) {
    return e.what();
  }
  return {};
}

namespace petsc {

void check(PetscErrorCode code, const char* what) {
  if (code == 0) return;
  const char* text = nullptr;
  PetscErrorMessage(code, &text, nullptr);
  std::string msg = "PETSc error " + std::to_string(static_cast<int>(code)) + " in " + what;
  if (text) msg += std::string(": ") + text;
  if (!g_last_error.empty()) msg += ": " + g_last_error;
  g_last_error.clear();
  throw Error(msg);
}

void ensure_initialized() {
  if (PetscInitializeCalled && !PetscFinalizeCalled) return;
  if (PetscFinalizeCalled) throw Error("PETSc was already finalised (the ParallelSession ended)");
  // Not started by the session: one process, PETSc starts MPI itself; the
  // session finalises it, or, without a session, an exit handler does.
  start_petsc();
  if (!g_session) std::atexit(finish_lazily);
}

}  // namespace petsc
}  // namespace sphv
