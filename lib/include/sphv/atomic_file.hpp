#pragma once
// Output files are written to a temporary file beside the target and renamed
// into place on commit(), so a failed or interrupted run never leaves a
// half-written result (README "Safe with bad input").
//
// Interruption. Every live AtomicFile registers its temporary path in a small
// fixed-capacity, lock-free registry. install_interrupt_cleanup() installs
// SIGINT/SIGTERM handlers that unlink every registered temporary file (unlink
// is async-signal-safe; the registry is read with lock-free atomics only) and
// then _exit(128 + signal), i.e. 130 for SIGINT. So a run stopped with Ctrl-C
// leaves neither its output nor a temporary file behind.
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <string>

namespace sphv {

/// How many AtomicFiles may be open at once (each holds one registry slot).
inline constexpr std::size_t kMaxOpenAtomicFiles = 64;
/// Longest temporary path (absolute, bytes) the registry can hold.
inline constexpr std::size_t kMaxAtomicFilePath = 4096;

class AtomicFile {
 public:
  /// Opens "<path>.tmp-<pid>" for writing; throws std::runtime_error naming
  /// the path if it cannot be created (e.g. the directory does not exist), or
  /// if more than kMaxOpenAtomicFiles are open.
  explicit AtomicFile(std::filesystem::path path);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  /// Removes the temporary file unless commit() succeeded.
  ~AtomicFile();

  std::ostream& stream() { return out_; }
  /// Flushes, closes and renames the temporary file onto the target path.
  void commit();
  /// The temporary file's path (for tests).
  const std::filesystem::path& temporary_path() const { return tmp_; }

 private:
  std::filesystem::path path_, tmp_;
  std::ofstream out_;
  int slot_ = -1;  ///< registry slot of tmp_
  bool committed_ = false;
};

/// Writes `text` to `path` atomically.
void write_file_atomically(const std::filesystem::path& path, const std::string& text);

/// Installs the SIGINT and SIGTERM handlers described above (idempotent).
/// Call once from main() before any work starts. `message` (kept, not
/// copied; may be null) is written to stderr when a signal arrives.
void install_interrupt_cleanup(const char* message = nullptr);

/// The number of temporary files currently registered (for tests).
std::size_t registered_temporary_files();

/// What the handler does, callable without a signal (for tests): unlinks every
/// registered temporary file; returns how many unlink() calls succeeded.
std::size_t remove_registered_temporary_files() noexcept;

}  // namespace sphv
