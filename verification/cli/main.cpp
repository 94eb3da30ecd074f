// sphv — the command line of the SPH verification suite.
//
//   sphv eval    --particles P.csv --kernel poly6 --h 0.2 --field "x*x+y*y" --out R.csv
//   sphv project --particles P.csv --kernel poly6 --h 0.2 --velocity "..." --out R.csv
//   sphv verify  [--study quick|default|full|FILE] [--out DIR] [--check]
//   sphv list    kernels|formulas|solvers
//
// Each subcommand lives in its own cmd_*.cpp and registers itself
// (command.hpp). `sphv --help` and `sphv CMD --help` explain every option.
#include <algorithm>
#include <csignal>
#include <cstdio>
#include <iostream>

#include "cli/command.hpp"
#include "harness/build_info.hpp"
#include "sphv/atomic_file.hpp"
#include "sphv/parallel.hpp"

namespace sphv::cli {

std::vector<Registered>& registry() {
  static std::vector<Registered> r;
  return r;
}

Registration::Registration(std::string name, Setup setup) {
  registry().push_back({std::move(name), std::move(setup)});
}

}  // namespace sphv::cli

namespace {

/// Silences std::cout and std::cerr on ranks other than 0 while it lives.
class QuietRank {
 public:
  QuietRank() {
    if (sphv::parallel_rank() == 0) return;
    out_ = std::cout.rdbuf(&discard_);
    err_ = std::cerr.rdbuf(&discard_);
  }
  ~QuietRank() {
    if (out_) std::cout.rdbuf(out_);
    if (err_) std::cerr.rdbuf(err_);
  }
  QuietRank(const QuietRank&) = delete;
  QuietRank& operator=(const QuietRank&) = delete;

 private:
  struct Discard : std::streambuf {
    int overflow(int c) override { return c; }
  } discard_;
  std::streambuf* out_ = nullptr;
  std::streambuf* err_ = nullptr;
};

}  // namespace

int main(int argc, char** argv) {
  using namespace sphv::cli;
  // MPI and PETSc, once, for the whole run (`mpirun -n R sphv project ...`);
  // finalised when main returns. Every rank runs the same command; only
  // rank 0 prints (and `project` writes files on rank 0 only).
  const sphv::ParallelSession parallel(argc, argv);
  const QuietRank quiet;
  // Ctrl-C / SIGTERM: remove temporary output files, exit 130 (143); no half-written output.
  sphv::install_interrupt_cleanup("sphv: interrupted; unfinished output files removed\n");
  CLI::App app{
      "sphv: a verification suite for Smoothed Particle Hydrodynamics operators, the\n"
      "pure-SPH Helmholtz-Hodge projection and its solvers (Lin 2005; docs/method.md).\n\n"
      "Exit status: 0 success, 1 error (bad input, impossible parameter, I/O),\n"
      "2 command-line usage, 3 solver did not converge, 4 verification check failed,\n"
      "130 interrupted (SIGINT), 143 terminated (SIGTERM).",
      "sphv"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("sphv ") + SPHV_VERSION + " (" + sphv::harness::build_info().commit + ")");
  auto& reg = registry();
  std::sort(reg.begin(), reg.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  for (const auto& r : reg) r.setup(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitUsage;
  } catch (const UsageError& e) {
    std::cerr << "sphv: error: " << e.what() << "\n";
    return kExitUsage;
  } catch (const StatusError& e) {
    std::cerr << "sphv: error: " << e.what() << "\n";
    return e.status;
  } catch (const std::exception& e) {
    std::cerr << "sphv: error: " << e.what() << "\n";
    return kExitError;
  }
  return kExitOk;
}
