// File: core/error.h
//
// The single error type of the library. Library code throws erd::Error and never prints
// or exits; only cli/main.cpp catches, prints `erd: error: <message>` and picks the exit
// code. Messages say what was expected and what was found, and data errors name the file
// and line, e.g. `S5/walking_1.txt:37: expected 99 values, got 98`.
//
//   ERD_CHECK(x.size() == n, ErrorKind::kShape, "x has ", x.size(), " floats, expected ", n);
#pragma once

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

// Where an error was raised. This is std::source_location, except that libstdc++ 12 defines
// that only for compilers with __builtin_source_location (GCC, Clang >= 15), and the fuzzing
// build uses Debian's Clang 14, which has the three builtins below. As default arguments they
// give the place of the call, as std::source_location::current() does.
class SourceLocation {
 public:
  static constexpr SourceLocation current(const char* file = __builtin_FILE(),
                                          unsigned line = __builtin_LINE(),
                                          const char* function = __builtin_FUNCTION()) {
    SourceLocation where;
    where.file_ = file;
    where.line_ = line;
    where.function_ = function;
    return where;
  }
  constexpr const char* file_name() const { return file_; }
  constexpr unsigned line() const { return line_; }
  constexpr const char* function_name() const { return function_; }

 private:
  const char* file_ = "";
  unsigned line_ = 0;
  const char* function_ = "";
};

class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, const std::string& message,
        SourceLocation where = SourceLocation::current());

  ErrorKind kind() const { return kind_; }
  const SourceLocation& where() const { return where_; }

 private:
  ErrorKind kind_;
  SourceLocation where_;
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
