#include "erd/cli/run_log.h"

#include <charconv>
#include <string>
#include <string_view>

#include "erd/data/expmap_reader.h"
#include "erd/io/atomic_file.h"

namespace erd::cli {

void trim_log(const std::filesystem::path& path, long long last) {
  namespace fs = std::filesystem;
  if (!fs::exists(path)) return;
  const std::string text = data::read_text_file(path);
  std::string kept;
  std::size_t pos = 0;
  bool header = true;
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) break;  // a cut last row
    const std::string_view line(text.data() + pos, nl - pos);
    long long first = 0;
    const auto [end, ec] = std::from_chars(line.data(), line.data() + line.size(), first);
    if (header || (ec == std::errc() && end < line.data() + line.size() && *end == ',' &&
                   first <= last))
      kept.append(line).push_back('\n');
    header = false;
    pos = nl + 1;
  }
  io::write_file_atomic(path, kept);
}

}  // namespace erd::cli
