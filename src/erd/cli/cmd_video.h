// File: cli/cmd_video.h
//
// `erd video-render`: the person crops of the video tasks (docs/spec/video.md 4), rendered from the
// Human3.6M mocap for a subject, action, camera and seed, as a filmstrip PNG (with --maps, a
// second row shows the 12x12 heat-map targets over each crop) or an animated GIF.
//
//   erd video-render --subject 5 --action walking --camera 3 --count 8 --maps --out crops.png
//
// The rendering options (video/render_options.h: --furniture, --bone-scale, --blur-samples,
// --tracker-box) are bound by add_render_options, which video-train and video-eval share, so
// the three commands render alike.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "erd/cli/data_flags.h"
#include "erd/video/render_options.h"

namespace erd::cli {

struct VideoRenderFlags {
  DataFlags data;
  int subject = 5;
  std::string action = "walking";
  int subaction = 1;
  int camera = 1;
  unsigned long long seed = 1;
  long long start = 0;  // 50 fps frames
  long long every = 10;
  long long count = 8;
  long long size = 128;
  bool maps = false;
  std::string out;
  video::RenderOptions render;
};

// --furniture, --bone-scale, --blur-samples and --tracker-box into `options`.
void add_render_options(CLI::App& cmd, video::RenderOptions& options);

CLI::App* add_video_render(CLI::App& app, VideoRenderFlags& flags);
int run_video_render(const VideoRenderFlags& flags, bool quiet);

}  // namespace erd::cli
