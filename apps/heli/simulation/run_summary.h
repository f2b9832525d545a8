// The console summary of a run, shared by `heli sim` and `heli gust-sweep` (the JSON summary
// is the library's: runtime/scenario/simulation_summary.h).
#pragma once

#include <string>

#include "runtime/scenario/scenario.h"
#include "runtime/simulation/simulator.h"

namespace heli {
namespace cli {

// "simulation_1 with backstepping (analytic derivatives)".
std::string RunLabel(const Scenario& scenario, const std::string& controller);

// Prints the run's label, speed and metrics (the window as actually evaluated, which ends
// at the divergence of a diverged run), saturation and input rates by input.
void PrintRunSummary(const Scenario& scenario, const std::string& controller, const SimulationResult& result);

}  // namespace cli
}  // namespace heli
