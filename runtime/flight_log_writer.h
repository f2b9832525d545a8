// Flight logs as CSV (docs/log-format.md): a comment block of metadata, a header of
// `name[unit]` columns, then one row per control step.  Written atomically: a log
// appears complete on Commit() or not at all.
#pragma once

#include <string>
#include <vector>

#include "runtime/atomic_file.h"
#include "runtime/controller.h"
#include "runtime/simulator.h"

namespace heli {

class CsvFlightRecorder : public FlightRecorder {
 public:
  // `metadata` lines are written as "# key: value" comments before the header.
  CsvFlightRecorder(const std::string& path, const std::vector<LogChannel>& columns,
                    const std::vector<std::pair<std::string, std::string>>& metadata);
  void Record(const std::vector<double>& row) override;
  void Commit() { writer_.Commit(); }

 private:
  AtomicFileWriter writer_;
  std::string line_;
};

// Shortest decimal text that reads back to exactly `value` (deterministic).
std::string FormatDouble(double value);

}  // namespace heli
