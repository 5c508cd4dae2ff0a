#include "erd/io/bvh.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>

#include <Eigen/Geometry>
#include <sys/mman.h>
#include <sys/stat.h>

#include "erd/core/error.h"

namespace erd::io {
namespace {

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// Tokens with their 1-based line numbers; lines are kept for the "rest of line" names.
class Lexer {
 public:
  Lexer(std::string_view text, std::string_view source) : text_(text), source_(source) {
    if (text_.substr(0, 3) == "\xEF\xBB\xBF") pos_ = 3;  // UTF-8 BOM
  }

  bool at_end() {
    skip_space();
    return pos_ >= text_.size();
  }
  Index line() const { return line_; }

  std::string_view next(const char* what) {
    skip_space();
    if (pos_ >= text_.size()) fail(detail::concat("expected ", what, ", got the end of the file"));
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !is_space(text_[pos_])) ++pos_;
    return text_.substr(start, pos_ - start);
  }

  // The rest of the current line, trimmed (joint names may contain spaces).
  std::string rest_of_line() {
    while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\t')) ++pos_;
    const std::size_t start = pos_;
    while (pos_ < text_.size() && text_[pos_] != '\n' && text_[pos_] != '\r') ++pos_;
    std::string s(text_.substr(start, pos_ - start));
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.pop_back();
    return s;
  }

  void expect(std::string_view keyword) {
    const std::string_view t = next(std::string(keyword).c_str());
    if (lower(t) != lower(keyword)) fail(detail::concat("expected ", keyword, ", got ", t));
  }

  double number(const char* what) {
    const std::string_view t = next(what);
    const char* b = t.data();
    if (*b == '+') ++b;
    double v = 0.0;
    const auto [end, ec] = std::from_chars(b, t.data() + t.size(), v);
    if (ec != std::errc() || end != t.data() + t.size() || !std::isfinite(v)) {
      fail(detail::concat("expected ", what, ", got \"", t, "\"",
                          (ec == std::errc() && end == t.data() + t.size())
                              ? " (NaN and Inf are not allowed)"
                              : ""));
    }
    return v;
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw Error(ErrorKind::kParse, detail::concat(source_, ":", line_, ": ", what));
  }

 private:
  static bool is_space(char c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
  }
  void skip_space() {
    while (pos_ < text_.size() && is_space(text_[pos_])) {
      if (text_[pos_] == '\n' ||
          (text_[pos_] == '\r' && (pos_ + 1 >= text_.size() || text_[pos_ + 1] != '\n')))
        ++line_;
      ++pos_;
    }
  }

  std::string_view text_;
  std::string_view source_;
  std::size_t pos_ = 0;
  Index line_ = 1;
};

std::optional<BvhChannel> channel_from(std::string_view name) {
  const std::string n = lower(name);
  if (n == "xposition") return BvhChannel::kXposition;
  if (n == "yposition") return BvhChannel::kYposition;
  if (n == "zposition") return BvhChannel::kZposition;
  if (n == "xrotation") return BvhChannel::kXrotation;
  if (n == "yrotation") return BvhChannel::kYrotation;
  if (n == "zrotation") return BvhChannel::kZrotation;
  return std::nullopt;
}

const char* channel_name(BvhChannel c) {
  switch (c) {
    case BvhChannel::kXposition:
      return "Xposition";
    case BvhChannel::kYposition:
      return "Yposition";
    case BvhChannel::kZposition:
      return "Zposition";
    case BvhChannel::kXrotation:
      return "Xrotation";
    case BvhChannel::kYrotation:
      return "Yrotation";
    case BvhChannel::kZrotation:
      return "Zrotation";
  }
  return "?";
}

// The hierarchy from ROOT's name on. An explicit stack of open joints stands in for
// recursion, so a file nested 10,000 levels deep costs heap, not stack.
void parse_hierarchy(Lexer& lex, Bvh& bvh, std::string root_name) {
  std::vector<Index> open;  // joints whose closing brace is still to come
  auto begin_node = [&](Index parent, bool end_site, std::string name) {
    const Index self = static_cast<Index>(bvh.nodes.size());
    bvh.nodes.push_back(
        {std::move(name), parent, Eigen::Vector3d::Zero(), {}, end_site, bvh.channels});
    lex.expect("{");
    lex.expect("OFFSET");
    Eigen::Vector3d offset;
    for (int c = 0; c < 3; ++c) offset[c] = lex.number("an OFFSET value");
    bvh.nodes[static_cast<std::size_t>(self)].offset = offset;
    if (end_site) {
      lex.expect("}");
    } else {
      open.push_back(self);
    }
  };
  begin_node(-1, false, std::move(root_name));
  while (!open.empty()) {
    const Index self = open.back();
    const std::string_view t = lex.next("CHANNELS, JOINT, End Site or }");
    const std::string k = lower(t);
    if (k == "channels") {
      const double count = lex.number("a channel count");
      if (count < 0 || count > 6 || count != std::floor(count))
        lex.fail("expected a channel count from 0 to 6");
      auto& chans = bvh.nodes[static_cast<std::size_t>(self)].channels;
      for (int c = 0; c < static_cast<int>(count); ++c) {
        const std::string_view cn = lex.next("a channel name");
        const auto ch = channel_from(cn);
        if (!ch)
          lex.fail(detail::concat("expected a channel name (Xposition ... Zrotation), got ", cn));
        if (std::find(chans.begin(), chans.end(), *ch) != chans.end()) {
          lex.fail(detail::concat("channel ", cn, " repeated in joint ",
                                  bvh.nodes[static_cast<std::size_t>(self)].name));
        }
        chans.push_back(*ch);
      }
      bvh.channels += static_cast<Index>(count);
    } else if (k == "joint") {
      begin_node(self, false, lex.rest_of_line());
    } else if (k == "end") {
      lex.expect("Site");
      lex.rest_of_line();  // some files name their End Sites
      begin_node(self, true, "");
    } else if (k == "}") {
      open.pop_back();
    } else {
      lex.fail(detail::concat("expected CHANNELS, JOINT, End Site or }, got ", t));
    }
  }
}

Eigen::Matrix3d axis_rotation(BvhChannel c, double degrees) {
  const double a = degrees * std::numbers::pi / 180.0;
  const int axis = c == BvhChannel::kXrotation ? 0 : (c == BvhChannel::kYrotation ? 1 : 2);
  return Eigen::AngleAxisd(a, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
}

bool valid_name(const std::string& n) {
  if (n.empty() || n.size() >= 64 || !std::isalpha(static_cast<unsigned char>(n[0]))) return false;
  return std::all_of(n.begin(), n.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
  });
}

void append_fixed(std::string& out, double v, int decimals) {
  // Room for any finite double in fixed notation (up to 309 integer digits), so that every
  // value the reader accepts can be written back.
  char buf[400];
  const auto [end, ec] =
      std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
  ERD_CHECK(ec == std::errc(), ErrorKind::kNumeric, "BVH: value ", v, " does not fit");
  out.append(buf, end);
}

}  // namespace

