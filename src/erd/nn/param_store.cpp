#include "erd/nn/param_store.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <limits>

#include "erd/core/error.h"

namespace erd::nn {

Index ParamStore::add(std::string name, std::vector<Index> shape) {
  ERD_CHECK(!finalized_, ErrorKind::kInternal, "ParamStore::add(", name, ") after finalize");
  ERD_CHECK(!find(name).has_value(), ErrorKind::kInternal, "ParamStore: duplicate tensor ", name);
  // Shapes may come from a configuration in a file: products are checked, never overflowed.
  constexpr Index kMax = std::numeric_limits<Index>::max();
  Index size = 1;
  for (Index d : shape) {
    ERD_CHECK(d >= 0, ErrorKind::kShape, "ParamStore: ", name, " has a negative dimension");
    ERD_CHECK(d == 0 || size <= kMax / d, ErrorKind::kShape, "ParamStore: ", name,
              " has more elements than an index can count");
    size *= d;
  }
  ERD_CHECK(total_ <= kMax - size, ErrorKind::kShape, "ParamStore: ", name,
            " takes the parameter count past what an index can count");
  entries_.push_back({std::move(name), std::move(shape), total_, size});
  total_ += size;
  return static_cast<Index>(entries_.size()) - 1;
}

std::string ParamStore::layout() const {
  std::uint64_t h = 1469598103934665603ULL;  // FNV-1a, 64 bits
  const auto mix = [&h](std::string_view bytes) {
    for (const char c : bytes) {
      h ^= static_cast<unsigned char>(c);
      h *= 1099511628211ULL;
    }
  };
  for (const Entry& e : entries_) {
    mix(e.name);
    for (const Index d : e.shape) mix(":" + std::to_string(d));
    mix(";");
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

void ParamStore::finalize() {
  ERD_CHECK(!finalized_, ErrorKind::kInternal, "ParamStore::finalize twice");
  params_.assign(static_cast<std::size_t>(total_), 0.0f);
  grads_.assign(static_cast<std::size_t>(total_), 0.0f);
  finalized_ = true;
}

void ParamStore::zero_grads() { std::fill(grads_.begin(), grads_.end(), 0.0f); }

std::optional<Index> ParamStore::find(std::string_view name) const {
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    if (entries_[i].name == name) return static_cast<Index>(i);
  }
  return std::nullopt;
}

void ParamStore::init_uniform(Index handle, double a, Rng& rng) {
  float* p = param(handle);
  for (Index k = 0; k < entries_[handle].size; ++k) p[k] = static_cast<float>(rng.uniform(-a, a));
}

}  // namespace erd::nn
