#include "erd/train/run_log.h"

#include <charconv>
#include <cstdio>
#include <string>
#include <string_view>

#include "erd/core/dist.h"
#include "erd/core/error.h"
#include "erd/data/expmap_reader.h"
#include "erd/io/atomic_file.h"

namespace erd::train {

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
    if (header ||
        (ec == std::errc() && end < line.data() + line.size() && *end == ',' && first <= last))
      kept.append(line).push_back('\n');
    header = false;
    pos = nl + 1;
  }
  io::write_file_atomic(path, kept);
}

std::ofstream open_run_log(const std::filesystem::path& out, const std::filesystem::path& name,
                           bool resumed, long long iteration, const std::string& header) {
  namespace fs = std::filesystem;
  fs::create_directories(out);
  std::ofstream log;
  if (dist::rank() != 0) return log;
  const bool fresh = !resumed || !fs::exists(out / name);
  if (!fresh) trim_log(out / name, iteration);
  log.open(out / name, fresh ? std::ios::trunc : std::ios::app);
  if (fresh) log << header << "\n";
  return log;
}

namespace {

constexpr const char* kHoldoutHeader = "iteration,action,80,160,320,400,560,1000";

std::vector<std::string_view> split_commas(std::string_view line) {
  std::vector<std::string_view> cells;
  std::size_t pos = 0;
  while (true) {
    const std::size_t comma = line.find(',', pos);
    cells.push_back(line.substr(pos, comma == std::string_view::npos ? comma : comma - pos));
    if (comma == std::string_view::npos) return cells;
    pos = comma + 1;
  }
}

template <typename T>
bool parse_cell(std::string_view cell, T& value) {
  const auto [end, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), value);
  return ec == std::errc() && end == cell.data() + cell.size();
}

}  // namespace

double HoldoutLog::score(const std::vector<std::vector<double>>& horizon_errors) {
  ERD_CHECK(!horizon_errors.empty(), ErrorKind::kInvalidArgument, "holdout score: no actions");
  double sum = 0.0;
  for (const auto& e : horizon_errors) {
    double a = 0.0;
    for (double v : e) a += v;
    sum += a / static_cast<double>(e.size());
  }
  return sum / static_cast<double>(horizon_errors.size());
}

void HoldoutLog::note(long long iteration, double s) {
  last_ = iteration;
  last_score_ = s;
  if (s < best_score_) {
    best_score_ = s;
    best_iteration_ = iteration;
  }
}

HoldoutLog::HoldoutLog(const std::filesystem::path& path, std::optional<long long> resume_at,
                       long long patience, bool write)
    : patience_(patience) {
  namespace fs = std::filesystem;
  const bool fresh = !resume_at || !fs::exists(path);
  // The rows after the checkpoint are validated again, so the writer cuts them (and a row
  // the kill left half-written) before it appends; otherwise they would stand twice.
  if (!fresh && write) trim_log(path, *resume_at);
  if (!fresh) {
    const std::string text = data::read_text_file(path);
    std::size_t pos = 0;
    long long line_no = 0, group = -1;
    std::vector<std::vector<double>> errors;
    while (pos < text.size()) {
      const std::size_t nl = text.find('\n', pos);
      if (nl == std::string::npos) break;  // trim_log has cut any partial row
      const std::string_view line(text.data() + pos, nl - pos);
      pos = nl + 1;
      if (++line_no == 1) continue;  // the header
      const auto cells = split_commas(line);
      long long iteration = 0;
      std::vector<double> e(cells.size() > 2 ? cells.size() - 2 : 0);
      bool ok = cells.size() == 8 && parse_cell(cells[0], iteration) && !cells[1].empty();
      for (std::size_t k = 0; ok && k < e.size(); ++k) ok = parse_cell(cells[k + 2], e[k]);
      ERD_CHECK(ok, ErrorKind::kParse, path.string(), ":", line_no, ": expected ", kHoldoutHeader,
                " (an iteration, an action and six errors), got '", line, "'");
      if (iteration > *resume_at) break;  // logged after the checkpoint: done again
      if (iteration != group && !errors.empty()) {
        note(group, score(errors));
        errors.clear();
      }
      group = iteration;
      errors.push_back(std::move(e));
    }
    if (!errors.empty()) note(group, score(errors));
  }
  if (!write) return;
  out_.open(path, fresh ? std::ios::trunc : std::ios::app);
  ERD_CHECK(out_.good(), ErrorKind::kIo, path.string(), ": cannot open for writing");
  if (fresh) out_ << kHoldoutHeader << "\n";
}

HoldoutLog::Validation HoldoutLog::measure(const std::vector<ActionErrors>& results) {
  Validation v;
  for (const auto& r : results) {
    ERD_CHECK(r.errors.size() == 6, ErrorKind::kInvalidArgument, "holdout score of ", r.action,
              ": ", r.errors.size(), " errors, expected one at each of the six standard horizons");
    v.actions.push_back(r.action);
    v.errors.push_back(r.errors);
  }
  v.score = score(v.errors);
  return v;
}

void HoldoutLog::record(long long iteration, const Validation& validation) {
  for (std::size_t a = 0; a < validation.actions.size(); ++a) {
    out_ << iteration << "," << validation.actions[a];
    for (double v : validation.errors[a]) {
      char cell[32];
      std::snprintf(cell, sizeof cell, ",%.17g", v);
      out_ << cell;
    }
    out_ << "\n";
  }
  out_.flush();
  ERD_CHECK(!out_.is_open() || out_.good(), ErrorKind::kIo, "holdout log: a write failed");
  note(iteration, validation.score);
}

}  // namespace erd::train
