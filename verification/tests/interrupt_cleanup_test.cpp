// Interrupting a run leaves no partial output (README "Safe with bad input"):
// sphv::AtomicFile registers its temporary file, and the SIGINT/SIGTERM
// handler of install_interrupt_cleanup() removes every registered one and
// exits with 128 + signal. The signal tests fork, so the handler's _exit ends
// only the child.
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

#include "sphv/atomic_file.hpp"

namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("sphv_interrupt_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path p = dir / name;
  fs::remove(p);
  return p;
}

TEST(AtomicFileRegistry, CommitRenamesAndUnregisters) {
  const auto before = sphv::registered_temporary_files();
  const fs::path out = scratch("commit.csv");
  fs::path tmp;
  {
    sphv::AtomicFile f(out);
    tmp = f.temporary_path();
    EXPECT_EQ(sphv::registered_temporary_files(), before + 1);
    EXPECT_TRUE(fs::exists(tmp));
    EXPECT_FALSE(fs::exists(out));
    f.stream() << "a,b\n1,2\n";
    f.commit();
    EXPECT_EQ(sphv::registered_temporary_files(), before);
  }
  EXPECT_TRUE(fs::exists(out));
  EXPECT_FALSE(fs::exists(tmp));
  EXPECT_EQ(sphv::registered_temporary_files(), before);
}

TEST(AtomicFileRegistry, AbandonedFileIsRemovedAndUnregistered) {
  const auto before = sphv::registered_temporary_files();
  const fs::path out = scratch("abandoned.csv");
  fs::path tmp;
  {
    sphv::AtomicFile f(out);
    tmp = f.temporary_path();
    f.stream() << "partial";
  }
  EXPECT_FALSE(fs::exists(tmp));
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(sphv::registered_temporary_files(), before);
}

TEST(AtomicFileRegistry, HandlerActionUnlinksEveryOpenTemporary) {
  const fs::path a = scratch("a.csv"), b = scratch("b.csv");
  sphv::AtomicFile fa(a), fb(b);
  fa.stream() << "x";
  fa.stream().flush();
  ASSERT_TRUE(fs::exists(fa.temporary_path()));
  ASSERT_TRUE(fs::exists(fb.temporary_path()));
  EXPECT_GE(sphv::remove_registered_temporary_files(), 2u);
  EXPECT_FALSE(fs::exists(fa.temporary_path()));
  EXPECT_FALSE(fs::exists(fb.temporary_path()));
}

TEST(AtomicFileRegistry, RefusesMoreOpenFilesThanItsCapacity) {
  std::vector<std::unique_ptr<sphv::AtomicFile>> open;
  const auto free_slots = sphv::kMaxOpenAtomicFiles - sphv::registered_temporary_files();
  for (std::size_t k = 0; k < free_slots; ++k)
    open.push_back(std::make_unique<sphv::AtomicFile>(scratch("cap" + std::to_string(k) + ".csv")));
  EXPECT_THROW(sphv::AtomicFile(scratch("one_too_many.csv")), std::runtime_error);
  open.clear();
  EXPECT_NO_THROW(sphv::AtomicFile(scratch("after.csv")));
}

// In a child: install the handler, open an output file, write half of it,
// then receive `sig`. Returns the child's wait status.
int interrupted_child(int sig, const fs::path& out, const fs::path& done_marker) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    sphv::install_interrupt_cleanup();
    sphv::AtomicFile f(out);
    f.stream() << "x,y\n1,2\n";
    f.stream().flush();
    // The marker proves the temporary existed when the signal came.
    if (fs::exists(f.temporary_path())) std::ofstream(done_marker) << "tmp existed\n";
    ::raise(sig);
    ::_exit(0);  // not reached: the handler exits
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

TEST(InterruptCleanup, SigintRemovesTheTemporaryFileAndExits130) {
  const fs::path out = scratch("sigint.csv"), marker = scratch("sigint.marker");
  const int status = interrupted_child(SIGINT, out, marker);
  ASSERT_TRUE(WIFEXITED(status)) << "child did not exit normally (status " << status << ")";
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_TRUE(fs::exists(marker));
  EXPECT_FALSE(fs::exists(out));
  for (const auto& e : fs::directory_iterator(out.parent_path()))
    EXPECT_EQ(e.path().string().find("sigint.csv.tmp-"), std::string::npos) << e.path();
}

TEST(InterruptCleanup, SigtermRemovesTheTemporaryFileAndExits143) {
  const fs::path out = scratch("sigterm.csv"), marker = scratch("sigterm.marker");
  const int status = interrupted_child(SIGTERM, out, marker);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 143);
  EXPECT_TRUE(fs::exists(marker));
  EXPECT_FALSE(fs::exists(out));
  for (const auto& e : fs::directory_iterator(out.parent_path()))
    EXPECT_EQ(e.path().string().find("sigterm.csv.tmp-"), std::string::npos) << e.path();
}

}  // namespace
