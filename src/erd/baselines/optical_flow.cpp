#include "erd/baselines/optical_flow.h"

#include <algorithm>
#include <cmath>
#include <mutex>

#include <opencv2/core.hpp>
#include <opencv2/video/tracking.hpp>

#include "erd/core/error.h"

namespace erd::baselines {
namespace {

// The luminance of a crop as 8-bit gray, what Farneback reads.
cv::Mat gray_of(const float* planes, Index size) {
  cv::Mat out(static_cast<int>(size), static_cast<int>(size), CV_8UC1);
  const Index n = size * size;
  for (Index i = 0; i < n; ++i) {
    const double y = 0.299 * planes[i] + 0.587 * planes[n + i] + 0.114 * planes[2 * n + i];
    out.data[i] = static_cast<unsigned char>(std::clamp(std::lround((y + 0.5) * 255.0), 0L, 255L));
  }
  return out;
}

}  // namespace

FlowField::FlowField(const float* now, const float* before, Index size, const FarnebackParams& p)
    : size_(size) {
  ERD_CHECK(size >= 16, ErrorKind::kInvalidArgument, "optical flow: a crop of ", size,
            " px is too small");
  // The caller parallelises over crops, so OpenCV's own pool is turned off, once: setNumThreads
  // rebuilds that pool and is not safe to call from several threads at a time.
  static std::once_flag single_threaded;
  std::call_once(single_threaded, [] { cv::setNumThreads(1); });
  cv::Mat flow;
  cv::calcOpticalFlowFarneback(gray_of(now, size), gray_of(before, size), flow, p.pyr_scale,
                               p.levels, p.window, p.iterations, p.poly_n, p.poly_sigma, 0);
  ERD_CHECK(flow.type() == CV_32FC2 && flow.isContinuous(), ErrorKind::kInternal,
            "optical flow: OpenCV returned an unexpected flow type");
  flow_.assign(reinterpret_cast<const float*>(flow.data),
               reinterpret_cast<const float*>(flow.data) + size * size * 2);
}

Eigen::Vector2d FlowField::velocity_at(const Eigen::Vector2d& pixel, int radius) const {
  const auto clampi = [&](double v) {
    return std::clamp<Index>(static_cast<Index>(std::floor(v)), 0, size_ - 1);
  };
  const Index cx = clampi(pixel.x()), cy = clampi(pixel.y());
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  int count = 0;
  for (Index y = std::max<Index>(0, cy - radius); y <= std::min<Index>(size_ - 1, cy + radius); ++y)
    for (Index x = std::max<Index>(0, cx - radius); x <= std::min<Index>(size_ - 1, cx + radius);
         ++x) {
      const float* f = flow_.data() + (y * size_ + x) * 2;
      sum += Eigen::Vector2d(f[0], f[1]);
      ++count;
    }
  // The flow points from `now` back to the earlier frame; the motion is its opposite.
  return -sum / static_cast<double>(count);
}

}  // namespace erd::baselines