Bvh parse_bvh(std::string_view text, std::string_view source) {
  Lexer lex(text, source);
  Bvh bvh;
  lex.expect("HIERARCHY");
  lex.expect("ROOT");
  parse_hierarchy(lex, bvh, lex.rest_of_line());
  const std::string_view t = lex.next("MOTION");
  if (lower(t) == "root")
    lex.fail("a second ROOT: erd reads files with exactly one root hierarchy");
  if (lower(t) != "motion") lex.fail(detail::concat("expected MOTION, got ", t));
  lex.expect("Frames:");
  const double frames = lex.number("the frame count");
  if (frames < 1 || frames != std::floor(frames)) lex.fail("expected a frame count of at least 1");
  lex.expect("Frame");
  lex.expect("Time:");
  bvh.frame_time = lex.number("the frame time in seconds");
  if (!(bvh.frame_time > 0)) lex.fail("expected a positive frame time");
  // Counts are checked against the text before anything is sized from them (or converted:
  // a frame count beyond Index's range is undefined behaviour to cast).
  ERD_CHECK(frames * static_cast<double>(std::max<Index>(bvh.channels, 1)) <=
                static_cast<double>(text.size()),
            ErrorKind::kParse, source, ": ", frames, " frames of ", bvh.channels,
            " values cannot fit in a file of ", text.size(), " bytes");
  bvh.frames = static_cast<Index>(frames);
  bvh.values.reserve(static_cast<std::size_t>(bvh.frames * bvh.channels));  // not zeroed first
  for (Index f = 0; f < bvh.frames; ++f) {
    for (Index k = 0; k < bvh.channels; ++k) {
      if (lex.at_end()) {
        lex.fail(detail::concat("expected ", bvh.channels, " values for frame ", f + 1, " of ",
                                bvh.frames, ", got ", k, " (the file ends early)"));
      }
      bvh.values.push_back(lex.number("a channel value"));
    }
  }
  if (!lex.at_end())
    bvh.warnings.push_back(
        detail::concat(source, ":", lex.line(), ": values after the last frame ignored"));
  return bvh;
}

Bvh read_bvh(const std::filesystem::path& path) {
  // The text is parsed where the page cache has it (a 10-minute capture is ~50 MB; copying it
  // first cost as much as parsing it).
  const std::string name = path.string();
  const int fd = ::open(name.c_str(), O_RDONLY | O_CLOEXEC);
  ERD_CHECK(fd >= 0, errno == ENOENT ? ErrorKind::kNotFound : ErrorKind::kIo, name,
            errno == ENOENT ? ": no such file" : ": cannot open");
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw Error(ErrorKind::kIo, name + ": not a regular file");
  }
  const auto size = static_cast<std::size_t>(st.st_size);
  if (size == 0) {
    ::close(fd);
    return parse_bvh({}, name);
  }
  void* map = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
  ::close(fd);
  ERD_CHECK(map != MAP_FAILED, ErrorKind::kIo, name, ": cannot map");
  struct Unmap {
    void* p;
    std::size_t n;
    ~Unmap() { ::munmap(p, n); }
  } unmap{map, size};
  return parse_bvh(std::string_view(static_cast<const char*>(map), size), name);
}

