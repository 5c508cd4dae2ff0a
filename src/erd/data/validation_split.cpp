#include "erd/data/validation_split.h"

#include <algorithm>
#include <charconv>

#include "erd/core/error.h"
#include "erd/data/h36m.h"

namespace erd::data {

std::string ValidationSplit::spec() const {
  switch (kind) {
    case ValidationKind::kTails:
      return "tails:" + std::to_string(tail_frames);
    case ValidationKind::kSubject:
      return "subject:" + std::to_string(subject);
    case ValidationKind::kTest:
      return "test";
    case ValidationKind::kNone:
      break;
  }
  return "none";
}

std::string ValidationSplit::words() const {
  switch (kind) {
    case ValidationKind::kTails:
      return "held-out tails (the last " + std::to_string(tail_frames) +
             " frames of every training file)";
    case ValidationKind::kSubject:
      return "held-out subject " + std::to_string(subject);
    case ValidationKind::kTest:
      return "test subject " + std::to_string(kTestSubject);
    case ValidationKind::kNone:
      break;
  }
  return "nothing";
}

namespace {

// The whole of `text` as a number >= 0, or -1.
long long whole_number(std::string_view text) {
  long long v = -1;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  return ec == std::errc() && end == text.data() + text.size() && v >= 0 ? v : -1;
}

}  // namespace

ValidationSplit parse_validation_split(std::string_view text, std::string_view flag) {
  const auto fail = [&](std::string_view why) {
    throw Error(
        ErrorKind::kInvalidArgument,
        detail::concat(flag, " ", text, ": ", why, " (expected tails:N, subject:S, test or none)"));
  };
  if (text == "test") return {ValidationKind::kTest, 0, 0};
  if (text == "none") return {ValidationKind::kNone, 0, 0};
  const auto colon = text.find(':');
  if (colon == std::string_view::npos) fail("not a choice");
  const std::string_view kind = text.substr(0, colon);
  const long long n = whole_number(text.substr(colon + 1));
  if (kind == "tails") {
    if (n < 150) fail("a held-out window needs 150 frames (50 observed, 100 predicted)");
    return {ValidationKind::kTails, static_cast<Index>(n), 0};
  }
  if (kind == "subject") {
    const auto train = standard_split().train;
    if (std::find(train.begin(), train.end(), n) == train.end())
      fail("not a training subject (1, 6, 7, 8, 9 or 11)");
    return {ValidationKind::kSubject, 0, static_cast<int>(n)};
  }
  fail("not a choice");
  return {};  // not reached: fail throws
}

}  // namespace erd::data
