#pragma once
// Subcommands register themselves: each cmd_*.cpp defines one
//   static const sphv::cli::Registration reg{"name", setup};
// where setup adds the subcommand (options, help, callback) to the app.
// Errors are reported by throwing: UsageError (exit 2), any other
// std::exception (exit 1); see main.cpp for the exit-status table.
#include <CLI/CLI.hpp>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace sphv::cli {

/// Exit statuses of the `sphv` command (README "Command line").
enum ExitStatus : int {
  kExitOk = 0,
  kExitError = 1,          ///< bad input file, impossible parameter, I/O failure
  kExitUsage = 2,          ///< unknown option or value on the command line
  kExitNotConverged = 3,   ///< a solver did not reach its tolerance
  kExitCheckFailed = 4,    ///< `sphv verify --check` found a failing case
  kExitInterrupted = 130,  ///< SIGINT
};

/// A wrong command-line value (unknown kernel, h <= 0, ...).
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// An error with its own exit status (solver non-convergence, failed checks).
struct StatusError : std::runtime_error {
  StatusError(int status, const std::string& what) : std::runtime_error(what), status(status) {}
  int status;
};

using Setup = std::function<void(CLI::App& app)>;

struct Registration {
  Registration(std::string name, Setup setup);
};

struct Registered {
  std::string name;
  Setup setup;
};
std::vector<Registered>& registry();

}  // namespace sphv::cli
