#include "runtime/atomic_file.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <vector>

#include "runtime/errors.h"

namespace heli {

AtomicFileWriter::AtomicFileWriter(const std::string& path) : path_(path) {
  const size_t slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : path.substr(0, slash);
  const std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
  std::string pattern = dir + "/." + base + ".tmp-XXXXXX";
  std::vector<char> buffer(pattern.begin(), pattern.end());
  buffer.push_back('\0');
  const int fd = mkstemp(buffer.data());
  if (fd < 0) throw InputError(path + ": cannot create a file in " + dir);
  // mkstemp creates the file private (0600); give it the usual permissions.
  const mode_t mask = umask(0);
  umask(mask);
  fchmod(fd, 0666 & ~mask);
  close(fd);
  temporary_path_ = buffer.data();
  out_.open(temporary_path_, std::ios::out | std::ios::trunc);
  if (!out_) {
    std::remove(temporary_path_.c_str());
    throw InputError(path + ": cannot open for writing");
  }
}

AtomicFileWriter::~AtomicFileWriter() {
  if (!committed_) {
    out_.close();
    std::remove(temporary_path_.c_str());
  }
}

void AtomicFileWriter::Commit() {
  out_.flush();
  const bool good = static_cast<bool>(out_);
  out_.close();
  if (!good) throw InputError(path_ + ": write failed");
  if (std::rename(temporary_path_.c_str(), path_.c_str()) != 0) {
    throw InputError(path_ + ": cannot rename the finished file into place");
  }
  committed_ = true;
}

void WriteFileAtomically(const std::string& path, const std::string& content) {
  AtomicFileWriter writer(path);
  writer.stream() << content;
  writer.Commit();
}

}  // namespace heli
