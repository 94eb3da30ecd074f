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
#include "sphv/atomic_file.hpp"

namespace sphv::cli {

std::vector<Registered>& registry() {
  static std::vector<Registered> r;
  return r;
}

Registration::Registration(std::string name, Setup setup) {
  registry().push_back({std::move(name), std::move(setup)});
}

}  // namespace sphv::cli

int main(int argc, char** argv) {
  using namespace sphv::cli;
  // Ctrl-C / SIGTERM: remove temporary output files, exit 130 (143); no half-written output.
  sphv::install_interrupt_cleanup("sphv: interrupted; unfinished output files removed\n");
  CLI::App app{
      "sphv: a verification suite for Smoothed Particle Hydrodynamics operators, the\n"
      "pure-SPH Helmholtz-Hodge projection and its solvers (Lin 2005; method.md).\n\n"
      "Exit status: 0 success, 1 error (bad input, impossible parameter, I/O),\n"
      "2 command-line usage, 3 solver did not converge, 4 verification check failed,\n"
      "130 interrupted.",
      "sphv"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("sphv ") + SPHV_VERSION + " (" + SPHV_GIT_COMMIT + ")");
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
