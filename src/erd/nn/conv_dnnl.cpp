#include "erd/nn/conv_dnnl.h"

#include <array>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include <dnnl.hpp>

#include "erd/core/error.h"
#include "erd/nn/precision.h"

extern "C" void omp_set_num_threads(int n);  // libgomp, the runtime Debian's oneDNN is built on

namespace erd::nn::detail {
namespace {

using dnnl::memory;
using Tag = memory::format_tag;

dnnl::engine& cpu() {
  static dnnl::engine engine(dnnl::engine::kind::cpu, 0);
  return engine;
}

// One operand of a primitive: the caller's plain buffer and the layout the primitive chose.
// When they differ (oneDNN's kernels want channels blocked by 16), a working buffer of the
// chosen layout and the reorder between the two are made once. An accumulated output always
// goes through the working buffer: the reorder back adds into the caller's buffer (a sum
// post-op), which is how backward keeps the += contract.
class Operand {
 public:
  enum class Way { kIn, kOut, kAddOut };
  Operand(const memory::desc& plain, const memory::desc& chosen, Way way)
      : user_(plain, cpu(), DNNL_MEMORY_NONE) {
    if (way != Way::kAddOut && plain == chosen) return;
    work_ = memory(chosen, cpu());
    dnnl::primitive_attr attr;
    if (way == Way::kAddOut) {
      dnnl::post_ops sum;
      sum.append_sum(1.0f);
      attr.set_post_ops(sum);
    }
    move_ = way == Way::kIn
                ? dnnl::reorder(dnnl::reorder::primitive_desc(cpu(), plain, cpu(), chosen, attr))
                : dnnl::reorder(dnnl::reorder::primitive_desc(cpu(), chosen, cpu(), plain, attr));
  }
  // The memory the primitive reads: the caller's buffer, reordered into work when needed.
  memory in(const float* data, dnnl::stream& s) {
    user_.set_data_handle(const_cast<float*>(data));  // read only: an input of the primitive
    if (!work_) return user_;
    move_->execute(s, user_, *work_);
    return *work_;
  }
  // The memory the primitive writes, and after it has run, the move into the caller's buffer.
  memory out(float* data) {
    user_.set_data_handle(data);
    return work_ ? *work_ : user_;
  }
  void finish(dnnl::stream& s) {
    if (work_) move_->execute(s, *work_, user_);
  }

 private:
  memory user_;
  std::optional<memory> work_;
  std::optional<dnnl::reorder> move_;
};

// The same sizes in the layout the primitive chooses, of the primitive's type: `input` marks an
// operand the product reads, which under BF16 is BF16 (the reorder into the working buffer
// rounds it to nearest even); what it writes stays F32, so the accumulation is F32
// (docs/spec/precision.md).
memory::desc any(const memory::desc& d, bool bf16 = false, bool input = false) {
  return memory::desc(d.dims(), bf16 && input ? memory::data_type::bf16 : d.data_type(), Tag::any);
}

// Every primitive gets its scratch buffer from us, allocated once with the layer, instead of
// oneDNN allocating one per call (bench_pose_cnn measured the same speed either way; kept so
// that a step allocates nothing).
dnnl::primitive_attr own_scratchpad() {
  dnnl::primitive_attr attr;
  attr.set_scratchpad_mode(dnnl::scratchpad_mode::user);
  return attr;
}

struct Layer {
  Layer(const Conv2dShape& s, bool bf16);
  void make_backward();

