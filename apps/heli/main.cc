// heli: design, check and identify nonlinear flight controllers of small helicopters.
//
// Exit status: 0 success, 1 usage error, 2 bad input (file, field or value), 3 numerical
// failure (no convergence, divergence, singular matrix), 4 any other error.
#include <glog/logging.h>

#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <sstream>
#include <string>

#include "apps/heli/commands.h"
#include "runtime/common/errors.h"
#include "runtime/common/text.h"

namespace {

// Ceres logs through glog: uninitialised, glog writes "Logging before InitGoogleLogging()"
// and Ceres's warnings (a residual block that failed to evaluate, with a dump of its
// parameters) to stderr.  The fits report their outcome themselves; glog says nothing
// below FATAL and writes no log files.
void SilenceSolverLogging(const char* program) {
  FLAGS_logtostderr = true;
  FLAGS_minloglevel = google::GLOG_FATAL;
  google::InitGoogleLogging(program);
}

// A message on stderr, each line with its control bytes escaped: the readers escape what
// they quote from files (PrintableText), this catches what they do not (an escape
// sequence in a file name would drive the terminal).
void PrintError(const char* prefix, const char* message) {
  std::istringstream lines(message);
  std::string line;
  std::string text;
  while (std::getline(lines, line)) text += (text.empty() ? "" : "\n") + heli::PrintableText(line);
  std::cerr << prefix << text << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  SilenceSolverLogging(argv[0]);
  CLI::App app{"heli: nonlinear flight control toolchain for small unmanned helicopters"};
  app.require_subcommand(1);
  heli::cli::AddSimulationCommands(app);
  heli::cli::AddIdentificationCommands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 1;  // --help exits 0, usage errors 1
  } catch (const heli::InputError& e) {
    PrintError("heli: error: ", e.what());
    return 2;
  } catch (const heli::NumericalError& e) {
    PrintError("heli: numerical failure: ", e.what());
    return 3;
  } catch (const std::exception& e) {
    PrintError("heli: unexpected error: ", e.what());
    return 4;
  }
  return 0;
}
