// Flight logs as CSV (docs/log-format.md): a comment block of metadata, a header of
// `name[unit]` columns, then one row per control step.  The recorder writes to a stream
// it is given: an AtomicFileWriter's (or a CommandOutputs file's), so that a log appears
// complete when its writer commits, or not at all.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "runtime/control/controller.h"
#include "runtime/simulation/simulator.h"

namespace heli {

class CsvFlightRecorder : public FlightRecorder {
 public:
  // `metadata` lines are written as "# key: value" comments before the header.
  CsvFlightRecorder(std::ostream* out, const std::vector<LogChannel>& columns,
                    const std::vector<std::pair<std::string, std::string>>& metadata);
  void Record(const std::vector<double>& row) override;

 private:
  std::ostream& out_;
  std::string line_;
};

}  // namespace heli
