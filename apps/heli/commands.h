// Subcommands of the `heli` executable, grouped by the library they drive.  Each
// Add*Command registers one subcommand with its options and its callback; the callback
// throws InputError or NumericalError on failure, which main() turns into a message and a
// non-zero exit status.
#pragma once

#include <CLI/CLI.hpp>

namespace heli {
namespace cli {

// Model, simulation and control (apps/heli/simulation/, on the runtime library).
void AddSimulationCommands(CLI::App& app);
void AddModelInfoCommand(CLI::App& app);
void AddTrimCommand(CLI::App& app);
void AddSimCommand(CLI::App& app);
void AddTuneCommand(CLI::App& app);
void AddGustSweepCommand(CLI::App& app);
void AddDerivativesCommand(CLI::App& app);
void AddCampaignCommand(CLI::App& app);  // campaign and campaign-merge
void AddExcitationCommand(CLI::App& app);
void AddOptionsCommand(CLI::App& app);

// Identification from flight logs (apps/heli/identification/, on the identification library).
void AddIdentificationCommands(CLI::App& app);
void AddCheckLogCommand(CLI::App& app);
void AddIdentifyCommand(CLI::App& app);
void AddValidateCommand(CLI::App& app);
void AddFreqResponseCommand(CLI::App& app);
void AddFreqFitCommand(CLI::App& app);
void AddLogInfoCommand(CLI::App& app);
void AddReplayCommand(CLI::App& app);

}  // namespace cli
}  // namespace heli
