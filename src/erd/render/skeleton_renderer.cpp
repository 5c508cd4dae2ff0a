#include "erd/render/skeleton_renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "erd/core/error.h"

namespace erd::render {
namespace {

struct View {
  Eigen::Vector3d eye, f, r, u;
  double focal, cx, cy;
  // Camera coordinates (right, up, depth) of a world point.
  Eigen::Vector3d to_camera(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d v = p - eye;
    return {v.dot(r), v.dot(u), v.dot(f)};
  }
};

View make_view(const Camera& c, Index width, Index height) {
  View v;
  v.eye = c.eye;
  v.f = (c.target - c.eye).normalized();
  v.r = v.f.cross(Eigen::Vector3d::UnitY()).normalized();
  v.u = v.r.cross(v.f);
  v.focal = c.focal_px;
  v.cx = static_cast<double>(width) / 2.0;
  v.cy = static_cast<double>(height) / 2.0;
  return v;
}

io::Rgb shade(io::Rgb base, double intensity) {
  auto ch = [&](std::uint8_t c) {
    return static_cast<std::uint8_t>(std::clamp(c * intensity, 0.0, 255.0));
  };
  return {ch(base.r), ch(base.g), ch(base.b)};
}

}  // namespace

SkeletonRenderer::SkeletonRenderer(RenderOptions options) : options_(options) {
  ERD_CHECK(options_.width > 0 && options_.height > 0, ErrorKind::kInvalidArgument,
            "renderer: empty image size");
}

Camera SkeletonRenderer::camera_for(const std::vector<std::vector<Eigen::Vector3d>>& poses) const {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const auto& pose : poses) {
    for (const auto& p : pose) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  const Eigen::Vector3d centre = (lo + hi) / 2.0;
  const double extent = std::max({hi.y() - lo.y(), hi.x() - lo.x(), hi.z() - lo.z(), 1800.0});
  const double distance = 4000.0 + extent;
  // The body fills about 80 % of the image height at the centre's depth.
  const double focal = 0.8 * static_cast<double>(options_.height) * distance / (extent + 200.0);
  return {centre + Eigen::Vector3d(0.0, 1000.0, distance), centre, focal};
}

io::Image SkeletonRenderer::render(const kinematics::Skeleton& skeleton,
                                   const std::vector<Eigen::Vector3d>& joints, const Camera& camera,
                                   const Palette& palette) const {
  return render(skeleton, std::vector<Figure>{{&joints, palette}}, camera);
}

io::Image SkeletonRenderer::render(const kinematics::Skeleton& skeleton,
                                   const std::vector<Figure>& figures, const Camera& camera) const {
  for (const Figure& fig : figures) {
    ERD_CHECK(static_cast<Index>(fig.joints->size()) == skeleton.size(), ErrorKind::kShape,
              "renderer: ", fig.joints->size(), " joint positions for a skeleton of ",
              skeleton.size());
  }
  const Index W = options_.width, H = options_.height;
  io::Image img(W, H, options_.background);
  std::vector<double> depth(static_cast<std::size_t>(W * H),
                            std::numeric_limits<double>::infinity());
  const View v = make_view(camera, W, H);

  if (options_.ground) {
    for (Index y = 0; y < H; ++y) {
      for (Index x = 0; x < W; ++x) {
        const Eigen::Vector3d d = v.f + ((static_cast<double>(x) - v.cx) / v.focal) * v.r -
                                  ((static_cast<double>(y) - v.cy) / v.focal) * v.u;
        if (d.y() >= -1e-9) continue;
        const double t = -v.eye.y() / d.y();  // the ray meets y = 0 at depth t
        const Eigen::Vector3d p = v.eye + t * d;
        const bool dark = (static_cast<long>(std::floor(p.x() / 500.0)) +
                           static_cast<long>(std::floor(p.z() / 500.0))) &
                          1;
        const double fade = std::exp(-t / 20000.0);
        const io::Rgb c = dark ? io::Rgb{200, 200, 195} : io::Rgb{230, 230, 225};
        const io::Rgb bg = options_.background;
        img.at(x, y) = {static_cast<std::uint8_t>(bg.r + (c.r - bg.r) * fade),
                        static_cast<std::uint8_t>(bg.g + (c.g - bg.g) * fade),
                        static_cast<std::uint8_t>(bg.b + (c.b - bg.b) * fade)};
        depth[static_cast<std::size_t>(y * W + x)] = t;
      }
    }
  }

  const Eigen::Vector3d light = Eigen::Vector3d(-0.5, 0.7, 0.6).normalized();  // upper left, front
  auto sphere = [&](const Eigen::Vector3d& centre, double radius, io::Rgb colour) {
    const Eigen::Vector3d c = v.to_camera(centre);
    if (c.z() <= radius) return;
    const double sx = v.cx + v.focal * c.x() / c.z();
    const double sy = v.cy - v.focal * c.y() / c.z();
    const double rr = v.focal * radius / c.z();
    for (Index y = std::max<Index>(0, static_cast<Index>(sy - rr));
         y <= std::min<Index>(H - 1, static_cast<Index>(sy + rr)); ++y) {
      for (Index x = std::max<Index>(0, static_cast<Index>(sx - rr));
           x <= std::min<Index>(W - 1, static_cast<Index>(sx + rr)); ++x) {
        const double dx = (static_cast<double>(x) - sx) / rr,
                     dy = (static_cast<double>(y) - sy) / rr;
        const double q = dx * dx + dy * dy;
        if (q > 1.0) continue;
        const double nz = std::sqrt(1.0 - q);
        const double z = c.z() - radius * nz;
        double& zb = depth[static_cast<std::size_t>(y * W + x)];
        if (z >= zb) continue;
        zb = z;
        // Normal in camera space (right, up, towards the camera), lit in the same frame.
        const Eigen::Vector3d n(dx, -dy, nz);
        img.at(x, y) = shade(colour, 0.45 + 0.65 * std::max(0.0, n.dot(light)));
      }
    }
  };

  for (const Figure& fig : figures) {
    const std::vector<Eigen::Vector3d>& joints = *fig.joints;
    const Palette& palette = fig.palette;
    for (Index j = 1; j < skeleton.size(); ++j) {
      const Index q = skeleton.joint(j).parent;
      const Eigen::Vector3d& a = joints[static_cast<std::size_t>(q)];
      const Eigen::Vector3d& b = joints[static_cast<std::size_t>(j)];
      const double length = (b - a).norm();
      if (length < 1.0) continue;
      const kinematics::Side side = skeleton.joint(j).side;
      const io::Rgb colour = side == kinematics::Side::kLeft    ? palette.left
                             : side == kinematics::Side::kRight ? palette.right
                                                                : palette.centre;
      const double radius = options_.limb_radius_mm;
      const int steps = std::max(2, static_cast<int>(length / (radius * 0.4)));
      for (int s = 0; s <= steps; ++s)
        sphere(a + (b - a) * (static_cast<double>(s) / steps), radius, colour);
    }
    // The head: a larger sphere over the top of the neck chain, if the skeleton has one.
    if (const auto head = skeleton.find("Head")) {
      for (Index j = 0; j < skeleton.size(); ++j) {
        if (skeleton.joint(j).parent == *head) {
          sphere(
              (joints[static_cast<std::size_t>(*head)] + joints[static_cast<std::size_t>(j)]) / 2.0,
              95.0, palette.centre);
          break;
        }
      }
    }
  }
  return img;
}

}  // namespace erd::render
