#pragma once
// Output files are written to a temporary file beside the target and renamed
// into place on commit(), so a failed or interrupted run never leaves a
// half-written result (README "Safe with bad input").
#include <filesystem>
#include <fstream>
#include <string>

namespace sphv {

class AtomicFile {
 public:
  /// Opens "<path>.tmp-<pid>" for writing; throws std::runtime_error naming
  /// the path if it cannot be created (e.g. the directory does not exist).
  explicit AtomicFile(std::filesystem::path path);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  /// Removes the temporary file unless commit() succeeded.
  ~AtomicFile();

  std::ostream& stream() { return out_; }
  /// Flushes, closes and renames the temporary file onto the target path.
  void commit();

 private:
  std::filesystem::path path_, tmp_;
  std::ofstream out_;
  bool committed_ = false;
};

/// Writes `text` to `path` atomically.
void write_file_atomically(const std::filesystem::path& path, const std::string& text);

}  // namespace sphv
