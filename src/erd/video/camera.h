// File: video/camera.h
//
// The Human3.6M cameras (docs/spec/video.md 3): four per subject, pinhole intrinsics shared by all
// subjects, extrinsics per subject (camera-to-world rotation and the camera centre in world
// millimetres; world z up). We render and label with the pinhole model only, so images and
// labels agree (docs/spec/video.md 3.3 step 6). A crop camera renders just the person's window of
// the 1000-pixel frame at a chosen size (docs/spec/video.md 4.1 step 3).
//
//   const video::Camera cam = video::h36m_camera(5, 3);
//   Eigen::Vector2d px = cam.project({0, 0, 900});   // (618.7, 375.0)
#pragma once

#include <Eigen/Core>

#include "erd/core/types.h"

namespace erd::video {

struct Camera {
  Eigen::Matrix3d rotation;  // camera-to-world: world = rotation * camera + center
  Eigen::Vector3d center;    // mm
  double fx = 0, fy = 0, cx = 0, cy = 0;
  Index width = 0, height = 0;

  // x right, y down, z forward (depth, mm).
  Eigen::Vector3d to_camera(const Eigen::Vector3d& world) const {
    return rotation.transpose() * (world - center);
  }
  Eigen::Vector2d project(const Eigen::Vector3d& world) const;
  // The direction (world, unit) of the ray through pixel (u, v).
  Eigen::Vector3d ray(double u, double v) const;
  // The camera whose `size` x `size` image is the square window of side `side` pixels with
  // top-left corner (x0, y0) of this camera's image.
  Camera crop(double x0, double y0, double side, Index size) const;
};

// subject in {1, 5, 6, 7, 8, 9, 11}, camera 1..4 (kInvalidArgument otherwise).
Camera h36m_camera(int subject, int camera);

}  // namespace erd::video
