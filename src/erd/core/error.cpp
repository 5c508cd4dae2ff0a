#include "erd/core/error.h"

namespace erd {

std::string_view error_kind_name(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::kInvalidArgument:
      return "invalid argument";
    case ErrorKind::kNotFound:
      return "not found";
    case ErrorKind::kParse:
      return "parse error";
    case ErrorKind::kShape:
      return "shape error";
    case ErrorKind::kIo:
      return "i/o error";
    case ErrorKind::kNumeric:
      return "numeric error";
    case ErrorKind::kInternal:
      return "internal error";
  }
  return "unknown error";
}

Error::Error(ErrorKind kind, const std::string& message, SourceLocation where)
    : std::runtime_error(message), kind_(kind), where_(where) {}

}  // namespace erd
