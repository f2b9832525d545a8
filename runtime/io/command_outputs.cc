#include "runtime/io/command_outputs.h"

#include <unistd.h>

#include <filesystem>
#include <system_error>
#include <utility>

#include "runtime/common/errors.h"
#include "runtime/io/input_file.h"

namespace heli {

bool SameFile(const std::string& a, const std::string& b) {
  std::error_code ea, eb, e;
  return std::filesystem::exists(a, ea) && std::filesystem::exists(b, eb) && std::filesystem::equivalent(a, b, e);
}

CommandOutputs::CommandOutputs(std::vector<std::string> inputs) : inputs_(std::move(inputs)) {}

void CommandOutputs::RejectInput(const std::string& option, const std::string& path) const {
  std::vector<std::string> inputs = inputs_;
  for (std::string& read : InputFilesRead()) inputs.push_back(std::move(read));
  for (const std::string& input : inputs) {
    if (path == input || SameFile(path, input)) {
      throw InputError(option + " " + path + ": is an input of this command; an output must not overwrite an input");
    }
  }
}

void CommandOutputs::Declare(const std::string& option, const std::string& path) {
  RejectInput(option, path);
  for (const auto& [other_option, other_path] : declared_) {
    if (path == other_path || SameFile(path, other_path)) {
      throw InputError(option + " " + path + ": given already as " + other_option + "; each output needs its own path");
    }
  }
  declared_.emplace_back(option, path);
}

std::ostream* CommandOutputs::File(const std::string& option, const std::string& path) {
  if (path.empty()) return nullptr;
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    throw InputError(option + " " + path + ": is a directory; expected a file name");
  }
  Declare(option, path);
  try {
    files_.push_back(std::make_unique<AtomicFileWriter>(path));
  } catch (const InputError& e) {
    throw InputError(option + " " + e.what());
  }
  return &files_.back()->stream();
}

bool CommandOutputs::Directory(const std::string& option, const std::string& path) {
  if (path.empty()) return false;
  Declare(option, path);
  // The directory, or the nearest of its parents that exists, must be a writable directory.
  std::filesystem::path existing = std::filesystem::absolute(path);
  std::error_code error;
  while (!std::filesystem::exists(existing, error) && existing.has_parent_path() &&
         existing != existing.parent_path()) {
    existing = existing.parent_path();
  }
  if (!std::filesystem::is_directory(existing, error)) {
    throw InputError(option + " " + path + ": " + existing.string() + " is not a directory");
  }
  if (access(existing.c_str(), W_OK | X_OK) != 0) {
    throw InputError(option + " " + path + ": cannot create files in " + existing.string());
  }
  return true;
}

void CommandOutputs::Commit() {
  // The work may have read more files than were known when the outputs were declared (a
  // log's mapping, a scenario's reference table): none of them is replaced either.
  for (const auto& [option, path] : declared_) RejectInput(option, path);
  for (const auto& file : files_) file->Commit();
}

}  // namespace heli
