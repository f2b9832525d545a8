#include "identification/logs/mat_file.h"

#include <matio.h>

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "identification/logs/mat_layout.h"
#include "runtime/common/errors.h"
#include "runtime/common/text.h"
#include "runtime/io/input_file.h"

namespace heli {
namespace ident {
namespace {

// libmatio reports problems through a log function; by default it prints them.  Keep the
// last message instead, so that errors reach the user once, inside an InputError.
std::string& LastMatioMessage() {
  static std::string message;
  return message;
}

// The last error libmatio reported (a failed decompression, a truncated element): a
// variable read while one was reported holds values that cannot be trusted.
std::string& LastMatioError() {
  static std::string message;
  return message;
}

void RecordMatioMessage(int level, char* message) {
  LastMatioMessage() = message != nullptr ? message : "";
  if (level == MATIO_LOG_LEVEL_ERROR || level == MATIO_LOG_LEVEL_CRITICAL) LastMatioError() = LastMatioMessage();
}

std::mutex& MatioMutex() {
  static std::mutex mutex;
  return mutex;
}

struct MatCloser {
  void operator()(mat_t* mat) const { Mat_Close(mat); }
};
struct VarFreer {
  void operator()(matvar_t* var) const { Mat_VarFree(var); }
};
using MatHandle = std::unique_ptr<mat_t, MatCloser>;
using VarHandle = std::unique_ptr<matvar_t, VarFreer>;

MatHandle OpenMat(const std::string& path) {
  RejectDirectory(path, "MATLAB .mat");
  CheckMatLayout(path);  // before libmatio allocates what the file declares
  Mat_LogInitFunc("heli", RecordMatioMessage);
  LastMatioMessage().clear();
  LastMatioError().clear();
  MatHandle mat(Mat_Open(path.c_str(), MAT_ACC_RDONLY));
  if (!mat) {
    const std::string detail = LastMatioMessage().empty() ? "" : " (" + LastMatioMessage() + ")";
    throw InputError(path + ": cannot open as a MATLAB .mat file" + detail);
  }
  return mat;
}

template <typename T>
void Convert(const void* data, size_t n, std::vector<double>* out) {
  const T* values = static_cast<const T*>(data);
  out->resize(n);
  for (size_t i = 0; i < n; ++i) (*out)[i] = static_cast<double>(values[i]);
}

std::vector<std::string> VariableNames(mat_t* mat) {
  std::vector<std::string> names;
  size_t n = 0;
  char** dir = Mat_GetDir(mat, &n);
  for (size_t i = 0; dir != nullptr && i < n; ++i) names.push_back(dir[i]);
  return names;
}

}  // namespace

std::vector<std::string> MatVariableNames(const std::string& path) {
  std::lock_guard<std::mutex> lock(MatioMutex());
  MatHandle mat = OpenMat(path);
  return VariableNames(mat.get());
}

MatMatrix ReadMatVariable(const std::string& path, const std::string& name) {
  std::lock_guard<std::mutex> lock(MatioMutex());
  MatHandle mat = OpenMat(path);
  const size_t dot = name.find('.');
  const std::string top = name.substr(0, dot);
  VarHandle top_var(Mat_VarRead(mat.get(), top.c_str()));
  const std::string where = path + ": variable '" + name + "'";
  if (!top_var) {
    if (!LastMatioError().empty()) throw InputError(where + ": cannot be read (libmatio: " + LastMatioError() + ")");
    const std::vector<std::string> names = VariableNames(mat.get());
    throw InputError(
        where + " not found (" +
        (names.empty() ? std::string("the file holds no variable") : "the file holds: " + JoinNames(names)) + ")");
  }
  if (!LastMatioError().empty()) {
    throw InputError(where + ": corrupt, its values cannot be trusted (libmatio: " + LastMatioError() + ")");
  }
  matvar_t* var = top_var.get();
  std::string rest = dot == std::string::npos ? "" : name.substr(dot + 1);
  while (!rest.empty()) {
    const size_t next = rest.find('.');
    const std::string field = rest.substr(0, next);
    if (var->class_type != MAT_C_STRUCT) throw InputError(where + ": '" + field + "' is asked of a non-struct");
    var = Mat_VarGetStructFieldByName(var, field.c_str(), 0);
    if (var == nullptr) throw InputError(where + ": struct has no field '" + field + "'");
    rest = next == std::string::npos ? "" : rest.substr(next + 1);
  }
  if (var->rank != 2) {
    throw InputError(where + ": has " + std::to_string(var->rank) + " dimensions, expected a matrix");
  }
  if (var->isComplex) throw InputError(where + ": is complex, expected real numbers");
  const double elements = static_cast<double>(var->dims[0]) * static_cast<double>(var->dims[1]);
  if (elements > static_cast<double>(kMatMaxElements)) {
    throw InputError(where + ": " + std::to_string(var->dims[0]) + " x " + std::to_string(var->dims[1]) +
                     " elements; at most " + std::to_string(kMatMaxElements) + " (a corrupt header?)");
  }
  MatMatrix matrix;
  matrix.name = name;
  matrix.rows = static_cast<int>(var->dims[0]);
  matrix.cols = static_cast<int>(var->dims[1]);
  const size_t n = var->dims[0] * var->dims[1];
  if (n > 0 && var->data == nullptr) throw InputError(where + ": holds no data");
  if (n > 0 && (var->data_size <= 0 || var->nbytes / static_cast<size_t>(var->data_size) < n)) {
    throw InputError(where + ": holds " + std::to_string(var->nbytes) + " bytes for " + std::to_string(n) +
                     " elements (a truncated or corrupt file)");
  }
  switch (var->class_type) {
    case MAT_C_DOUBLE: Convert<double>(var->data, n, &matrix.data); break;
    case MAT_C_SINGLE: Convert<float>(var->data, n, &matrix.data); break;
    case MAT_C_INT8: Convert<int8_t>(var->data, n, &matrix.data); break;
    case MAT_C_UINT8: Convert<uint8_t>(var->data, n, &matrix.data); break;
    case MAT_C_INT16: Convert<int16_t>(var->data, n, &matrix.data); break;
    case MAT_C_UINT16: Convert<uint16_t>(var->data, n, &matrix.data); break;
    case MAT_C_INT32: Convert<int32_t>(var->data, n, &matrix.data); break;
    case MAT_C_UINT32: Convert<uint32_t>(var->data, n, &matrix.data); break;
    case MAT_C_INT64: Convert<int64_t>(var->data, n, &matrix.data); break;
    case MAT_C_UINT64: Convert<uint64_t>(var->data, n, &matrix.data); break;
    default:
      throw InputError(where + ": is not a numeric matrix (MATLAB class " +
                       std::to_string(static_cast<int>(var->class_type)) +
                       "; cell, struct, char and sparse variables cannot be read as signals)");
  }
  return matrix;
}

}  // namespace ident
}  // namespace heli
