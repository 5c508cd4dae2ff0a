#include "erd/train/pose_training.h"

#include <algorithm>
#include <cmath>

#include "erd/core/error.h"
#include "erd/core/parallel.h"
#include "erd/io/json.h"
#include "erd/io/safetensors.h"
#include "erd/train/model_file.h"

namespace erd::train {
namespace {

using io::JsonValue;

std::string model_config_json(const models::TwoScalePoseCnn& m) {
  return io::to_json(
      JsonValue::object({{"joints", JsonValue::integer(m.fine().config().joints)},
                         {"input", JsonValue::integer(m.fine().config().input)},
                         {"channels", conv_channels_json(m.fine().config().channels)}}));
}

std::string train_config_json(const PoseTrainConfig& t) {
  JsonValue::Object members = run_members_json(t);
  members.insert(members.end(), {{"clip", JsonValue::number(t.clip)},
                                 {"jitter", JsonValue::number(t.jitter)},
                                 {"holdout_subject", JsonValue::integer(t.holdout_subject)},
                                 {"holdout_clips", JsonValue::integer(t.holdout_clips)},
                                 {"holdout_steps", JsonValue::integer(t.holdout_steps)}});
  // Files of a run on all the data and from its own initialisation keep their old form.
  if (t.pool > 0) {
    members.emplace_back("pool", JsonValue::integer(t.pool));
    members.emplace_back("pool_frames", JsonValue::integer(t.pool_frames));
  }
  if (!t.init.empty()) members.emplace_back("init", JsonValue::string(t.init));
  return io::to_json(JsonValue::object(std::move(members)));
}

PoseTrainConfig train_config_from(const std::string& json, const std::string& source) {
  const JsonValue v = io::parse_json(json, source);
  const io::JsonReader r(v, source);
  PoseTrainConfig t;
  read_run_members(r, t);
  t.clip = r.number("clip");
  t.jitter = r.number("jitter");
  if (r.has("holdout_subject")) {  // absent in files from before held-out selection
    t.holdout_subject = static_cast<int>(r.index("holdout_subject"));
    t.holdout_clips = r.index("holdout_clips");
    t.holdout_steps = r.index("holdout_steps");
  }
  ERD_CHECK(t.holdout_subject <= 100, ErrorKind::kParse, source, ": holdout_subject ",
            t.holdout_subject, " out of range");
  if (r.has("pool")) {  // written by runs on a small-data pool only
    t.pool = r.index("pool");
    t.pool_frames = r.index("pool_frames");
    ERD_CHECK(t.pool <= 1000000 && t.pool_frames >= 1, ErrorKind::kParse, source, ": pool ", t.pool,
              " or pool_frames ", t.pool_frames, " out of range");
  }
  t.init = r.string_or("init", t.init);
  return t;
}

}  // namespace

PoseTrainer::PoseTrainer(models::TwoScalePoseCnn& model, const VideoData& data,
                         PoseTrainConfig config)
    : model_(model), data_(data), config_(std::move(config)) {
  ERD_CHECK(config_.batch >= 1 && data_.sequences() > 0, ErrorKind::kInvalidArgument,
            "pose training: needs a batch and sequences");
  const Index S = model_.fine().config().input, K = model_.fine().config().joints,
              G = model_.grid();
  fine_.assign(static_cast<std::size_t>(config_.batch * 3 * S * S), 0.0f);
  coarse_.assign(fine_.size() / 4, 0.0f);
  maps_.assign(static_cast<std::size_t>(config_.batch * K * G * G), 0.0f);
  if (config_.pool > 0)
    pool_ = small_data_videos(data_, config_.pool, config_.pool_frames, config_.seed);
}

void PoseTrainer::restore(long long iteration, nn::Adam adam) {
  iteration_ = iteration;
  adam_ = std::move(adam);
}

std::vector<CropPick> PoseTrainer::picks(long long iteration) const {
  std::vector<CropPick> picks;
  Rng rng = Rng(config_.seed, static_cast<std::uint64_t>(iteration) + 1).split("pose-batch");
  for (Index b = 0; b < config_.batch; ++b) {
    if (!pool_.empty()) {  // a frame of one of the small-data videos, seen by its camera
      const ClipPick& v = pool_[static_cast<std::size_t>(rng.below(pool_.size()))];
      const Index t =
          v.start + static_cast<Index>(rng.below(static_cast<std::uint64_t>(config_.pool_frames)));
      picks.push_back({v.sequence, t, v.camera});
      continue;
    }
    const Index s = static_cast<Index>(rng.below(static_cast<std::uint64_t>(data_.sequences())));
    const int camera = 1 + static_cast<int>(rng.below(4));
    const Index t = static_cast<Index>(rng.below(static_cast<std::uint64_t>(data_.frames(s))));
    picks.push_back({s, t, camera});
  }
  return picks;
}

ClipScore PoseTrainer::score(const VideoClipSet& set) {
  const Index N = set.clips * set.steps, S = model_.fine().config().input;
  const Index K = model_.fine().config().joints, G = model_.grid();
  double loss = 0.0;
  Index hits = 0;
  for (Index first = 0; first < N; first += config_.batch) {
    const Index n = std::min<Index>(config_.batch, N - first);
    const float* maps = model_.forward(set.fine.data() + first * 3 * S * S,
                                       set.coarse.data() + first * 3 * (S / 2) * (S / 2), n);
    loss += model_.loss(set.maps.data() + first * K * G * G) * static_cast<double>(n);
    hits += pck_hits(maps, set, first, n, G, kSelectionRadius);
  }
  return {loss / static_cast<double>(N), static_cast<double>(hits) / static_cast<double>(N * K)};
}

PoseStepReport PoseTrainer::step() {
  const Index B = config_.batch, S = model_.fine().config().input;
  const Index K = model_.fine().config().joints, G = model_.grid();
  const std::vector<CropPick> picks = this->picks(iteration_);
  const RenderSpec spec{S, config_.jitter, G};
  core::parallel_for(B, [&](Index b) {
    const CropPick& p = picks[static_cast<std::size_t>(b)];
    data_.render(p.sequence, p.camera, p.frame, spec, fine_.data() + b * 3 * S * S,
                 coarse_.data() + b * 3 * (S / 2) * (S / 2), maps_.data() + b * K * G * G);
  });
  auto& ps = model_.params();
  ps.zero_grads();
  model_.forward(fine_.data(), coarse_.data(), B);
  const double loss = model_.loss(maps_.data());
  model_.backward();
  const double norm = nn::clip_global_norm(ps.grads(), config_.clip);
  ERD_CHECK(std::isfinite(loss) && std::isfinite(norm), ErrorKind::kNumeric, "pose iteration ",
            iteration_ + 1, ": the loss or the gradient is not finite");
  const double lr = config_.lr.at(iteration_);
  adam_.step(ps.params(), ps.grads(), lr);
  ++iteration_;
  return {iteration_, loss, norm, lr};
}

void save_pose_model(const std::filesystem::path& path, const models::TwoScalePoseCnn& model,
                     const PoseFileExtras& extras) {
  io::Safetensors st = model_file("pose-cnn", model_config_json(model));
  if (!extras.provenance.empty()) st.metadata.emplace_back("erd.provenance", extras.provenance);
  add_param_tensors(st, model.params(), extras.dtype);
  add_adam_checkpoint(st, extras.trainer, model.params(), train_config_json);
  io::write_safetensors(path, st);
}

bool is_pose_model_file(const std::filesystem::path& path) {
  return is_model_file(path, "pose-cnn");
}

PoseFile load_pose_model(const std::filesystem::path& path) {
  return load_pose_model(io::read_safetensors(path), path.string());
}

PoseFile load_pose_model(const io::Safetensors& st, const std::string& source) {
  const std::string what = source + " erd.config";
  const JsonValue c = io::parse_json(model_config(st, "pose-cnn", "a pose model", source), what);
  const io::JsonReader r(c, what);
  const Index joints = r.index("joints");
  const Index input = r.index("input");
  const std::array<Index, 5> channels = conv_channels_from(r.member("channels"));
  ERD_CHECK(joints >= 1 && joints <= 256 && input >= 16 && input <= 4096, ErrorKind::kParse, source,
            ": joints or input out of range");
  // Bound the allocation by what the file holds before building the model.
  ERD_CHECK(two_scale_parameter_bound(joints, channels) <= 2 * stored_float_values(st),
            ErrorKind::kParse, source,
            ": the configuration needs more parameters than the file holds");
  PoseFile out;
  out.model = std::make_unique<models::TwoScalePoseCnn>(joints, input, channels);
  ERD_CHECK(out.model->params().size() <= stored_float_values(st), ErrorKind::kParse, source,
            ": the configuration needs more parameters than the file holds");
  read_param_tensors(st, out.model->params(), source);
  read_adam_checkpoint(st, out.model->params(), source, train_config_from, out);
  return out;
}

Index two_scale_parameter_bound(Index joints, const std::array<Index, 5>& channels) {
  // The kernels of models/pose_cnn.h: 5 x 5 for conv1-2, 3 x 3 for conv3-5, conv6 at most 5 x 5.
  Index n = 0, in = 3;
  for (std::size_t l = 0; l < channels.size(); ++l) {
    const Index k = l < 2 ? 5 : 3;
    n += in * channels[l] * k * k + channels[l];
    in = channels[l];
  }
  return 2 * (n + joints * in * 25 + joints);
}

io::JsonValue conv_channels_json(const std::array<Index, 5>& channels) {
  JsonValue::Array ch;
  for (Index c : channels) ch.push_back(JsonValue::integer(c));
  return JsonValue::array(std::move(ch));
}

std::array<Index, 5> conv_channels_from(const io::JsonReader& v) {
  std::array<Index, 5> channels{};
  const std::vector<io::JsonReader> ch = v.as_array();
  ERD_CHECK(ch.size() == 5, ErrorKind::kParse, v.where(), " must list 5 layers");
  for (std::size_t k = 0; k < 5; ++k) {
    channels[k] = ch[k].as_index();
    ERD_CHECK(channels[k] >= 1 && channels[k] <= 4096, ErrorKind::kParse, ch[k].where(), " is ",
              channels[k], ", expected 1 .. 4096");
  }
  return channels;
}

}  // namespace erd::train
