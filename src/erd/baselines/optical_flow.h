// File: baselines/optical_flow.h
//
// The OF baseline of the video forecasting task (ERD paper section 4.2, docs/spec/video.md 7.2):
// assume the image motion at a detected joint stays constant over the horizon. The flow is dense
// Farneback flow (OpenCV 4.6) between the crop of the frame seen and the earlier frame rendered in
// the same window, computed backwards (prev = the frame seen, next = the earlier one) so that it is
// defined at the detection; the velocity at a point is minus the flow, averaged over a small patch.
//
//   const FlowField flow(now_planes, before_planes, 128);      // crops [3, 128, 128] in [-0.5,
//   0.5] Eigen::Vector2d v = flow.velocity_at(crop_px);             // crop px per frame, t-1 -> t
//   Eigen::Vector2d ahead = x + 10 * v;                        // 400 ms at 25 fps
//
// OpenCV stays inside the .cpp: nothing of it leaks into the headers.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "erd/core/types.h"

namespace erd::baselines {

// Farneback's parameters (docs/spec/video.md 7.2: 0.5, 3, 15, 3, 5, 1.2 suit 128 px crops).
struct FarnebackParams {
  double pyr_scale = 0.5;
  int levels = 3;
  int window = 15;
  int iterations = 3;
  int poly_n = 5;
  double poly_sigma = 1.2;
};

class FlowField {
 public:
  // Both crops [3, size, size], channel planes, values in [-0.5, 0.5] (train::VideoData's
  // encoding), of the same window; `now` is the later frame.
  FlowField(const float* now, const float* before, Index size, const FarnebackParams& params = {});
  Index size() const { return size_; }
  // The motion from the earlier frame to `now` at a crop pixel (x, y), crop px per frame, the
  // mean over the (2 radius + 1)^2 patch around it clipped to the crop.
  Eigen::Vector2d velocity_at(const Eigen::Vector2d& pixel, int radius = 2) const;

 private:
  Index size_;
  std::vector<float> flow_;  // [size, size, 2]: now(y, x) ~ before(y + fy, x + fx)
};

}  // namespace erd::baselines
