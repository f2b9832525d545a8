#include "runtime/io/csv_table.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "runtime/common/errors.h"
#include "runtime/common/text.h"
#include "runtime/io/input_file.h"

namespace heli {
namespace {

std::vector<std::string> SplitFields(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.push_back("");
  return fields;
}

std::string Trim(const std::string& s) {
  const size_t begin = s.find_first_not_of(" \t\r");
  if (begin == std::string::npos) return "";
  const size_t end = s.find_last_not_of(" \t\r");
  return s.substr(begin, end - begin + 1);
}

}  // namespace

int CsvTable::Find(const std::string& name) const {
  for (size_t i = 0; i < columns.size(); ++i) {
    if (columns[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

std::string CsvHeaderField(const std::string& name, const std::string& unit) {
  return unit.empty() ? name : name + "[" + unit + "]";
}

CsvTable ReadCsvTable(const std::string& path, const CsvReadOptions& options) {
  RejectDirectory(path, "CSV");
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open file for reading");
  CsvTable table;
  table.path = path;
  std::string line;
  int line_number = 0;
  bool have_header = false;
  while (std::getline(in, line)) {
    ++line_number;
    const size_t nul = line.find('\0');
    if (nul != std::string::npos) {
      // strtod would stop there and read "1.5\0e-5" as 1.5.
      throw InputError(path + ":" + std::to_string(line_number) + ":" + std::to_string(nul + 1) +
                       ": a NUL byte: not a text file, or a value cut short");
    }
    const std::string trimmed = Trim(line);
    if (trimmed.empty() || trimmed[0] == '#') continue;
    const std::vector<std::string> fields = SplitFields(trimmed);
    const std::string where = path + ":" + std::to_string(line_number);
    if (!have_header) {
      // Column names go into reports and JSON: text, not bytes.
      const size_t invalid = FirstInvalidUtf8(trimmed);
      if (invalid != std::string::npos) {
        throw InputError(where + ": the header is not UTF-8 text (byte " + std::to_string(invalid + 1) +
                         " of the line)");
      }
      const size_t control = FirstControlByte(trimmed);
      if (control != std::string::npos) {
        throw InputError(where + ": the header holds a control character (byte " + std::to_string(control + 1) +
                         " of the line): '" + PrintableText(trimmed) + "'");
      }
      for (const std::string& raw : fields) {
        const std::string f = Trim(raw);
        CsvColumn column;
        const size_t open = f.find('[');
        if (open == std::string::npos) {
          column.name = f;
        } else {
          if (f.back() != ']') throw InputError(where + ": header field '" + f + "': expected name[unit]");
          column.name = Trim(f.substr(0, open));
          column.unit = f.substr(open + 1, f.size() - open - 2);
        }
        if (column.name.empty()) throw InputError(where + ": empty column name in the header");
        if (table.Find(column.name) >= 0) {
          throw InputError(where + ": column '" + column.name + "' appears twice in the header");
        }
        table.columns.push_back(column);
      }
      have_header = true;
      table.header_line = line_number;
      continue;
    }
    if (fields.size() != table.columns.size()) {
      throw InputError(where + ": " + std::to_string(fields.size()) + " fields, expected " +
                       std::to_string(table.columns.size()) + " as in the header");
    }
    for (size_t c = 0; c < fields.size(); ++c) {
      const std::string text = Trim(fields[c]);
      char* end = nullptr;
      const double value = std::strtod(text.c_str(), &end);
      if (text.empty() || *end != '\0') {
        throw InputError(where + ": column '" + table.columns[c].name + "': expected a number, got '" +
                         PrintableText(text) + "'");
      }
      if (std::isnan(value) && !options.allow_nan) {
        throw InputError(where + ": column '" + table.columns[c].name + "': value is NaN");
      }
      table.columns[c].values.push_back(value);
    }
    table.line_numbers.push_back(line_number);
  }
  if (!have_header) throw InputError(path + ": no header line");
  return table;
}

}  // namespace heli
