#include "runtime/simulation/flight_log_writer.h"

#include <charconv>
#include <cmath>

#include "runtime/common/text.h"
#include "runtime/io/csv_table.h"

namespace heli {

CsvFlightRecorder::CsvFlightRecorder(std::ostream* out_stream, const std::vector<LogChannel>& columns,
                                     const std::vector<std::pair<std::string, std::string>>& metadata)
    : out_(*out_stream) {
  std::ostream& out = out_;
  out << "# heli flight log\n";
  for (const auto& [key, value] : metadata) out << "# " << key << ": " << value << "\n";
  for (size_t i = 0; i < columns.size(); ++i) {
    out << (i ? "," : "") << CsvHeaderField(columns[i].name, columns[i].unit);
  }
  out << "\n";
}

void CsvFlightRecorder::Record(const std::vector<double>& row) {
  line_.clear();
  for (size_t i = 0; i < row.size(); ++i) {
    if (i) line_ += ',';
    line_ += FormatDouble(row[i]);
  }
  line_ += '\n';
  out_ << line_;
}

}  // namespace heli
