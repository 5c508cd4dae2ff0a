#include "erd/video/person_renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "erd/core/error.h"
#include "erd/core/rng.h"

namespace erd::video {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kRoomHalf = 6500.0;  // mm: the cameras stand 4.1-5.6 m from the centre
constexpr double kCeiling = 3800.0;

Eigen::Vector3d random_colour(Rng& rng, double lo, double hi) {
  return {rng.uniform(lo, hi), rng.uniform(lo, hi), rng.uniform(lo, hi)};
}

Garment random_garment(Rng& rng) {
  Garment g;
  g.colour = random_colour(rng, 0.08, 0.9);
  if (rng.uniform() < 0.5) {
    g.stripe_period = rng.uniform(20.0, 60.0);
    g.stripe_contrast = rng.uniform(0.2, 0.5);
  }
  return g;
}

// Ray o + t d (|d| = 1) against the capsule: the nearest t > 0, or +inf (Quilez's closed form).
double intersect(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Capsule& c) {
  const Eigen::Vector3d ba = c.b - c.a, oa = o - c.a;
  const double baba = ba.dot(ba), bard = ba.dot(d), baoa = ba.dot(oa), rdoa = d.dot(oa),
               oaoa = oa.dot(oa), r2 = c.radius * c.radius;
  const double qa = baba - bard * bard;
  const double qb = baba * rdoa - baoa * bard;
  const double qc = baba * oaoa - baoa * baoa - r2 * baba;
  const double h = qb * qb - qa * qc;
  if (h < 0.0) return kInf;
  if (qa > 1e-12) {
    const double t = (-qb - std::sqrt(h)) / qa;
    const double y = baoa + t * bard;
    if (y > 0.0 && y < baba && t > 0.0) return t;
  }
  // The end caps: the sphere at whichever end the cylinder's hit lies beyond.
  double best = kInf;
  for (const Eigen::Vector3d* p : {&c.a, &c.b}) {
    const Eigen::Vector3d oc = o - *p;
    const double b = d.dot(oc), cc = oc.dot(oc) - r2, hh = b * b - cc;
    if (hh > 0.0) {
      const double t = -b - std::sqrt(hh);
      if (t > 0.0) best = std::min(best, t);
    }
  }
  return best;
}

// A solid's own frame (its x axis turned by yaw about +z) and back.
Eigen::Vector3d to_local(const Solid& s, const Eigen::Vector3d& v) {
  const double c = std::cos(s.yaw), n = std::sin(s.yaw);
  return {c * v.x() + n * v.y(), -n * v.x() + c * v.y(), v.z()};
}
Eigen::Vector3d to_world(const Solid& s, const Eigen::Vector3d& v) {
  const double c = std::cos(s.yaw), n = std::sin(s.yaw);
  return {c * v.x() - n * v.y(), n * v.x() + c * v.y(), v.z()};
}

// Ray o + t d (|d| = 1) against the solid: the nearest t > 0, or +inf; the outward normal (world)
// of the face hit into *normal when asked. Slabs for the box; the side and the two caps for
// the cylinder.
double intersect(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Solid& s,
                 Eigen::Vector3d* normal) {
  const Eigen::Vector3d lo = to_local(s, o - s.centre), ld = to_local(s, d);
  double best = kInf;
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  if (s.shape == Solid::Shape::kBox) {
    double near = -kInf, far = kInf;
    for (int a = 0; a < 3; ++a) {
      if (std::abs(ld[a]) < 1e-12) {
        if (std::abs(lo[a]) > s.half[a]) return kInf;
        continue;
      }
      double t0 = (-s.half[a] - lo[a]) / ld[a], t1 = (s.half[a] - lo[a]) / ld[a];
      if (t0 > t1) std::swap(t0, t1);
      if (t0 > near) {
        near = t0;
        n = Eigen::Vector3d::Zero();
        n[a] = ld[a] > 0 ? -1.0 : 1.0;
      }
      far = std::min(far, t1);
    }
    if (near > far || near <= 0.0) return kInf;  // missed, or the camera inside
    best = near;
  } else {
    const double r = s.half.x(), h = s.half.z();
    const double qa = ld.x() * ld.x() + ld.y() * ld.y();
    const double qb = lo.x() * ld.x() + lo.y() * ld.y();
    const double qc = lo.x() * lo.x() + lo.y() * lo.y() - r * r;
    if (qa > 1e-12 && qb * qb - qa * qc >= 0.0) {
      const double t = (-qb - std::sqrt(qb * qb - qa * qc)) / qa;
      const Eigen::Vector3d p = lo + t * ld;
      if (t > 0.0 && std::abs(p.z()) <= h) {
        best = t;
        n = Eigen::Vector3d(p.x(), p.y(), 0.0) / r;
      }
    }
    if (std::abs(ld.z()) > 1e-12) {
      for (const double cap : {-h, h}) {
        const double t = (cap - lo.z()) / ld.z();
        const Eigen::Vector3d p = lo + t * ld;
        if (t > 0.0 && t < best && p.x() * p.x() + p.y() * p.y() <= r * r) {
          best = t;
          n = Eigen::Vector3d(0.0, 0.0, cap > 0 ? 1.0 : -1.0);
        }
      }
    }
  }
  if (normal != nullptr) *normal = to_world(s, n);
  return best;
}

std::uint8_t to_byte(double linear, double noise) {
  const double srgb = 255.0 * std::pow(std::clamp(linear, 0.0, 1.0), 1.0 / 2.2) + noise;
  return static_cast<std::uint8_t>(std::clamp(std::lround(srgb), 0L, 255L));
}

}  // namespace

