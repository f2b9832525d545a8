// The outputs of one command, written all or none.  Each output is checked when it is
// declared, before the command does its work: it must not be one of the command's inputs
// (those given, and every file read so far, runtime/io/input_file.h: the scenario, its
// gains, presets and parameter files, logs, mappings ...; compared as files, so that a
// symbolic link or "./" does not hide one), nor be given twice, and its directory must be writable (a file's temporary
// file is created there at once; a report directory must be a directory or creatable).  After the work the caller fills
// the files' streams, writes its report directories, and Commit() renames every file into place: a failure anywhere
// before leaves no output written and every existing file untouched.
#pragma once

#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "runtime/io/atomic_file.h"

namespace heli {

// Two paths name the same existing file.
bool SameFile(const std::string& a, const std::string& b);

class CommandOutputs {
 public:
  // `inputs`: the files the command reads (names that are not files are ignored).
  explicit CommandOutputs(std::vector<std::string> inputs);

  // Declares output file `path` of option `option` ("--out") and returns the stream its
  // content goes to; an empty `path` declares nothing and returns nullptr.  Throws InputError.
  std::ostream* File(const std::string& option, const std::string& path);
  // Declares report directory `path` of `option`; the caller creates and writes it before
  // Commit().  Returns false for an empty path.  Throws InputError.
  bool Directory(const std::string& option, const std::string& path);

  // Renames every declared file into place, after checking the outputs again against every
  // file read by then; throws InputError on failure (nothing renamed if an output is an input).
  void Commit();

 private:
  void Declare(const std::string& option, const std::string& path);
  // Throws if `path` is one of the inputs.
  void RejectInput(const std::string& option, const std::string& path) const;

  std::vector<std::string> inputs_;
  std::vector<std::pair<std::string, std::string>> declared_;  // option, path
  std::vector<std::unique_ptr<AtomicFileWriter>> files_;
};

}  // namespace heli
