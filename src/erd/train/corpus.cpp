#include "erd/train/corpus.h"

#include <fnmatch.h>

#include <algorithm>
#include <cmath>

#include "erd/core/error.h"
#include "erd/data/expmap_reader.h"
#include "erd/data/normalization.h"
#include "erd/io/bvh.h"
#include "erd/io/bvh_motion.h"
#include "erd/io/motion_store.h"

namespace erd::train {
namespace {

namespace fs = std::filesystem;

enum class Kind { kBvh, kExpmap, kOther };

Kind kind_of(const fs::path& p) {
  std::string name = p.filename().string();
  std::transform(name.begin(), name.end(), name.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (name.ends_with(".bvh")) return Kind::kBvh;
  if (name.ends_with(".txt") || name.ends_with(".txt.zst")) return Kind::kExpmap;
  return Kind::kOther;
}

struct Found {
  fs::path path;
  std::string relative;  // to the input it was found under, '/'-separated
};

std::vector<Found> find_files(const std::vector<fs::path>& inputs) {
  std::vector<Found> out;
  for (const fs::path& in : inputs) {
    ERD_CHECK(fs::exists(in), ErrorKind::kNotFound, in.string(), ": no such file or folder");
    if (fs::is_regular_file(in)) {
      out.push_back({in, in.filename().generic_string()});
      continue;
    }
    for (const auto& e : fs::recursive_directory_iterator(in)) {
      if (e.is_regular_file() && kind_of(e.path()) != Kind::kOther)
        out.push_back({e.path(), fs::relative(e.path(), in).generic_string()});
    }
  }
  std::sort(out.begin(), out.end(),
            [](const Found& a, const Found& b) { return a.relative < b.relative; });
  return out;
}

std::string stream_name(const std::string& relative) {
  std::string n = relative;
  for (const char* ext : {".txt.zst", ".txt", ".bvh", ".BVH"}) {
    if (n.ends_with(ext)) {
      n.resize(n.size() - std::string_view(ext).size());
      break;
    }
  }
  return n;
}

// The skeleton every later file must share: names and parents, End Sites included.
bool same_hierarchy(const io::Bvh& a, const io::Bvh& b) {
  if (a.nodes.size() != b.nodes.size()) return false;
  for (std::size_t i = 0; i < a.nodes.size(); ++i) {
    if (a.nodes[i].name != b.nodes[i].name || a.nodes[i].parent != b.nodes[i].parent ||
        a.nodes[i].end_site != b.nodes[i].end_site)
      return false;
  }
  return true;
}

// The hierarchy of `bvh` with one frame of rest values (zero channels, the root at its
// offset), as the store keeps it.
std::string rest_bvh(const io::Bvh& bvh) {
  io::Bvh rest = bvh;
  rest.frames = 1;
  rest.values.assign(static_cast<std::size_t>(rest.channels), 0.0);
  rest.warnings.clear();
  return io::format_bvh(rest);
}

}  // namespace

CorpusSummary build_corpus(const CorpusOptions& options, ProgressSink& progress) {
  ERD_CHECK(!options.inputs.empty(), ErrorKind::kInvalidArgument, "dataset: no input given");
  ERD_CHECK(options.fps >= 0 && options.expmap_fps > 0 && options.scale > 0,
            ErrorKind::kInvalidArgument, "dataset: rates and scale must be positive");
  const std::vector<Found> files = find_files(options.inputs);
  ERD_CHECK(!files.empty(), ErrorKind::kNotFound,
            "dataset: no .bvh, .txt or .txt.zst files under the inputs");
  const Kind kind = kind_of(files.front().path);
  for (const Found& f : files)
    ERD_CHECK(kind_of(f.path) == kind, ErrorKind::kInvalidArgument, "dataset: ", f.path.string(),
              " is ", kind_of(f.path) == Kind::kBvh ? "BVH" : "exp-map text", " but ",
              files.front().path.string(), " is not; one data set holds one kind of file");

  CorpusSummary summary;
  std::unique_ptr<io::MotionStoreWriter> writer;
  std::optional<io::Bvh> reference;
  data::RunningMoments moments;
  Index step = 1;  // exp-map thinning
  progress.begin("files", static_cast<Index>(files.size()));
  for (std::size_t i = 0; i < files.size(); ++i) {
    const Found& f = files[i];
    Frames frames;
    std::string skeleton;
    if (kind == Kind::kBvh) {
      io::Bvh bvh = io::read_bvh(f.path);
      if (!reference) {
        reference = bvh;
        skeleton = rest_bvh(bvh);
      } else {
        ERD_CHECK(same_hierarchy(*reference, bvh), ErrorKind::kInvalidArgument, f.path.string(),
                  ": its joints differ from those of ", files.front().path.string(),
                  " (a data set has one skeleton: the same joint names and parents)");
      }
      if (summary.fps == 0.0) {
        summary.fps =
            options.fps > 0 ? options.fps : io::bvh_to_motion(bvh, {0.0, options.scale}).fps;
      }
      frames = io::bvh_to_motion(bvh, {summary.fps, options.scale}).frames;
    } else {
      if (summary.fps == 0.0) {
        summary.fps = options.fps > 0 ? options.fps : options.expmap_fps;
        const double ratio = options.expmap_fps / summary.fps;
        step = static_cast<Index>(std::llround(ratio));
        ERD_CHECK(step >= 1 && std::abs(ratio - static_cast<double>(step)) < 1e-9,
                  ErrorKind::kInvalidArgument, "dataset: exp-map files at ", options.expmap_fps,
                  " fps can be thinned to ", options.expmap_fps, "/N fps only, not ", summary.fps);
      }
      Frames raw = data::read_expmap_file(f.path, writer ? summary.dims : -1);
      frames = Frames((raw.rows() + step - 1) / step, raw.cols());
      for (Index r = 0; r < frames.rows(); ++r) {
        const auto src = raw.row(r * step);
        std::copy(src.begin(), src.end(), frames.row(r).begin());
      }
    }
    if (!writer) {
      summary.dims = frames.cols();
      writer = std::make_unique<io::MotionStoreWriter>(
          options.out, io::StoreInfo{summary.fps, summary.dims, skeleton});
    }
    if (frames.rows() < 2) {
      summary.skipped.push_back(f.relative);
      progress.advance(static_cast<Index>(i + 1));
      continue;
    }
    const bool test = std::any_of(options.test.begin(), options.test.end(), [&](const auto& g) {
      return ::fnmatch(g.c_str(), f.relative.c_str(), 0) == 0;
    });
    if (test) {
      ++summary.test_files;
      summary.test_frames += frames.rows();
    } else {
      ++summary.train_files;
      summary.train_frames += frames.rows();
      moments.add(frames);
    }
    writer->add({stream_name(f.relative), f.relative,
                 test ? io::StoreSplit::kTest : io::StoreSplit::kTrain, 0, 0},
                frames);
    progress.advance(static_cast<Index>(i + 1));
  }
  progress.end();
  ERD_CHECK(summary.train_files > 0, ErrorKind::kInvalidArgument,
            "dataset: every file matches --test; nothing is left to train on");
  writer->finish(moments.mean(), moments.std());
  return summary;
}

}  // namespace erd::train
