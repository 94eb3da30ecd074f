// AtomicFile: output appears whole on commit() or not at all.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

#include "sphv/atomic_file.hpp"

namespace sphv {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("sphv_atomic_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path p = dir / name;
  fs::remove(p);
  return p;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Temporary files ("<name>.tmp-<pid>") left in the directory.
std::size_t temporaries_in(const fs::path& dir) {
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.path().filename().string().find(".tmp-") != std::string::npos;
  return n;
}

TEST(AtomicFile, CommitWritesTheWholeFile) {
  const auto p = scratch("a.csv");
  {
    AtomicFile f(p);
    f.stream() << "x,y\n1,2\n";
    EXPECT_FALSE(fs::exists(p));  // nothing visible before commit
    f.commit();
  }
  EXPECT_EQ(slurp(p), "x,y\n1,2\n");
  EXPECT_EQ(temporaries_in(p.parent_path()), 0u);
}

TEST(AtomicFile, NoCommitLeavesNoFileAndKeepsTheOldOne) {
  const auto p = scratch("b.csv");
  {
    AtomicFile f(p);
    f.stream() << "partial";
  }  // e.g. an exception before commit()
  EXPECT_FALSE(fs::exists(p));
  write_file_atomically(p, "old\n");
  {
    AtomicFile f(p);
    f.stream() << "new but abandoned";
  }
  EXPECT_EQ(slurp(p), "old\n");
  EXPECT_EQ(temporaries_in(p.parent_path()), 0u);
}

TEST(AtomicFile, CommitReplacesAnExistingFile) {
  const auto p = scratch("c.csv");
  write_file_atomically(p, "old\n");
  write_file_atomically(p, "new\n");
  EXPECT_EQ(slurp(p), "new\n");
}

TEST(AtomicFile, MissingDirectoryThrowsNamingThePath) {
  const fs::path p = scratch("x") .parent_path() / "no_such_dir" / "r.csv";
  try {
    AtomicFile f(p);
    FAIL() << "opened a file in a missing directory";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
  }
  EXPECT_THROW(write_file_atomically(p, "x"), std::runtime_error);
}

TEST(AtomicFile, NumbersKeepFullPrecision) {
  const auto p = scratch("d.csv");
  AtomicFile f(p);
  f.stream() << 0.1 + 0.2;
  f.commit();
  EXPECT_EQ(std::stod(slurp(p)), 0.1 + 0.2);
}

}  // namespace
}  // namespace sphv
