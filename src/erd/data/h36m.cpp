#include "erd/data/h36m.h"

#include <algorithm>
#include <atomic>
#include <cstdlib>

#include "erd/core/error.h"
#include "erd/core/parallel.h"
#include "erd/data/expmap_reader.h"
#include "erd/kinematics/skeleton.h"

namespace erd::data {

std::string sequence_name(const SequenceId& id) {
  return detail::concat("S", id.subject, "/", id.action, "_", id.subaction);
}

SubjectSplit standard_split() { return {"standard", {1, 6, 7, 8, 9, 11}, {}, {5}}; }
SubjectSplit validation_split() { return {"validate", {1, 6, 7, 8, 9}, {11}, {5}}; }

std::vector<std::string> parse_actions(std::string_view list) {
  std::vector<std::string> out;
  if (list == "all") {
    for (auto a : kH36mActions) out.emplace_back(a);
    return out;
  }
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    const std::string_view name = list.substr(start, comma - start);
    ERD_CHECK(std::find(kH36mActions.begin(), kH36mActions.end(), name) != kH36mActions.end(),
              ErrorKind::kInvalidArgument, "unknown action \"", name,
              "\"; expected \"all\" or a comma-separated list of: walking, eating, smoking, "
              "discussion, directions, greeting, phoning, posing, purchases, sitting, "
              "sittingdown, takingphoto, waiting, walkingdog, walkingtogether");
    if (std::find(out.begin(), out.end(), name) == out.end()) out.emplace_back(name);
    start = comma + 1;
  }
  return out;
}

namespace {
std::vector<std::filesystem::path> data_dir_candidates(const std::optional<std::string>& flag) {
  if (flag) return {*flag};  // an explicit flag is never silently replaced by a default
  std::vector<std::filesystem::path> out;
  if (const char* env = std::getenv("ERD_DATA"); env && *env) return {env};
  out.emplace_back("../shared/data/h3.6m/dataset");
  return out;
}
}  // namespace

std::optional<std::filesystem::path> find_data_dir(const std::optional<std::string>& flag) {
  for (const auto& c : data_dir_candidates(flag)) {
    if (std::filesystem::is_directory(c)) return c;
  }
  return std::nullopt;
}

std::filesystem::path resolve_data_dir(const std::optional<std::string>& flag) {
  if (auto dir = find_data_dir(flag)) return *dir;
  std::string looked;
  for (const auto& c : data_dir_candidates(flag)) looked += " " + c.string();
  throw Error(
      ErrorKind::kNotFound,
      detail::concat("Human3.6M data directory not found (looked at:", looked,
                     "); pass --data DIR or set ERD_DATA to the folder holding S1 ... S11"));
}

H36mDataset::H36mDataset(std::filesystem::path root) : root_(std::move(root)) {
  ERD_CHECK(std::filesystem::is_directory(root_), ErrorKind::kNotFound, root_.string(),
            ": not a directory; expected the Human3.6M exp-map folder holding S1 ... S11");
}

std::optional<std::filesystem::path> H36mDataset::file(const SequenceId& id) const {
  const std::filesystem::path base = root_ / detail::concat("S", id.subject) /
                                     detail::concat(id.action, "_", id.subaction, ".txt");
  if (std::filesystem::is_regular_file(base)) return base;
  std::filesystem::path zst = base;
  zst += ".zst";
  if (std::filesystem::is_regular_file(zst)) return zst;
  return std::nullopt;
}

std::vector<SequenceId> H36mDataset::sequences(const std::vector<int>& subjects,
                                               const std::vector<std::string>& actions) {
  std::vector<SequenceId> out;
  for (int s : subjects) {
    for (const auto& a : actions) {
      for (int sub = 1; sub <= 2; ++sub) out.push_back({s, a, sub});
    }
  }
  return out;
}

std::vector<SequenceId> H36mDataset::missing(const std::vector<SequenceId>& ids) const {
  std::vector<SequenceId> out;
  for (const auto& id : ids) {
    if (!has(id)) out.push_back(id);
  }
  return out;
}

Motion H36mDataset::load(const SequenceId& id) const {
  const auto path = file(id);
  ERD_CHECK(path.has_value(), ErrorKind::kNotFound, sequence_name(id), ": file missing (neither ",
            (root_ / detail::concat("S", id.subject) /
             (id.action + "_" + std::to_string(id.subaction) + ".txt"))
                .string(),
            " nor its .zst exists)");
  return Motion{read_expmap_file(*path, kinematics::kH36mDims), kH36mFps,
                &kinematics::h36m_skeleton(), sequence_name(id)};
}

std::vector<Motion> H36mDataset::load_all(const std::vector<SequenceId>& ids,
                                          ProgressSink& progress) const {
  std::vector<Motion> out(ids.size());
  std::atomic<Index> done{0};
  progress.begin("reading", static_cast<Index>(ids.size()));
  core::parallel_for(static_cast<Index>(ids.size()), [&](Index i) {
    out[static_cast<std::size_t>(i)] = load(ids[static_cast<std::size_t>(i)]);
    progress.advance(++done);
  });
  progress.end();
  return out;
}

std::vector<std::size_t> find_duplicates(const std::vector<Motion>& train,
                                         const std::vector<Motion>& test) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < train.size(); ++i) {
    for (const auto& t : test) {
      if (train[i].frames == t.frames) {
        out.push_back(i);
        break;
      }
    }
  }
  return out;
}

const std::vector<SequenceId>& known_test_duplicates() {
  static const std::vector<SequenceId> kList = {{6, "posing", 1},
                                                {6, "posing", 2},
                                                {8, "smoking", 1},
                                                {8, "smoking", 2},
                                                {11, "sittingdown", 2}};
  return kList;
}

}  // namespace erd::data