Look look_for(std::uint64_t seed, const std::string& sequence, int camera) {
  Rng rng = Rng(seed).split("look/" + sequence);
  Look l;
  l.top = random_garment(rng);
  l.bottom = random_garment(rng);
  l.shoes = {random_colour(rng, 0.03, 0.35), 0.0, 0.0};
  const double tone = rng.uniform(0.25, 0.95);  // one of a range of skin tones
  l.skin = Eigen::Vector3d(0.95, 0.72, 0.58) * tone;
  l.long_sleeves = rng.uniform() < 0.5;
  l.radius_scale = rng.uniform(0.85, 1.2);
  l.torso_width = rng.uniform(0.9, 1.25);
  const double az = rng.uniform(0.0, 2.0 * std::numbers::pi);
  const double el = rng.uniform(20.0, 70.0) * std::numbers::pi / 180.0;
  l.light = {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
  l.light_intensity = rng.uniform(0.5, 1.0);
  l.ambient = rng.uniform(0.15, 0.4);
  Rng room = Rng(seed).split("room/" + sequence + "/" + std::to_string(camera));
  l.floor_a = random_colour(room, 0.1, 0.9);
  l.floor_b = random_colour(room, 0.1, 0.9);
  l.wall = random_colour(room, 0.1, 0.9);
  l.floor_tile = room.uniform(300.0, 800.0);
  l.noise_sigma = room.uniform(1.0, 6.0);
  Rng noise = Rng(seed).split("noise/" + sequence + "/" + std::to_string(camera));
  l.noise_seed = (static_cast<std::uint64_t>(noise.next32()) << 32) | noise.next32();
  return l;
}

std::uint64_t frame_noise_seed(const Look& look, Index frame) {
  // SplitMix64 of (stream, frame): independent streams per frame.
  std::uint64_t z = look.noise_seed + 0x9E3779B97F4A7C15ULL * static_cast<std::uint64_t>(frame + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

std::vector<Capsule> body_capsules(const std::vector<Eigen::Vector3d>& p, const Look& look) {
  ERD_CHECK(p.size() == 32, ErrorKind::kShape, "body_capsules: ", p.size(), " joints, expected 32");
  const double s = look.radius_scale;
  const Garment* top = &look.top;
  const Garment* bottom = &look.bottom;
  const Garment* shoes = &look.shoes;
  const Garment* forearm = look.long_sleeves ? top : nullptr;
  std::vector<Capsule> c;
  auto add = [&](Index i, Index j, double r, const Garment* g) {
    c.push_back({p[static_cast<std::size_t>(i)], p[static_cast<std::size_t>(j)], r * s, g});
  };
  // Both sides alike (docs/spec/video.md 4.3): the same radii and garments for left and right.
  for (const auto& [hip, knee, ankle, toe, tip] :
       {std::array<Index, 5>{1, 2, 3, 4, 5}, std::array<Index, 5>{6, 7, 8, 9, 10}}) {
    add(hip, knee, 70, bottom);
    add(knee, ankle, 50, bottom);
    add(ankle, toe, 40, shoes);
    add(toe, tip, 30, shoes);
  }
  add(1, 6, 95, bottom);
  add(0, 12, 125 * look.torso_width, top);
  add(12, 13, 135 * look.torso_width, top);
  add(17, 25, 65, top);
  add(13, 14, 45, nullptr);
  add(14, 15, 95, nullptr);
  for (const auto& [shoulder, elbow, wrist, hand] :
       {std::array<Index, 4>{17, 18, 19, 22}, std::array<Index, 4>{25, 26, 27, 30}}) {
    add(shoulder, elbow, 45, top);
    add(elbow, wrist, 37, forearm);
    // Hands of one length on both sides: the skeleton's are 100 and 137.5 mm
    // (docs/spec/video.md 2.3).
    const Eigen::Vector3d w = p[static_cast<std::size_t>(wrist)];
    const Eigen::Vector3d dir = (p[static_cast<std::size_t>(hand)] - w).normalized();
    c.push_back({w, w + 90.0 * dir, 32 * s, nullptr});
  }
  return c;
}

bool Solid::contains(const Eigen::Vector3d& p, double margin) const {
  const Eigen::Vector3d q = to_local(*this, p - centre);
  if (shape == Shape::kCylinder) {
    const double r = half.x() + margin;
    return q.x() * q.x() + q.y() * q.y() <= r * r && std::abs(q.z()) <= half.z() + margin;
  }
  return (q.cwiseAbs() - half).maxCoeff() <= margin;
}

namespace {

// The light reaching each pixel of the crop (linear RGB, before the sensor) and the depth of
// the nearest hit of the body or a solid.
struct Radiance {
  std::vector<Eigen::Vector3d> light;
  std::vector<double> depth;
};

// The pixels [x0, x1] x [y0, y1] of the crop whose rays may meet a primitive (empty: x0 > x1).
struct PixelRect {
  Index x0, x1, y0, y1;
};

PixelRect rect_around(const Camera& crop, double x_lo, double x_hi, double y_lo, double y_hi) {
  return {std::max<Index>(0, static_cast<Index>(std::floor(x_lo))),
          std::min<Index>(crop.width - 1, static_cast<Index>(std::ceil(x_hi))),
          std::max<Index>(0, static_cast<Index>(std::floor(y_lo))),
          std::min<Index>(crop.height - 1, static_cast<Index>(std::ceil(y_hi)))};
}

// A solid's pixels: the projected corners of its bounding box, or the whole crop when a corner
// lies behind the camera.
PixelRect rect_of(const Camera& crop, const Solid& s) {
  double x_lo = kInf, x_hi = -kInf, y_lo = kInf, y_hi = -kInf;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d corner((k & 1) != 0 ? 1 : -1, (k & 2) != 0 ? 1 : -1,
                                 (k & 4) != 0 ? 1 : -1);
    const Eigen::Vector3d local = s.shape == Solid::Shape::kBox
                                      ? Eigen::Vector3d(corner.cwiseProduct(s.half))
                                      : Eigen::Vector3d(corner.cwiseProduct(
                                            Eigen::Vector3d(s.half.x(), s.half.x(), s.half.z())));
    const Eigen::Vector3d w = s.centre + to_world(s, local);
    if (crop.to_camera(w).z() <= 1.0) return {0, crop.width - 1, 0, crop.height - 1};
    const Eigen::Vector2d p = crop.project(w);
    x_lo = std::min(x_lo, p.x());
    x_hi = std::max(x_hi, p.x());
    y_lo = std::min(y_lo, p.y());
    y_hi = std::max(y_hi, p.y());
  }
  return rect_around(crop, x_lo - 1.0, x_hi + 1.0, y_lo - 1.0, y_hi + 1.0);
}

// Every pixel of the rectangle keeps the nearer of its hit so far and `hit(ray)`, labelled k.
template <typename Hit>
void z_test(const Camera& crop, const PixelRect& r, int k, const Hit& hit,
            std::vector<double>& t_hit, std::vector<int>& which) {
  for (Index y = r.y0; y <= r.y1; ++y) {
    for (Index x = r.x0; x <= r.x1; ++x) {
      const Eigen::Vector3d d =
          crop.ray(static_cast<double>(x) + 0.5, static_cast<double>(y) + 0.5);
      const double t = hit(d);
      const auto i = static_cast<std::size_t>(y * crop.width + x);
      if (t < t_hit[i]) {
        t_hit[i] = t;
        which[i] = k;
      }
    }
  }
}

Radiance cast(const std::vector<Eigen::Vector3d>& joints, const Camera& crop, const Look& look,
              std::span<const Solid> solids) {
  const Index W = crop.width, H = crop.height;
  const std::vector<Capsule> body = body_capsules(joints, look);
  const auto n = static_cast<std::size_t>(W * H);
  std::vector<double> t_hit(n, kInf);
  std::vector<int> which(n, -1);  // a capsule, body.size() + a solid, or -1 (the room)
  const Eigen::Vector3d o = crop.center;
  // Each capsule tests only the pixels of its projected bounding rectangle.
  for (std::size_t k = 0; k < body.size(); ++k) {
    const Capsule& c = body[k];
    const double za = crop.to_camera(c.a).z(), zb = crop.to_camera(c.b).z();
    if (std::min(za, zb) <= c.radius) continue;  // behind or around the camera
    const Eigen::Vector2d pa = crop.project(c.a), pb = crop.project(c.b);
    const double pr = c.radius * std::max(crop.fx, crop.fy) / (std::min(za, zb) - c.radius) + 1.0;
    z_test(
        crop,
        rect_around(crop, std::min(pa.x(), pb.x()) - pr, std::max(pa.x(), pb.x()) + pr,
                    std::min(pa.y(), pb.y()) - pr, std::max(pa.y(), pb.y()) + pr),
        static_cast<int>(k), [&](const Eigen::Vector3d& d) { return intersect(o, d, c); }, t_hit,
        which);
  }
  for (std::size_t k = 0; k < solids.size(); ++k) {
    z_test(
        crop, rect_of(crop, solids[k]), static_cast<int>(body.size() + k),
        [&](const Eigen::Vector3d& d) { return intersect(o, d, solids[k], nullptr); }, t_hit,
        which);
  }
  Radiance out{std::vector<Eigen::Vector3d>(n), std::vector<double>(n, kInf)};
  for (Index y = 0; y < H; ++y) {
    for (Index x = 0; x < W; ++x) {
      const auto i = static_cast<std::size_t>(y * W + x);
      const Eigen::Vector3d d =
          crop.ray(static_cast<double>(x) + 0.5, static_cast<double>(y) + 0.5);
      Eigen::Vector3d albedo, normal;
      if (which[i] >= static_cast<int>(body.size())) {
        const Solid& s = solids[static_cast<std::size_t>(which[i]) - body.size()];
        intersect(o, d, s, &normal);
        albedo = s.colour;
        out.depth[i] = crop.to_camera(o + t_hit[i] * d).z();
      } else if (which[i] >= 0) {
        const Capsule& c = body[static_cast<std::size_t>(which[i])];
        const Eigen::Vector3d hit = o + t_hit[i] * d;
        const Eigen::Vector3d ba = c.b - c.a;
        const double len2 = ba.squaredNorm();
        const double u = len2 > 0 ? std::clamp((hit - c.a).dot(ba) / len2, 0.0, 1.0) : 0.0;
        normal = (hit - (c.a + u * ba)).normalized();
        if (c.garment == nullptr) {
          albedo = look.skin;
        } else {
          albedo = c.garment->colour;
          if (c.garment->stripe_period > 0) {
            // Stripes across the limb, fixed to it: they move with the limb (optical flow).
            const double along = u * std::sqrt(len2);
            albedo *= 1.0 - c.garment->stripe_contrast *
                                (0.5 + 0.5 * std::sin(2.0 * std::numbers::pi * along /
                                                      c.garment->stripe_period));
          }
        }
        out.depth[i] = crop.to_camera(hit).z();
      } else {
        // The room: floor z = 0 in tiles, four walls and a ceiling, all static.
        double best = kInf;
        Eigen::Vector3d nrm(0, 0, 1);
        auto plane = [&](double t, const Eigen::Vector3d& nn) {
          if (t > 1e-6 && t < best) {
            best = t;
            nrm = nn;
          }
        };
        if (d.z() < 0) plane(-o.z() / d.z(), {0, 0, 1});
        if (d.z() > 0) plane((kCeiling - o.z()) / d.z(), {0, 0, -1});
        if (d.x() != 0) {
          plane((kRoomHalf - o.x()) / d.x(), {-1, 0, 0});
          plane((-kRoomHalf - o.x()) / d.x(), {1, 0, 0});
        }
        if (d.y() != 0) {
          plane((kRoomHalf - o.y()) / d.y(), {0, -1, 0});
          plane((-kRoomHalf - o.y()) / d.y(), {0, 1, 0});
        }
        const Eigen::Vector3d hit = o + best * d;
        normal = nrm;
        if (nrm.z() > 0.5) {
          const auto tx = static_cast<long>(std::floor(hit.x() / look.floor_tile));
          const auto ty = static_cast<long>(std::floor(hit.y() / look.floor_tile));
          albedo = ((tx + ty) & 1) != 0 ? look.floor_a : look.floor_b;
        } else {
          albedo = look.wall * (0.85 + 0.15 * std::clamp(hit.z() / kCeiling, 0.0, 1.0));
        }
      }
      const double shade =
          look.ambient + look.light_intensity * std::max(0.0, normal.dot(look.light));
      out.light[i] = albedo * shade;
    }
  }
  return out;
}

}  // namespace

RenderedCrop render_person(const std::vector<Eigen::Vector3d>& joints, const Camera& crop,
                           const Look& look, std::uint64_t noise_seed, const Scene& scene) {
  const Index W = crop.width, H = crop.height;
  ERD_CHECK(W >= 1 && H >= 1, ErrorKind::kInvalidArgument, "render_person: empty crop");
  ERD_CHECK(scene.blur_samples >= 1, ErrorKind::kInvalidArgument,
            "render_person: ", scene.blur_samples, " blur samples, expected at least 1");
  ERD_CHECK(scene.before == nullptr || scene.before->size() == joints.size(), ErrorKind::kShape,
            "render_person: the pose before has ", scene.before ? scene.before->size() : 0,
            " joints, this one ", joints.size());
  Radiance r = cast(joints, crop, look, scene.solids);
  const Index samples = scene.before != nullptr ? scene.blur_samples : 1;
  if (samples > 1) {
    // A shutter open over the whole interval: the box filter of the light, in linear units as
    // a sensor integrates it; the sensor noise comes once, after.
    std::vector<Eigen::Vector3d> pose(joints.size());
    for (Index k = 1; k < samples; ++k) {
      const double s = static_cast<double>(k) / static_cast<double>(samples);
      for (std::size_t j = 0; j < joints.size(); ++j)
        pose[j] = (*scene.before)[j] + s * (joints[j] - (*scene.before)[j]);
      const Radiance sub = cast(pose, crop, look, scene.solids);
      for (std::size_t i = 0; i < r.light.size(); ++i) r.light[i] += sub.light[i];
    }
    for (Eigen::Vector3d& l : r.light) l /= static_cast<double>(samples);
  }
  RenderedCrop out{io::Image(W, H), std::move(r.depth)};
  Rng noise(noise_seed);
  for (Index y = 0; y < H; ++y) {
    for (Index x = 0; x < W; ++x) {
      const Eigen::Vector3d& l = r.light[static_cast<std::size_t>(y * W + x)];
      io::Rgb& px = out.image.at(x, y);
      px.r = to_byte(l.x(), look.noise_sigma * noise.normal());
      px.g = to_byte(l.y(), look.noise_sigma * noise.normal());
      px.b = to_byte(l.z(), look.noise_sigma * noise.normal());
    }
  }
  return out;
}

io::Image downsample2(const io::Image& image) {
  const Index W = image.width() / 2, H = image.height() / 2;
  io::Image out(W, H);
  for (Index y = 0; y < H; ++y) {
    for (Index x = 0; x < W; ++x) {
      int r = 0, g = 0, b = 0;
      for (Index dy = 0; dy < 2; ++dy) {
        for (Index dx = 0; dx < 2; ++dx) {
          const io::Rgb& p = image.at(2 * x + dx, 2 * y + dy);
          r += p.r;
          g += p.g;
          b += p.b;
        }
      }
      out.at(x, y) = {static_cast<std::uint8_t>((r + 2) / 4),
                      static_cast<std::uint8_t>((g + 2) / 4),
                      static_cast<std::uint8_t>((b + 2) / 4)};
    }
  }
  return out;
}

}  // namespace erd::video
