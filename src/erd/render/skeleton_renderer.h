// File: render/skeleton_renderer.h
//
// A small software renderer for skeleton motion: limbs as shaded capsules (spheres swept
// along each bone, z-buffered, lit from the upper left), the body's left side in blue and
// its right in red (a colour scheme per figure can override both), a checkered ground at
// y = 0, and a perspective camera looking at the body from the front (+z) and a little
// above. Positions in mm, +y up (the Human3.6M frame).
//
//   render::SkeletonRenderer r({320, 400});
//   io::Image img = r.render(h36m_skeleton(), positions, r.camera_for(positions));
#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "erd/io/image.h"
#include "erd/kinematics/skeleton.h"

namespace erd::render {

struct Camera {
  Eigen::Vector3d eye;
  Eigen::Vector3d target;
  double focal_px;  // focal length in pixels
};

struct Palette {
  io::Rgb left{40, 90, 200};
  io::Rgb right{210, 50, 40};
  io::Rgb centre{90, 90, 90};
};

struct RenderOptions {
  Index width = 320;
  Index height = 400;
  double limb_radius_mm = 28.0;
  io::Rgb background{250, 250, 250};
  bool ground = true;
};

// One body to draw: joint positions and its colours. Several figures share one z-buffer, so
// an overlay of ground truth and prediction occludes correctly.
struct Figure {
  const std::vector<Eigen::Vector3d>* joints;
  Palette palette;
};

class SkeletonRenderer {
 public:
  explicit SkeletonRenderer(RenderOptions options);

  // A camera 4 m in front of (+z) and 1 m above the centre of the given poses, looking at it:
  // pass all the frames of a clip to keep the camera fixed, or one frame to follow the body.
  Camera camera_for(const std::vector<std::vector<Eigen::Vector3d>>& poses) const;

  io::Image render(const kinematics::Skeleton& skeleton, const std::vector<Eigen::Vector3d>& joints,
                   const Camera& camera, const Palette& palette = {}) const;
  io::Image render(const kinematics::Skeleton& skeleton, const std::vector<Figure>& figures,
                   const Camera& camera) const;

 private:
  RenderOptions options_;
};

}  // namespace erd::render
