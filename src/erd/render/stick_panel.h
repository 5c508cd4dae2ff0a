// File: render/stick_panel.h
//
// A panel of ERD paper Figure 5: a person crop enlarged 2x with 14 joints drawn as a stick
// figure, the left limbs blue and the right limbs orange, so that a left/right confusion shows
// as crossed colours, and a label in its corner. The joints are in the order of the video
// tasks (video/targets.h, kVideoJoints): 0 head, 1 neck, then left/right pairs of shoulders,
// elbows, wrists, hips, knees and ankles (even slots left, odd right).
//
//   io::Image p = stick_panel(crop, 128, {window.x0, window.y0}, window.side, joints, "PF");
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "erd/core/types.h"
#include "erd/io/image.h"

namespace erd::render {

// planes: the crop [3, S, S] in [-0.5, 0.5]; it shows the image window of side
// `window_side` pixels at `window_origin`, in which `joints` (image pixels) are placed.
// The panel is 2S x 2S.
io::Image stick_panel(const float* planes, Index S, const Eigen::Vector2d& window_origin,
                      double window_side, const std::vector<Eigen::Vector2d>& joints,
                      const std::string& label);

}  // namespace erd::render
