// Checks on a path given as an input file, shared by the readers (YAML, JSON, CSV, ULog,
// MAT): a directory opens as a stream on Linux and reads as empty (or as a file of 2^63
// bytes), so each reader would report it as a malformed file of its own kind.  The same
// call records the file as read by this process, so that no output of the command
// overwrites it (runtime/io/command_outputs.h): every reader calls it before it opens a file.
#pragma once

#include <string>
#include <vector>

namespace heli {

// Throws InputError "PATH: is a directory, not a KIND file" if `path` is a directory;
// otherwise records `path` among the files read (InputFilesRead).
void RejectDirectory(const std::string& path, const std::string& kind);

// The files passed to RejectDirectory so far by any thread (absolute paths, each once, in
// the order first read): the scenario, the files it names, logs, mappings, manifests ...
std::vector<std::string> InputFilesRead();

// Forgets the files read so far: a process that runs one command after another (a Python
// session) checks each command's outputs against what that command read, not against
// every file of the session.
void ForgetInputFilesRead();

}  // namespace heli
