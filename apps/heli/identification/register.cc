#include "apps/heli/commands.h"

namespace heli {
namespace cli {

void AddIdentificationCommands(CLI::App& app) {
  AddCheckLogCommand(app);
  AddIdentifyCommand(app);
  AddValidateCommand(app);
  AddFreqResponseCommand(app);
  AddFreqFitCommand(app);
  AddLogInfoCommand(app);
  AddReplayCommand(app);
}

}  // namespace cli
}  // namespace heli
