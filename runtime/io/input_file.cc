#include "runtime/io/input_file.h"

#include <filesystem>
#include <mutex>
#include <set>
#include <system_error>

#include "runtime/common/errors.h"

namespace heli {
namespace {

// The files read by this process (campaigns load on several threads).
struct InputFileRecord {
  std::mutex mutex;
  std::set<std::string> seen;
  std::vector<std::string> order;
};

InputFileRecord& Record() {
  static InputFileRecord record;
  return record;
}

}  // namespace

void RejectDirectory(const std::string& path, const std::string& kind) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) throw InputError(path + ": is a directory, not a " + kind + " file");
  std::filesystem::path absolute = std::filesystem::absolute(path, error);
  const std::string name = error ? path : absolute.lexically_normal().string();
  InputFileRecord& record = Record();
  const std::lock_guard<std::mutex> lock(record.mutex);
  if (record.seen.insert(name).second) record.order.push_back(name);
}

std::vector<std::string> InputFilesRead() {
  InputFileRecord& record = Record();
  const std::lock_guard<std::mutex> lock(record.mutex);
  return record.order;
}

void ForgetInputFilesRead() {
  InputFileRecord& record = Record();
  const std::lock_guard<std::mutex> lock(record.mutex);
  record.seen.clear();
  record.order.clear();
}

}  // namespace heli
