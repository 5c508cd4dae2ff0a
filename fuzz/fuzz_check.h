// Shared by the fuzz targets: an invariant that fails aborts (libFuzzer records the input),
// and the only exception a parser may throw on bad input is erd::Error of the kinds listed.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <initializer_list>

#include "erd/core/error.h"

#define FUZZ_ASSERT(cond)                                                               \
  do {                                                                                  \
    if (!(cond)) {                                                                      \
      std::fprintf(stderr, "%s:%d: invariant failed: %s\n", __FILE__, __LINE__, #cond); \
      std::abort();                                                                     \
    }                                                                                   \
  } while (false)

namespace erd::fuzz {

// Rejections must be clean errors of an expected kind, never kInternal or a foreign type.
inline void expect_kind(const Error& e, std::initializer_list<ErrorKind> allowed) {
  for (ErrorKind k : allowed)
    if (e.kind() == k) return;
  std::fprintf(stderr, "unexpected error kind %d: %s\n", static_cast<int>(e.kind()), e.what());
  std::abort();
}

}  // namespace erd::fuzz
