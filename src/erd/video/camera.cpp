#include "erd/video/camera.h"

#include <Eigen/Geometry>

#include "erd/core/error.h"

namespace erd::video {
namespace {

struct Intrinsics {
  double fx, fy, cx, cy;
  Index width, height;
};
// docs/spec/video.md 3.1 (VideoPose3D's h36m_cameras_intrinsic_params), cameras 1..4.
constexpr Intrinsics kIntrinsics[4] = {
    {1145.0494, 1143.7811, 512.5415, 515.4515, 1000, 1002},
    {1149.6757, 1147.5917, 508.8486, 508.0649, 1000, 1000},
    {1149.1407, 1148.7990, 519.8159, 501.4026, 1000, 1000},
    {1145.5114, 1144.7739, 514.9682, 501.8820, 1000, 1002},
};

struct Extrinsics {
  int subject, camera;
  double q[4];  // (w, x, y, z), camera-to-world
  double t[3];  // camera centre, world mm
};
// docs/spec/video.md 3.2 (VideoPose3D's h36m_cameras_extrinsic_params).
constexpr Extrinsics kExtrinsics[] = {
    {1, 1, {0.140706, -0.150070, -0.755241, 0.622328}, {1841.1, 4955.3, 1563.4}},
    {1, 2, {0.615719, -0.764836, -0.148338, 0.117947}, {1761.3, -5078.0, 1606.3}},
    {1, 3, {0.146515, -0.146479, 0.765302, -0.609418}, {-1846.8, 5215.0, 1492.0}},
    {1, 4, {0.583401, -0.785316, 0.145488, -0.147496}, {-1794.8, -3722.7, 1574.9}},
    {5, 1, {0.146738, -0.162371, -0.755189, 0.617894}, {2097.4, 4880.9, 1605.7}},
    {5, 2, {0.615976, -0.762679, -0.157282, 0.118982}, {2031.7, -5167.9, 1612.9}},
    {5, 3, {0.142914, -0.129078, 0.767838, -0.611014}, {-1620.6, 5171.7, 1496.4}},
    {5, 4, {0.592048, -0.781422, 0.127475, -0.150364}, {-1637.2, -3867.3, 1547.0}},
    {6, 1, {0.133790, -0.156924, -0.757109, 0.619888}, {1935.5, 4950.2, 1618.1}},
    {6, 2, {0.614720, -0.762881, -0.161748, 0.118192}, {1969.8, -5128.7, 1632.8}},
    {6, 3, {0.152995, -0.135291, 0.764610, -0.611278}, {-1769.6, 5185.4, 1477.0}},
    {6, 4, {0.591610, -0.780477, 0.128323, -0.156159}, {-1721.7, -3884.1, 1540.5}},
    {7, 1, {0.143524, -0.163134, -0.754833, 0.618882}, {1974.5, 4926.4, 1597.8}},
    {7, 2, {0.614167, -0.763826, -0.159665, 0.117793}, {1937.1, -5119.8, 1631.6}},
    {7, 3, {0.145501, -0.128748, 0.766052, -0.612714}, {-1741.8, 5208.2, 1464.8}},
    {7, 4, {0.591285, -0.782176, 0.124455, -0.151965}, {-1734.7, -3832.4, 1548.6}},
    {8, 1, {0.141106, -0.155899, -0.756192, 0.619644}, {2150.7, 4896.2, 1611.9}},
    {8, 2, {0.616960, -0.764767, -0.148464, 0.111582}, {2220.0, -5148.5, 1613.0}},
    {8, 3, {0.147144, -0.133771, 0.767013, -0.610037}, {-1571.2, 5137.0, 1498.2}},
    {8, 4, {0.592782, -0.782587, 0.121478, -0.146320}, {-1476.9, -3896.7, 1548.0}},
    {9, 1, {0.155406, -0.155482, -0.753210, 0.619959}, {2044.5, 4935.1, 1481.2}},
    {9, 2, {0.618784, -0.763474, -0.141322, 0.119340}, {1991.0, -5123.8, 1568.8}},
    {9, 3, {0.133578, -0.136710, 0.768945, -0.610074}, {-1671.0, 5212.0, 1528.4}},
    {9, 4, {0.587940, -0.782341, 0.142761, -0.147949}, {-1696.0, -3827.1, 1591.4}},
    {11, 1, {0.152325, -0.154423, -0.754756, 0.619107}, {2098.4, 4926.6, 1500.3}},
    {11, 2, {0.618945, -0.760092, -0.153006, 0.125526}, {2083.2, -4912.2, 1561.1}},
    {11, 3, {0.149432, -0.156502, 0.768123, -0.602630}, {-1609.8, 5177.3, 1537.9}},
    {11, 4, {0.589425, -0.781888, 0.139912, -0.147154}, {-1590.7, -3854.2, 1578.0}},
};

}  // namespace

Eigen::Vector2d Camera::project(const Eigen::Vector3d& world) const {
  const Eigen::Vector3d c = to_camera(world);
  return {fx * c.x() / c.z() + cx, fy * c.y() / c.z() + cy};
}

Eigen::Vector3d Camera::ray(double u, double v) const {
  return (rotation * Eigen::Vector3d((u - cx) / fx, (v - cy) / fy, 1.0)).normalized();
}

Camera Camera::crop(double x0, double y0, double side, Index size) const {
  Camera c = *this;
  const double s = static_cast<double>(size) / side;
  c.fx = fx * s;
  c.fy = fy * s;
  c.cx = (cx - x0) * s;
  c.cy = (cy - y0) * s;
  c.width = c.height = size;
  return c;
}

Camera h36m_camera(int subject, int camera) {
  ERD_CHECK(camera >= 1 && camera <= 4, ErrorKind::kInvalidArgument, "camera ", camera,
            ": Human3.6M has cameras 1 to 4");
  for (const Extrinsics& e : kExtrinsics) {
    if (e.subject != subject || e.camera != camera) continue;
    const Intrinsics& in = kIntrinsics[camera - 1];
    Camera c;
    c.rotation = Eigen::Quaterniond(e.q[0], e.q[1], e.q[2], e.q[3]).normalized().toRotationMatrix();
    c.center = Eigen::Vector3d(e.t[0], e.t[1], e.t[2]);
    c.fx = in.fx;
    c.fy = in.fy;
    c.cx = in.cx;
    c.cy = in.cy;
    c.width = in.width;
    c.height = in.height;
    return c;
  }
  throw Error(ErrorKind::kInvalidArgument,
              "subject " + std::to_string(subject) +
                  ": Human3.6M calibrates subjects 1, 5, 6, 7, 8, 9, 11");
}

}  // namespace erd::video
