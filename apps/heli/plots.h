// Figures drawn by the project's Python scripts (Debian's matplotlib): the command line,
// not a library, runs them, after the data they plot are written.
#pragma once

#include <string>

namespace heli {
namespace cli {

// Draws the plots of an identification report directory (identification/report/plot_fit.py)
// from its fit.csv and fit.json.  If they cannot be drawn, prints a warning saying so; the
// data files stay complete.
void DrawFitPlots(const std::string& report_directory);

}  // namespace cli
}  // namespace heli