  bool bf16;  // the product's inputs in BF16 (Precision::kBf16 when the layer was made)
  memory::desc x, w, b, y;  // the caller's plain layouts
  memory::dims strides, pad;
  dnnl::convolution_forward::primitive_desc fwd_pd;
  dnnl::convolution_forward fwd;
  memory fwd_scratch;
  std::optional<Operand> fx, fw, fy;
  std::vector<float> zero_bias;
  // Made on the first backward call (inference never needs them).
  std::optional<dnnl::convolution_backward_data> bwd_data;
  std::optional<dnnl::convolution_backward_weights> bwd_weights;
  memory data_scratch, weights_scratch;
  std::optional<Operand> dx_dy, dx_w, dx_dx, dw_x, dw_dy, dw_dw, dw_db;
};

Layer::Layer(const Conv2dShape& s, bool bf16_inputs)
    : bf16(bf16_inputs),
      x({s.N, s.C, s.H, s.W}, memory::data_type::f32, Tag::nchw),
      w({s.O, s.C, s.K, s.K}, memory::data_type::f32, Tag::oihw),
      b({s.O}, memory::data_type::f32, Tag::x),
      y({s.N, s.O, s.Ho(), s.Wo()}, memory::data_type::f32, Tag::nchw),
      strides{s.stride, s.stride},
      pad{s.pad, s.pad},
      zero_bias(static_cast<std::size_t>(s.O), 0.0f) {
  fwd_pd = dnnl::convolution_forward::primitive_desc(
      dnnl::convolution_forward::desc(dnnl::prop_kind::forward_training,
                                      dnnl::algorithm::convolution_direct, any(x, bf16, true),
                                      any(w, bf16, true), b, any(y), strides, pad, pad),
      own_scratchpad(), cpu());
  fwd = dnnl::convolution_forward(fwd_pd);
  fwd_scratch = memory(fwd_pd.scratchpad_desc(), cpu());
  fx.emplace(x, fwd_pd.src_desc(), Operand::Way::kIn);
  fw.emplace(w, fwd_pd.weights_desc(), Operand::Way::kIn);
  fy.emplace(y, fwd_pd.dst_desc(), Operand::Way::kOut);
}

void Layer::make_backward() {
  if (bwd_data) return;
  const dnnl::convolution_backward_data::primitive_desc data_pd(
      dnnl::convolution_backward_data::desc(dnnl::algorithm::convolution_direct, any(x),
                                            any(w, bf16, true), any(y, bf16, true), strides, pad,
                                            pad),
      own_scratchpad(), cpu(), fwd_pd);
  bwd_data.emplace(data_pd);
  data_scratch = memory(data_pd.scratchpad_desc(), cpu());
  dx_dy.emplace(y, data_pd.diff_dst_desc(), Operand::Way::kIn);
  dx_w.emplace(w, data_pd.weights_desc(), Operand::Way::kIn);
  dx_dx.emplace(x, data_pd.diff_src_desc(), Operand::Way::kAddOut);
  const dnnl::convolution_backward_weights::primitive_desc weights_pd(
      dnnl::convolution_backward_weights::desc(dnnl::algorithm::convolution_direct,
                                               any(x, bf16, true), any(w), b, any(y, bf16, true),
                                               strides, pad, pad),
      own_scratchpad(), cpu(), fwd_pd);
  bwd_weights.emplace(weights_pd);
  weights_scratch = memory(weights_pd.scratchpad_desc(), cpu());
  dw_x.emplace(x, weights_pd.src_desc(), Operand::Way::kIn);
  dw_dy.emplace(y, weights_pd.diff_dst_desc(), Operand::Way::kIn);
  dw_dw.emplace(w, weights_pd.diff_weights_desc(), Operand::Way::kAddOut);
  dw_db.emplace(b, weights_pd.diff_bias_desc(), Operand::Way::kAddOut);
}

// The layers this thread has run, by shape and precision. A model has a handful of shapes
// (two scales, a training and an evaluation batch); the bound only stops a caller that varies
// N every call from growing it without end.
struct Cache {
  dnnl::stream stream{cpu()};
  std::map<std::array<Index, 9>, std::unique_ptr<Layer>> layers;
};
constexpr std::size_t kMaxLayers = 64;

Layer& layer_of(Cache& cache, const Conv2dShape& s) {
  const bool bf16 = precision() == Precision::kBf16;
  const std::array<Index, 9> key{s.N, s.C, s.H, s.W, s.O, s.K, s.stride, s.pad, bf16 ? 1 : 0};
  auto it = cache.layers.find(key);
  if (it != cache.layers.end()) return *it->second;
  if (cache.layers.size() >= kMaxLayers) cache.layers.clear();
  return *cache.layers.emplace(key, std::make_unique<Layer>(s, bf16)).first->second;
}

Cache& cache() {
  thread_local Cache c;
  return c;
}

// oneDNN reports failures as dnnl::error; the rest of erd speaks erd::Error.
template <typename F>
void guarded(const char* what, const Conv2dShape& s, F&& f) {
  try {
    f();
  } catch (const dnnl::error& e) {
    ERD_CHECK(false, ErrorKind::kInternal, "conv2d ", what, " (oneDNN): ", e.what(), " (status ",
              static_cast<int>(e.status), ") on N ", s.N, " C ", s.C, " H ", s.H, " W ", s.W, " O ",
              s.O, " K ", s.K, " stride ", s.stride, " pad ", s.pad);
  }
}

}  // namespace

void dnnl_conv2d_forward(const float* x, const float* w, const float* b, const Conv2dShape& s,
                         float* y) {
  guarded("forward", s, [&] {
    Cache& c = cache();
    Layer& l = layer_of(c, s);
    const memory bias(l.b, cpu(), const_cast<float*>(b != nullptr ? b : l.zero_bias.data()));
    l.fwd.execute(c.stream, {{DNNL_ARG_SRC, l.fx->in(x, c.stream)},
                             {DNNL_ARG_WEIGHTS, l.fw->in(w, c.stream)},
                             {DNNL_ARG_BIAS, bias},
                             {DNNL_ARG_DST, l.fy->out(y)},
                             {DNNL_ARG_SCRATCHPAD, l.fwd_scratch}});
    l.fy->finish(c.stream);
    c.stream.wait();
  });
}

void dnnl_conv2d_backward(const float* dy, const float* x, const float* w, const Conv2dShape& s,
                          float* dx, float* dw, float* db) {
  guarded("backward", s, [&] {
    Cache& c = cache();
    Layer& l = layer_of(c, s);
    l.make_backward();
    if (dx != nullptr) {
      l.bwd_data->execute(c.stream, {{DNNL_ARG_DIFF_DST, l.dx_dy->in(dy, c.stream)},
                                     {DNNL_ARG_WEIGHTS, l.dx_w->in(w, c.stream)},
                                     {DNNL_ARG_DIFF_SRC, l.dx_dx->out(dx)},
                                     {DNNL_ARG_SCRATCHPAD, l.data_scratch}});
      l.dx_dx->finish(c.stream);
    }
    if (dw != nullptr || db != nullptr) {
      // The primitive computes both; the one not asked for stays in its working buffer.
      l.bwd_weights->execute(c.stream, {{DNNL_ARG_SRC, l.dw_x->in(x, c.stream)},
                                        {DNNL_ARG_DIFF_DST, l.dw_dy->in(dy, c.stream)},
                                        {DNNL_ARG_DIFF_WEIGHTS, l.dw_dw->out(dw)},
                                        {DNNL_ARG_DIFF_BIAS, l.dw_db->out(db)},
                                        {DNNL_ARG_SCRATCHPAD, l.weights_scratch}});
      if (dw != nullptr) l.dw_dw->finish(c.stream);
      if (db != nullptr) l.dw_db->finish(c.stream);
    }
    c.stream.wait();
  });
}

void dnnl_set_threads(int n) { omp_set_num_threads(n); }

}  // namespace erd::nn::detail