std::string format_bvh(const Bvh& bvh) {
  // Written with 7 decimals (docs/spec/formats.md 2.6): anything shorter than a microsecond, which
  // no capture system records, would come back as 0 and not read again.
  ERD_CHECK(bvh.frame_time >= 1e-6, ErrorKind::kInvalidArgument, "BVH: frame time ", bvh.frame_time,
            " s is below the 1e-6 s the writer's 7 decimals can express");
  ERD_CHECK(bvh.frames >= 1 && !bvh.nodes.empty(), ErrorKind::kInvalidArgument,
            "BVH: needs a root and at least 1 frame");
  ERD_CHECK(static_cast<Index>(bvh.values.size()) == bvh.frames * bvh.channels, ErrorKind::kShape,
            "BVH: ", bvh.values.size(), " values for ", bvh.frames, " frames of ", bvh.channels);
  std::vector<std::string> seen;
  for (const auto& n : bvh.nodes) {
    if (n.end_site) continue;
    ERD_CHECK(valid_name(n.name), ErrorKind::kInvalidArgument, "BVH: joint name \"", n.name,
              "\" is not [A-Za-z][A-Za-z0-9_]* under 64 bytes");
    ERD_CHECK(std::find(seen.begin(), seen.end(), n.name) == seen.end(),
              ErrorKind::kInvalidArgument, "BVH: duplicate joint name ", n.name);
    seen.push_back(n.name);
  }
  std::string out = "HIERARCHY\n";
  // Depth-first: nodes are stored in file order, so a stack of open nodes closes braces.
  std::vector<Index> open;
  auto indent = [&](std::size_t depth) { out.append(depth, '\t'); };
  for (Index i = 0; i < static_cast<Index>(bvh.nodes.size()); ++i) {
    const BvhNode& n = bvh.nodes[i];
    while (!open.empty() && open.back() != n.parent) {
      open.pop_back();
      indent(open.size());
      out += "}\n";
    }
    indent(open.size());
    out += n.end_site ? "End Site\n" : (n.parent < 0 ? "ROOT " : "JOINT ") + n.name + "\n";
    indent(open.size());
    out += "{\n";
    indent(open.size() + 1);
    out += "OFFSET";
    for (int c = 0; c < 3; ++c) {
      out += ' ';
      append_fixed(out, n.offset[c], 6);
    }
    out += "\n";
    if (!n.end_site) {
      indent(open.size() + 1);
      out += "CHANNELS " + std::to_string(n.channels.size());
      for (BvhChannel c : n.channels) out += std::string(" ") + channel_name(c);
      out += "\n";
    }
    open.push_back(i);
    if (n.end_site) {
      open.pop_back();
      indent(open.size());
      out += "}\n";
    }
  }
  while (!open.empty()) {
    open.pop_back();
    indent(open.size());
    out += "}\n";
  }
  out += "MOTION\nFrames: " + std::to_string(bvh.frames) + "\nFrame Time: ";
  append_fixed(out, bvh.frame_time, 7);
  out += "\n";
  for (Index f = 0; f < bvh.frames; ++f) {
    for (Index k = 0; k < bvh.channels; ++k) {
      if (k) out += ' ';
      append_fixed(out, bvh.value(f, k), 6);
    }
    out += "\n";
  }
  return out;
}

std::vector<Eigen::Vector3d> bvh_positions(const Bvh& bvh, Index frame) {
  ERD_CHECK(frame >= 0 && frame < bvh.frames, ErrorKind::kInvalidArgument, "BVH: frame ", frame,
            " outside [0, ", bvh.frames, ")");
  const auto n = bvh.nodes.size();
  std::vector<Eigen::Matrix3d> rot(n);
  std::vector<Eigen::Vector3d> pos(n);
  for (std::size_t i = 0; i < n; ++i) {
    const BvhNode& node = bvh.nodes[i];
    Eigen::Vector3d t = node.offset;
    Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
    bool positioned = false;
    for (std::size_t c = 0; c < node.channels.size(); ++c) {
      const double v = bvh.value(frame, node.first_value + static_cast<Index>(c));
      switch (node.channels[c]) {
        case BvhChannel::kXposition:
        case BvhChannel::kYposition:
        case BvhChannel::kZposition:
          if (!positioned) t = Eigen::Vector3d::Zero();  // position channels replace the offset
          positioned = true;
          t[static_cast<int>(node.channels[c])] = v;
          break;
        default:
          r = r * axis_rotation(node.channels[c], v);
      }
    }
    if (node.parent < 0) {
      rot[i] = r;
      pos[i] = t;
    } else {
      const auto p = static_cast<std::size_t>(node.parent);
      pos[i] = pos[p] + rot[p] * t;
      rot[i] = rot[p] * r;
    }
  }
  return pos;
}

}  // namespace erd::io
