// File: core/error.h
//
// The single error type of the library. Library code throws erd::Error and never prints
// or exits; only cli/main.cpp catches, prints `erd: error: <message>` and picks the exit
// code. Messages say what was expected and what was found, and data errors name the file
// and line, e.g. `S5/walking_1.txt:37: expected 99 values, got 98`.
//
//   ERD_CHECK(x.size() == n, ErrorKind::kShape, "x has ", x.size(), " floats, expected ", n);
#pragma once

#include <source_location>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace erd {

// A small closed set; throw the most specific kind (absl's StatusCode advice).
enum class ErrorKind {
  kInvalidArgument,  // a caller passed a value outside the documented range
  kNotFound,         // a file, action or name that should exist does not
  kParse,            // outside input is malformed
  kShape,            // sizes do not fit together
  kIo,               // the operating system refused a read or write
  kNumeric,          // NaN, Inf, or a matrix that is not positive definite
  kInternal,         // a bug in erd
};

std::string_view error_kind_name(ErrorKind kind);

class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, const std::string& message,
        std::source_location where = std::source_location::current());

  ErrorKind kind() const { return kind_; }
  const std::source_location& where() const { return where_; }

 private:
  ErrorKind kind_;
  std::source_location where_;
};

namespace detail {
template <typename... Parts>
std::string concat(const Parts&... parts) {
  std::ostringstream out;
  (out << ... << parts);
  return out.str();
}
}  // namespace detail

}  // namespace erd

// Checks stay on in release builds: they sit at function entry, never in inner loops, and
// the message is only built when the check fails.
#define ERD_CHECK(cond, kind, ...)                                    \
  do {                                                                \
    if (!(cond)) {                                                    \
      throw ::erd::Error((kind), ::erd::detail::concat(__VA_ARGS__)); \
    }                                                                 \
  } while (false)
