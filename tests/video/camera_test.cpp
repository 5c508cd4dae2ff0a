#include "erd/video/camera.h"

#include <gtest/gtest.h>

#include "erd/core/error.h"

namespace erd::video {
namespace {

// docs/spec/video.md 3.3, the pinhole column of its check values (0.1 px as printed there).
TEST(Camera, ProjectsTheCheckValuesOfTheNotes) {
  struct Case {
    int subject, camera;
    Eigen::Vector3d world;
    Eigen::Vector2d pixel;
  };
  const Case cases[] = {{1, 1, {0, 0, 0}, {440.2, 629.7}},
                        {1, 1, {0, 0, 900}, {442.9, 442.8}},
                        {1, 1, {500, -300, 1500}, {319.9, 308.1}},
                        {5, 3, {0, 0, 900}, {618.7, 375.0}},
                        {9, 4, {-400, 200, 100}, {384.0, 577.1}}};
  for (const Case& c : cases) {
    const Eigen::Vector2d p = h36m_camera(c.subject, c.camera).project(c.world);
    EXPECT_NEAR(p.x(), c.pixel.x(), 0.06) << "S" << c.subject << " cam" << c.camera;
    EXPECT_NEAR(p.y(), c.pixel.y(), 0.06) << "S" << c.subject << " cam" << c.camera;
  }
  // Camera coordinates of the first case: (-346.1, 547.0, 5474.5) mm.
  const Eigen::Vector3d cc = h36m_camera(1, 1).to_camera({0, 0, 0});
  EXPECT_NEAR(cc.z(), 5474.5, 0.1);
  EXPECT_NEAR(cc.x(), -346.1, 0.1);
}

TEST(Camera, ACropCameraSeesTheWindowAndRaysHitWhatProjects) {
  const Camera cam = h36m_camera(5, 2);
  const Camera crop = cam.crop(400.0, 300.0, 256.0, 128);
  const Eigen::Vector3d X(120, -80, 1100);
  const Eigen::Vector2d full = cam.project(X), small = crop.project(X);
  EXPECT_NEAR(small.x(), (full.x() - 400.0) * 0.5, 1e-9);
  EXPECT_NEAR(small.y(), (full.y() - 300.0) * 0.5, 1e-9);
  // The ray through a point's pixel passes through the point.
  const Eigen::Vector3d d = crop.ray(small.x(), small.y());
  const Eigen::Vector3d v = X - crop.center;
  EXPECT_LT((v - v.dot(d) * d).norm(), 1e-6 * v.norm());
  EXPECT_THROW(h36m_camera(2, 1), Error);
  EXPECT_THROW(h36m_camera(5, 5), Error);
}

}  // namespace
}  // namespace erd::video
