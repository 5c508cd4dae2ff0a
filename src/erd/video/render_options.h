// File: video/render_options.h
//
// The optional realism of the rendered video (issue 42, "the rendered video"): furniture for
// seated actions, bone-length variation between subjects, motion blur and a tracker-like
// person box. One struct, built by the CLI (video-render, video-train and video-eval take the
// same flags, so a model is scored on the rendering it was trained on) and handed to
// train::VideoData, which applies it to every sample.
//
// Every default is "off", and off means the rendering of before these options existed, to the
// bit (tests/video/person_renderer_test.cpp and tests/train/video_data_test.cpp hold golden
// checksums), so the shipped models and results stay valid.
//
//   video::RenderOptions o;
//   o.furniture = true;
//   o.bone_scale = 0.08;
//   o.blur_samples = 3;
//   train::VideoData data(dataset, subjects, actions, seed, progress, o);
#pragma once

#include <cstdio>
#include <string>

#include "erd/core/types.h"

namespace erd::video {

struct RenderOptions {
  // A chair or stool under the pelvis while the actor sits on one, and for some sequences a
  // table in front (world.h, furniture_for). Default off.
  bool furniture = false;
  // Bone-length variation a: each bone of a subject is scaled by 1 + a (u_subject + u_bone) / 2,
  // u ~ U(-1, 1) drawn per (subject, seed), so every bone lies within 1 +- a (world.h,
  // bone_scales). The rendered body and the 2-D targets come from the same scaled skeleton.
  // Default 0 (off); 0.08 gives the +-8 % of the issue.
  double bone_scale = 0.0;
  // Motion blur: the crop averages the light of this many renders at poses interpolated over
  // the 40 ms (one 25 fps frame) before the frame, the last one the frame itself; the cost is
  // that many ray casts. Default 1 (off).
  Index blur_samples = 1;
  // The person box of a lagging, drifting tracker (targets.h, tracker_box) instead of the tight
  // box around the true joints. Default off.
  bool tracker_box = false;

  bool is_default() const {
    return !furniture && bone_scale == 0.0 && blur_samples == 1 && !tracker_box;
  }
  // One line for logs and result headers, e.g. "furniture, bone scale +-0.08, blur 3 samples".
  std::string describe() const {
    if (is_default()) return "default";
    std::string s;
    const auto add = [&s](const std::string& part) { s += (s.empty() ? "" : ", ") + part; };
    if (furniture) add("furniture");
    if (bone_scale != 0.0) {
      char amount[32];
      std::snprintf(amount, sizeof amount, "%g", bone_scale);
      add(std::string("bone scale +-") + amount);
    }
    if (blur_samples != 1) add("blur " + std::to_string(blur_samples) + " samples");
    if (tracker_box) add("tracker box");
    return s;
  }
};

}  // namespace erd::video
