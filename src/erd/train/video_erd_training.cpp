#include "erd/train/video_erd_training.h"

#include <cmath>

#include "erd/core/error.h"
#include "erd/core/parallel.h"
#include "erd/io/json.h"
#include "erd/io/safetensors.h"
#include "erd/train/model_file.h"
#include "erd/train/pose_training.h"

namespace erd::train {
namespace {

using io::JsonValue;

std::string model_config_json(const models::VideoErd& m, Index ahead) {
  const models::VideoErdConfig& c = m.config();
  return io::to_json(JsonValue::object({{"joints", JsonValue::integer(c.joints)},
                                        {"input", JsonValue::integer(c.input)},
                                        {"channels", conv_channels_json(c.channels)},
                                        {"hidden", JsonValue::integer(c.hidden)},
                                        {"decoder", JsonValue::integer(c.decoder)},
                                        {"ahead", JsonValue::integer(ahead)},
                                        {"head", JsonValue::boolean(c.head)},
                                        {"reduce", JsonValue::integer(c.reduce)},
                                        {"no_context", JsonValue::boolean(c.no_context)}}));
}

// The architecture in words, for the errors of a labeller that does not fit the run.
std::string describe(const models::VideoErdConfig& c) {
  std::string channels;
  for (Index ch : c.channels) channels += (channels.empty() ? "" : " ") + std::to_string(ch);
  return "input " + std::to_string(c.input) + ", channels " + channels + ", hidden " +
         std::to_string(c.hidden) + ", decoder " + std::to_string(c.decoder) +
         (c.head ? ", head" : ", no head") + ", reduce " + std::to_string(c.reduce) +
         (c.no_context ? ", no context" : ", context");
}

std::string train_config_json(const VideoErdTrainConfig& t) {
  JsonValue::Object members = run_members_json(t);
  members.insert(members.end(), {{"steps", JsonValue::integer(t.steps)},
                                 {"ahead", JsonValue::integer(t.ahead)},
                                 {"clip", JsonValue::number(t.clip)},
                                 {"jitter", JsonValue::number(t.jitter)},
                                 {"init", JsonValue::string(t.init)},
                                 {"pool", JsonValue::integer(t.pool)},
                                 {"pool_frames", JsonValue::integer(t.pool_frames)},
                                 {"freeze_encoder", JsonValue::integer(t.freeze_encoder)},
                                 {"encoder_lr_scale", JsonValue::number(t.encoder_lr_scale)},
                                 {"holdout_subject", JsonValue::integer(t.holdout_subject)},
                                 {"holdout_clips", JsonValue::integer(t.holdout_clips)}});
  return io::to_json(JsonValue::object(std::move(members)));
}

VideoErdTrainConfig train_config_from(const std::string& json, const std::string& source) {
  const JsonValue v = io::parse_json(json, source);
  const io::JsonReader r(v, source);
  VideoErdTrainConfig t;
  read_run_members(r, t);
  t.steps = r.index("steps");
  t.ahead = r.index("ahead");
  t.clip = r.number("clip");
  t.jitter = r.number("jitter");
  t.init = r.string("init");
  if (r.has("pool")) {  // files written before the small-data setting have neither
    t.pool = r.index("pool");
    t.pool_frames = r.index("pool_frames");
  }
  // Nor these, from before the recipe options and held-out selection.
  if (r.has("freeze_encoder")) {
    t.freeze_encoder = r.index("freeze_encoder");
    t.encoder_lr_scale = r.number("encoder_lr_scale");
    t.holdout_subject = static_cast<int>(r.index("holdout_subject"));
    t.holdout_clips = r.index("holdout_clips");
  }
  ERD_CHECK(t.batch >= 1 && t.steps >= 1 && t.ahead <= 1000 && t.pool <= 1000000 &&
                (t.pool == 0 || t.pool_frames >= t.steps + t.ahead) && t.encoder_lr_scale >= 0.0 &&
                t.holdout_subject <= 100,
            ErrorKind::kParse, source,
            ": batch, steps, ahead, pool, encoder_lr_scale or holdout_subject out of range");
  return t;
}

}  // namespace

VideoErdTrainer::VideoErdTrainer(models::VideoErd& model, const VideoData& data,
                                 VideoErdTrainConfig config)
    : model_(model), data_(data), config_(std::move(config)) {
  ERD_CHECK(config_.batch >= 1 && config_.steps >= 1 && config_.ahead >= 0 && data_.sequences() > 0,
            ErrorKind::kInvalidArgument, "video erd training: needs clips, steps and sequences");
  for (Index s = 0; s < data_.sequences(); ++s)
    ERD_CHECK(data_.frames(s) >= config_.steps + config_.ahead, ErrorKind::kInvalidArgument,
              data_.name(s), " has ", data_.frames(s), " frames, fewer than a clip of ",
              config_.steps + config_.ahead);
  const Index N = config_.batch * config_.steps, S = model_.config().input, G = model_.grid();
  fine_.assign(static_cast<std::size_t>(N * 3 * S * S), 0.0f);
  coarse_.assign(fine_.size() / 4, 0.0f);
  maps_.assign(static_cast<std::size_t>(N * model_.config().joints * G * G), 0.0f);
  ERD_CHECK(config_.freeze_encoder >= 0 && config_.encoder_lr_scale >= 0.0,
            ErrorKind::kInvalidArgument, "video erd training: freeze_encoder ",
            config_.freeze_encoder, " and encoder_lr_scale ", config_.encoder_lr_scale,
            ", expected both >= 0");
  encoder_ = model_.encoder_ranges();
  if (config_.pool > 0) {
    const Index F = config_.pool_frames;
    ERD_CHECK(F >= config_.steps + config_.ahead, ErrorKind::kInvalidArgument,
              "video erd training: videos of ", F, " frames cannot hold clips of ",
              config_.steps + config_.ahead);
    pool_ = small_data_videos(data_, config_.pool, F, config_.seed);
  }
}

void VideoErdTrainer::restore(long long iteration, nn::Adam adam) {
  iteration_ = iteration;
  adam_ = std::move(adam);
}

std::vector<ClipPick> VideoErdTrainer::picks(long long iteration) const {
  const Index B = config_.batch, T = config_.steps;
  std::vector<ClipPick> picks;
  Rng rng = Rng(config_.seed, static_cast<std::uint64_t>(iteration) + 1).split("video-erd-batch");
  for (Index b = 0; b < B; ++b) {
    if (!pool_.empty()) {  // a clip of one of the small-data videos
      ClipPick p = pool_[static_cast<std::size_t>(rng.below(pool_.size()))];
      p.start += static_cast<Index>(
          rng.below(static_cast<std::uint64_t>(config_.pool_frames - T - config_.ahead + 1)));
      picks.push_back(p);
      continue;
    }
    const Index s = static_cast<Index>(rng.below(static_cast<std::uint64_t>(data_.sequences())));
    const int camera = 1 + static_cast<int>(rng.below(4));
    const auto room = static_cast<std::uint64_t>(data_.frames(s) - T - config_.ahead + 1);
    picks.push_back({s, static_cast<Index>(rng.below(room)), camera});
  }
  return picks;
}

VideoErdStepReport VideoErdTrainer::step() {
  const Index B = config_.batch, T = config_.steps;
  RenderSpec spec{model_.config().input, config_.jitter, model_.grid()};
  spec.smooth_jitter = true;
  render_clips(data_, picks(iteration_), T, config_.ahead, spec, fine_.data(), coarse_.data(),
               maps_.data());
  auto& ps = model_.params();
  ps.zero_grads();
  model_.forward(fine_.data(), coarse_.data(), T, B);
  const double loss = model_.loss(maps_.data());
  model_.backward();
  const double norm = nn::clip_global_norm(ps.grads(), config_.clip);
  ERD_CHECK(std::isfinite(loss) && std::isfinite(norm), ErrorKind::kNumeric, "video erd iteration ",
            iteration_ + 1, ": the loss or the gradient is not finite");
  const double lr = config_.lr.at(iteration_);
  // The encoder's rate is `scale` times the new layers'. Adam's step is elementwise, the rate
  // times a function of the element's own moments, so the encoder's step at rate scale * lr
  // is its step at lr times scale: taken as one step and then scaled back, since nn::Adam has
  // one rate. Frozen is scale 0 (the encoder kept to the bit), not a zeroed gradient: its
  // gradient still counts in the clipping norm and its moments keep accumulating, so that
  // --encoder-lr-scale 0 is freezing, and a thawed encoder's first steps are as large as its
  // rate says (from zero moments, Adam's bias correction, near 1 by then, would make them
  // several times larger).
  const double scale = iteration_ < config_.freeze_encoder ? 0.0 : config_.encoder_lr_scale;
  if (scale != 1.0) {
    before_.clear();
    for (const auto& [offset, size] : encoder_)
      before_.insert(before_.end(), ps.params().begin() + offset,
                     ps.params().begin() + offset + size);
  }
  adam_.step(ps.params(), ps.grads(), lr);
  if (scale != 1.0) {
    const auto f = static_cast<float>(scale);
    std::size_t k = 0;
    for (const auto& [offset, size] : encoder_) {
      float* p = ps.params().data() + offset;
      for (Index i = 0; i < size; ++i, ++k)
        p[i] = scale == 0.0 ? before_[k] : before_[k] + f * (p[i] - before_[k]);
    }
  }
  ++iteration_;
  return {iteration_, loss, norm, lr};
}

ClipScore VideoErdTrainer::score(const VideoClipSet& set) {
  const float* maps = model_.forward(set.fine.data(), set.coarse.data(), set.steps, set.clips);
  const double loss = model_.loss(set.maps.data());
  const Index N = set.steps * set.clips;
  const Index hits = pck_hits(maps, set, 0, N, model_.grid(), kSelectionRadius);
  return {loss, static_cast<double>(hits) / static_cast<double>(N * model_.config().joints)};
}

VideoErdStart start_video_erd(models::VideoErdConfig config, const std::string& init,
                              std::uint64_t seed) {
  VideoErdStart out;
  std::optional<PoseFile> pf;
  if (init != "random") {
    const io::Safetensors st = io::read_safetensors(init);
    if (st.meta("erd.model") == "video-erd") {
      const VideoErdFile from = load_video_erd(st, init);
      ERD_CHECK(from.ahead == 0, ErrorKind::kInvalidArgument, init, " is a forecaster (",
                from.ahead,
                " frames ahead); a run starts from a PF, a labeller (0 frames ahead) or random");
      ERD_CHECK(from.model->config() == config, ErrorKind::kInvalidArgument, init,
                " is a labeller of ", describe(from.model->config()), "; the run asks for ",
                describe(config),
                ": its weights are copied whole, so the architecture must be the same");
      out.model = std::make_unique<models::VideoErd>(config);
      out.model->copy_weights(*from.model);
      out.init = "labeller";
      return out;
    }
    pf = load_pose_model(st, init);
    config.input = pf->model->fine().config().input;
    config.channels = pf->model->fine().config().channels;
  }
  out.model = std::make_unique<models::VideoErd>(config);
  Rng rng = Rng(seed).split("init");
  out.model->init(rng);
  if (pf) out.model->copy_encoder(*pf->model);
  out.init = pf ? "pf" : "random";
  return out;
}

void save_video_erd(const std::filesystem::path& path, const models::VideoErd& model,
                    const VideoErdFileExtras& extras) {
  const Index ahead = extras.trainer ? extras.trainer->config().ahead : extras.ahead;
  io::Safetensors st = model_file("video-erd", model_config_json(model, ahead));
  if (!extras.provenance.empty()) st.metadata.emplace_back("erd.provenance", extras.provenance);
  add_param_tensors(st, model.params(), extras.dtype);
  add_adam_checkpoint(st, extras.trainer, model.params(), train_config_json);
  io::write_safetensors(path, st);
}

bool is_video_erd_file(const std::filesystem::path& path) {
  return is_model_file(path, "video-erd");
}

VideoErdFile load_video_erd(const std::filesystem::path& path) {
  return load_video_erd(io::read_safetensors(path), path.string());
}

VideoErdFile load_video_erd(const io::Safetensors& st, const std::string& source) {
  const std::string what = source + " erd.config";
  const JsonValue c = io::parse_json(model_config(st, "video-erd", "a video ERD", source), what);
  const io::JsonReader r(c, what);
  models::VideoErdConfig config;
  config.joints = r.index("joints");
  config.input = r.index("input");
  config.channels = conv_channels_from(r.member("channels"));
  config.hidden = r.index("hidden");
  config.decoder = r.index("decoder");
  if (r.has("reduce")) {  // absent in files from before the option, like no_context
    config.reduce = r.index("reduce");
    config.no_context = r.boolean("no_context");
  }
  config.head = r.boolean_or("head", config.head);  // absent in files from before the option
  VideoErdFile out;
  out.ahead = r.index("ahead");
  ERD_CHECK(
      config.joints >= 1 && config.joints <= 256 && config.input >= 64 && config.input <= 1024 &&
          config.hidden >= 1 && config.hidden <= 65536 && config.decoder >= 1 &&
          config.decoder <= 65536 && out.ahead <= 1000 && config.reduce <= 4096,
      ErrorKind::kParse, source, ": joints, input, hidden, decoder, reduce or ahead out of range");
  // Bound the allocation by what the file holds before building the model.
  const Index H = config.hidden, D = config.lstm_input(), G = config.grid();
  ERD_CHECK(
      4 * H * (D + H) + config.decoder * (H + config.joints * G * G) +
                  2 * config.reduce * (config.channels[4] + 1) <=
              stored_float_values(st) &&
          two_scale_parameter_bound(config.joints, config.channels) <= 2 * stored_float_values(st),
      ErrorKind::kParse, source, ": the configuration needs more parameters than the file holds");
  out.model = std::make_unique<models::VideoErd>(config);
  read_param_tensors(st, out.model->params(), source);
  read_adam_checkpoint(st, out.model->params(), source, train_config_from, out);
  return out;
}

}  // namespace erd::train
