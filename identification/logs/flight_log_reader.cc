#include "identification/logs/flight_log_reader.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "identification/logs/mat_file.h"
#include "identification/logs/signals.h"
#include "identification/logs/ulog_flight_log.h"
#include "identification/logs/units.h"
#include "runtime/common/errors.h"
#include "runtime/common/text.h"
#include "runtime/io/csv_table.h"

namespace heli {
namespace ident {
namespace {

bool EndsWith(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() && text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

LogFormat ResolveFormat(const std::string& log_path, const LogMapping& mapping) {
  if (mapping.format) return *mapping.format;
  if (EndsWith(log_path, ".csv")) return LogFormat::kCsv;
  if (EndsWith(log_path, ".mat")) return LogFormat::kMat;
  if (EndsWith(log_path, ".ulg")) return LogFormat::kUlog;
  throw InputError(log_path +
                   ": cannot tell the log format from the file name; set `format: csv`, "
                   "`format: mat` or `format: ulog` in the mapping " +
                   mapping.path);
}

// A CSV or MAT log has no topics: a `topic:` in its mapping is a mistake.
void RequireNoTopics(const std::string& log_path, LogFormat format, const LogMapping& mapping) {
  std::vector<const SignalSource*> sources = {&mapping.time};
  for (const SignalSource& s : mapping.signals) sources.push_back(&s);
  for (const SignalSource* s : sources) {
    if (!s->topic.empty()) {
      throw InputError(s->where + ": " + (s->signal == "time" ? std::string("time") : "signals." + s->signal) +
                       ": `topic` is for ULog logs, but " + log_path + " is read as " + LogFormatToString(format));
    }
  }
}

// Heading wraps at +-pi in most logs; integration needs it continuous.
void UnwrapYaw(LogSignal* signal) {
  double offset = 0.0;
  for (size_t i = 1; i < signal->values.size(); ++i) {
    const double step = signal->values[i] + offset - signal->values[i - 1];
    if (step > M_PI) offset -= 2.0 * M_PI;
    if (step < -M_PI) offset += 2.0 * M_PI;
    signal->values[i] += offset;
  }
}

// Raw values of one mapped signal with a description of where each row is.
struct RawColumn {
  std::vector<double> values;
  std::string unit;                    // the unit the values are in
  std::string source;                  // "column 'y3_p'"
  std::vector<std::string> row_names;  // "log.csv:57" or "log.mat: variable 'outr' row 57"
  bool found = false;
};

std::string UnitOrThrow(const std::string& log_path, const SignalSource& source, const std::string& header_unit,
                        const std::string& column) {
  if (source.unit.empty() && header_unit.empty()) {
    throw InputError(log_path + ": column '" + column + "' (" + source.signal +
                     ") has no unit in its header, and the mapping (" + source.where +
                     ") gives none: add `unit:` to the mapping");
  }
  if (!source.unit.empty() && !header_unit.empty() && source.unit != header_unit) {
    throw InputError(log_path + ": column '" + PrintableText(column) + "' has unit [" + PrintableText(header_unit) +
                     "] in its header but the mapping (" + source.where + ") says '" + source.unit + "'");
  }
  const std::string unit = source.unit.empty() ? header_unit : source.unit;
  UnitConversion conversion;
  if (!LookupUnit(unit, &conversion)) {
    throw InputError(log_path + ": column '" + PrintableText(column) + "': unknown unit [" + PrintableText(unit) +
                     "] (known: " + KnownUnitList() + ")");
  }
  // A unit from the header is checked here (the mapping's own when the mapping was loaded):
  // a column in metres mapped to a rate would be read as radians per second.
  const SignalInfo* info = source.signal == "time" ? nullptr : FindSignal(source.signal);
  const std::string expected = info != nullptr ? info->unit : "s";
  if (conversion.si_unit != expected) {
    const std::string key = source.signal == "time" ? "time" : "signals." + source.signal;
    throw InputError(log_path + ": column '" + PrintableText(column) + "' has unit [" + PrintableText(unit) +
                     "] in its header, which cannot be converted to " + expected + " for " + key + " (mapping " +
                     source.where + "): a column of another quantity, or give `unit:` in the mapping");
  }
  return unit;
}

RawColumn CsvColumnFor(const CsvTable& table, const SignalSource& source) {
  RawColumn raw;
  const std::string& column = source.column;
  const int index = table.Find(column);
  if (index < 0) {
    if (source.optional) return raw;
    std::string names;
    for (const CsvColumn& c : table.columns) names += (names.empty() ? "" : ", ") + c.name;
    throw InputError(table.path + ": no column '" + column + "' for " +
                     (source.signal == "time" ? std::string("the time stamps") : "signal " + source.signal) +
                     " (mapping " + source.where + "); the log's columns are: " + names);
  }
  raw.found = true;
  raw.values = table.columns[index].values;
  raw.unit = UnitOrThrow(table.path, source, table.columns[index].unit, column);
  raw.source = "column '" + column + "'";
  for (const int line : table.line_numbers) raw.row_names.push_back(table.path + ":" + std::to_string(line));
  return raw;
}

RawColumn MatColumnFor(const std::string& log_path, const SignalSource& source) {
  RawColumn raw;
  if (source.variable.empty()) {
    throw InputError(source.where + ": signals." + source.signal +
                     ": a MAT log needs `variable:` (and `column:` for a matrix)");
  }
  MatMatrix matrix;
  try {
    matrix = ReadMatVariable(log_path, source.variable);
  } catch (const InputError&) {
    if (source.optional) return raw;
    throw;
  }
  // A 1 x N row vector is N samples of one signal.
  if (matrix.rows == 1 && matrix.cols > 1) std::swap(matrix.rows, matrix.cols);
  int column = 1;
  if (!source.column.empty()) {
    char* end = nullptr;
    errno = 0;
    const long value = std::strtol(source.column.c_str(), &end, 10);
    if (end == source.column.c_str() || *end != '\0' || errno == ERANGE || value < 1) {
      throw InputError(source.where + ": signals." + source.signal +
                       ".column: expected a column "
                       "number (1, 2, ...) of variable '" +
                       source.variable + "', got '" + source.column + "'");
    }
    // Compared before narrowing: a huge number must not wrap into the range.
    if (value > matrix.cols) {
      throw InputError(log_path + ": variable '" + source.variable + "' has " + std::to_string(matrix.cols) +
                       " columns, the mapping (" + source.where + ") asks for column " + source.column);
    }
    column = static_cast<int>(value);
  } else if (matrix.cols != 1) {
    throw InputError(source.where + ": signals." + source.signal + ": variable '" + source.variable + "' has " +
                     std::to_string(matrix.cols) + " columns; say which with `column:`");
  }
  if (source.unit.empty()) {
    throw InputError(source.where + ": signals." + source.signal +
                     ": a MAT log carries no units; add `unit:` to the mapping");
  }
  raw.found = true;
  raw.unit = source.unit;
  raw.source = "variable '" + source.variable + "' column " + std::to_string(column);
  raw.values.resize(matrix.rows);
  for (int r = 0; r < matrix.rows; ++r) {
    raw.values[r] = matrix.at(r, column - 1);
    raw.row_names.push_back(log_path + ": variable '" + source.variable + "' row " + std::to_string(r + 1));
  }
  return raw;
}

// Converts to SI and the project's axes; rejects NaN (unless the source is a held sensor
// sample, NaN before its first) and infinite values.
std::vector<double> ToSi(const RawColumn& raw, const SignalSource& source, const std::string& label) {
  const SiConversion to_si = SourceToSi(source, raw.unit);
  std::vector<double> values(raw.values.size());
  for (size_t i = 0; i < raw.values.size(); ++i) {
    const double v = raw.values[i];
    if (source.held && std::isnan(v)) {
      values[i] = v;
      continue;
    }
    if (!std::isfinite(v)) {
      throw InputError(raw.row_names[i] + ": " + raw.source + " (" + label + "): value is " +
                       (std::isnan(v) ? "NaN" : "infinite") + "; expected a finite number");
    }
    values[i] = to_si(v);
  }
  return values;
}

}  // namespace

const LogSignal* FlightLog::Find(const std::string& name) const {
  for (const LogSignal& s : signals) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

FlightLog LoadFlightLog(const std::string& log_path, const LogMapping& mapping) {
  const LogFormat format = ResolveFormat(log_path, mapping);
  if (format == LogFormat::kUlog) {
    FlightLog log = LoadUlogFlightLog(log_path, mapping);
    for (LogSignal& signal : log.signals) {
      if (signal.name == "yaw") UnwrapYaw(&signal);
    }
    return log;
  }
  RequireNoTopics(log_path, format, mapping);
  CsvTable table;
  if (format == LogFormat::kCsv) {
    CsvReadOptions options;
    options.allow_nan = true;  // NaN is rejected below, only in the columns that are used
    table = ReadCsvTable(log_path, options);
  }
  auto column_for = [&](const SignalSource& source) {
    return format == LogFormat::kCsv ? CsvColumnFor(table, source) : MatColumnFor(log_path, source);
  };

  FlightLog log;
  log.path = log_path;
  log.mapping_path = mapping.path;
  const RawColumn time = column_for(mapping.time);
  log.time = ToSi(time, mapping.time, "time");
  const size_t n = log.time.size();
  if (n < 2) {
    throw InputError(log_path + ": " + std::to_string(n) + " sample(s); a log needs at least two");
  }
  for (size_t i = 1; i < n; ++i) {
    if (log.time[i] == log.time[i - 1]) {
      throw InputError(time.row_names[i] + ": time " + FormatNumber(log.time[i], 10) +
                       " s repeats the previous time stamp (duplicated sample); time must increase");
    }
    if (log.time[i] < log.time[i - 1]) {
      throw InputError(time.row_names[i] + ": time " + FormatNumber(log.time[i], 10) + " s is before " +
                       FormatNumber(log.time[i - 1], 10) +
                       " s on the previous row (non-monotonic); time must "
                       "increase");
    }
  }

  for (const SignalSource& source : mapping.signals) {
    const RawColumn raw = column_for(source);
    if (!raw.found) continue;
    if (raw.values.size() != n) {
      throw InputError(log_path + ": " + raw.source + " (" + source.signal + ") has " +
                       std::to_string(raw.values.size()) + " samples, the time stamps " + std::to_string(n));
    }
    LogSignal signal;
    signal.name = source.signal;
    signal.source = raw.source;
    signal.values = ToSi(raw, source, "signal " + source.signal);
    if (signal.name == "yaw") UnwrapYaw(&signal);
    log.signals.push_back(std::move(signal));
  }
  return log;
}

}  // namespace ident
}  // namespace heli
