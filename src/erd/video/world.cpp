#include "erd/video/world.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>

#include <Eigen/Geometry>

#include "erd/core/error.h"
#include "erd/core/rng.h"
#include "erd/kinematics/forward_kinematics.h"
#include "erd/kinematics/skeleton.h"

namespace erd::video {
namespace {

constexpr Index kFootPoints[] = {3, 4, 5, 8, 9, 10};  // ankles, toe bases, toe ends
constexpr double kDeg = std::numbers::pi / 180.0;

Eigen::Vector3d random_colour(Rng& rng, double lo, double hi) {
  return {rng.uniform(lo, hi), rng.uniform(lo, hi), rng.uniform(lo, hi)};
}

double percentile(std::vector<double> v, double q) {
  const auto k = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

// Per sampled frame, the lowest foot point along u.
std::vector<double> lowest_feet(const std::vector<std::vector<Eigen::Vector3d>>& sample,
                                const Eigen::Vector3d& u) {
  std::vector<double> out;
  out.reserve(sample.size());
  for (const auto& p : sample) {
    double low = std::numeric_limits<double>::infinity();
    for (Index j : kFootPoints) low = std::min(low, u.dot(p[static_cast<std::size_t>(j)]));
    out.push_back(low);
  }
  return out;
}

// The spread between the 5th and 40th percentiles of the lowest foot point: small when at
// least 40 % of frames have a foot on a floor perpendicular to u (docs/spec/video.md 2.4 step 2).
double floor_cost(const std::vector<std::vector<Eigen::Vector3d>>& sample,
                  const Eigen::Vector3d& u) {
  const std::vector<double> low = lowest_feet(sample, u);
  return percentile(low, 0.40) - percentile(low, 0.05);
}

// A unit vector at angle `tilt` from m, at azimuth `azimuth` around it.
Eigen::Vector3d around(const Eigen::Vector3d& m, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                       double tilt, double azimuth) {
  return (std::cos(tilt) * m + std::sin(tilt) * (std::cos(azimuth) * a + std::sin(azimuth) * b))
      .normalized();
}

// The bones of every frame scaled: joint j moves to its scaled parent plus s_j times its old
// bone; the root keeps its start and its path is scaled by the legs' factor (thigh and shin).
void scale_bones(std::vector<std::vector<Eigen::Vector3d>>& joints, std::span<const double> s) {
  const auto& skeleton = kinematics::h36m_skeleton();
  const double legs = (s[2] + s[3]) / 2.0;
  const Eigen::Vector3d start = joints.front()[0];
  std::vector<Eigen::Vector3d> old;
  for (auto& p : joints) {
    old = p;
    p[0] = start + legs * (old[0] - start);
    for (std::size_t j = 1; j < p.size(); ++j) {
      const auto parent = static_cast<std::size_t>(skeleton.joint(static_cast<Index>(j)).parent);
      p[j] = p[parent] + s[j] * (old[j] - old[parent]);
    }
  }
}

}  // namespace

std::array<double, 32> bone_scales(std::uint64_t seed, int subject, double amount) {
  ERD_CHECK(amount >= 0.0 && amount < 0.5, ErrorKind::kInvalidArgument, "bone_scales: amount ",
            amount, ", expected [0, 0.5)");
  Rng rng = Rng(seed).split("bones/S" + std::to_string(subject));
  const double body = rng.uniform(-1.0, 1.0);
  std::array<double, 32> u{};
  for (double& v : u) v = rng.uniform(-1.0, 1.0);
  // Left bones take their right twin's draw (right 1-5 and 24-31, left 6-10 and 16-23).
  const auto twin = [](std::size_t j) {
    return j >= 6 && j <= 10 ? j - 5 : j >= 16 && j <= 23 ? j + 8 : j;
  };
  std::array<double, 32> out{};
  out[0] = 1.0;
  for (std::size_t j = 1; j < out.size(); ++j) out[j] = 1.0 + amount * (body + u[twin(j)]) / 2.0;
  return out;
}

WorldMotion place_in_world(const Frames& raw, std::uint64_t seed, double foot_radius,
                           std::span<const double> bone_scale) {
  ERD_CHECK(raw.cols() == kinematics::kH36mDims && raw.rows() >= 2, ErrorKind::kShape,
            "place_in_world: needs [T >= 2, 99] exp-map frames, got ", raw.rows(), "x", raw.cols());
  const auto& skeleton = kinematics::h36m_skeleton();
  ERD_CHECK(bone_scale.empty() || static_cast<Index>(bone_scale.size()) == skeleton.size(),
            ErrorKind::kShape, "place_in_world: ", bone_scale.size(), " bone scales, expected ",
            skeleton.size());
  const Frames fk = kinematics::global_joint_positions(skeleton, raw);
  const Index T = raw.rows(), J = skeleton.size();
  std::vector<std::vector<Eigen::Vector3d>> joints(static_cast<std::size_t>(T));
  for (Index t = 0; t < T; ++t) {
    auto& p = joints[static_cast<std::size_t>(t)];
    p.resize(static_cast<std::size_t>(J));
    for (Index j = 0; j < J; ++j)
      p[static_cast<std::size_t>(j)] = {fk(t, 3 * j), fk(t, 3 * j + 1), fk(t, 3 * j + 2)};
  }
  // Every 10th frame is enough for the fit (docs/spec/video.md 2.4 step 1).
  std::vector<std::vector<Eigen::Vector3d>> sample;
  Eigen::Vector3d spine = Eigen::Vector3d::Zero();
  for (Index t = 0; t < T; t += 10) {
    sample.push_back(joints[static_cast<std::size_t>(t)]);
    spine += sample.back()[13] - sample.back()[0];
  }
  const Eigen::Vector3d m = spine.normalized();
  const Eigen::Vector3d a = m.unitOrthogonal(), b = m.cross(a);
  // Candidates within 35 degrees of the mean spine on a ~0.5 degree grid; among those within
  // 3 mm of the best cost, the one closest to the spine (this settles static sequences).
  struct Candidate {
    Eigen::Vector3d u;
    double tilt, cost;
  };
  std::vector<Candidate> candidates;
  for (double tilt = 0.0; tilt <= 35.0 + 1e-9; tilt += 0.5) {
    const int steps =
        tilt == 0.0 ? 1 : static_cast<int>(std::ceil(360.0 * std::sin(tilt * kDeg) / 0.5));
    for (int k = 0; k < steps; ++k) {
      const Eigen::Vector3d u = around(m, a, b, tilt * kDeg, 2.0 * std::numbers::pi * k / steps);
      candidates.push_back({u, tilt, floor_cost(sample, u)});
    }
  }
  double best = std::numeric_limits<double>::infinity();
  for (const auto& c : candidates) best = std::min(best, c.cost);
  const Candidate* chosen = nullptr;
  for (const auto& c : candidates) {
    if (c.cost <= best + 3.0 && (chosen == nullptr || c.tilt < chosen->tilt)) chosen = &c;
  }
  // Refine around the choice on a 0.1 degree grid (within its 0.5 degree cell).
  Eigen::Vector3d up = chosen->u;
  double up_cost = chosen->cost;
  const Eigen::Vector3d ua = up.unitOrthogonal(), ub = up.cross(ua);
  for (double tilt = 0.1; tilt <= 0.5 + 1e-9; tilt += 0.1) {
    for (int k = 0; k < 16; ++k) {
      const Eigen::Vector3d u =
          around(chosen->u, ua, ub, tilt * kDeg, 2.0 * std::numbers::pi * k / 16);
      const double cost = floor_cost(sample, u);
      if (cost < up_cost - 1e-9) {
        up = u;
        up_cost = cost;
      }
    }
  }
  WorldMotion out;
  out.up_fk = up;
  out.floor_cost = up_cost;
  Rng rng = Rng(seed).split("world-yaw");
  out.yaw = 2.0 * std::numbers::pi * rng.uniform();
  const Eigen::Matrix3d level =
      Eigen::Quaterniond::FromTwoVectors(up, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(out.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * level;
  double floor = percentile(lowest_feet(sample, up), 0.05);
  for (auto& p : joints)
    for (auto& q : p) q = R * q;
  if (!bone_scale.empty()) {
    // Longer legs lift the whole body: the floor is found again on the scaled feet.
    scale_bones(joints, bone_scale);
    sample.clear();
    for (Index t = 0; t < T; t += 10) sample.push_back(joints[static_cast<std::size_t>(t)]);
    floor = percentile(lowest_feet(sample, Eigen::Vector3d::UnitZ()), 0.05);
  }
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  for (auto& p : joints) {
    xmin = std::min(xmin, p[0].x());
    xmax = std::max(xmax, p[0].x());
    ymin = std::min(ymin, p[0].y());
    ymax = std::max(ymax, p[0].y());
  }
  const Eigen::Vector3d shift(-(xmin + xmax) / 2.0, -(ymin + ymax) / 2.0, foot_radius - floor);
  for (auto& p : joints)
    for (auto& q : p) q += shift;
  out.joints = std::move(joints);
  return out;
}

namespace {

// Seated on something (furniture_for): the pelvis at chair height and both thighs near
// horizontal, the knees off the floor (kneeling and sitting on the heels are not seated).
bool seated(const std::vector<Eigen::Vector3d>& p) {
  return p[0].z() > 400.0 && p[0].z() < 850.0 && p[1].z() - p[2].z() < 300.0 &&
         p[6].z() - p[7].z() < 300.0 && std::min(p[2].z(), p[7].z()) > 250.0;
}

// The frames [first, last] of the longest seated stretch, gaps up to 0.5 s bridged (the actor
// shifting on the seat); last < first when there is none.
std::pair<std::size_t, std::size_t> longest_seated(
    const std::vector<std::vector<Eigen::Vector3d>>& joints) {
  constexpr std::size_t kGap = 25;  // 50 fps frames
  std::pair<std::size_t, std::size_t> best{1, 0};
  std::size_t first = 0, last = 0;
  bool open = false;
  for (std::size_t t = 0; t < joints.size(); ++t) {
    if (!seated(joints[t])) continue;
    if (!open || t > last + kGap) {
      first = t;
      open = true;
    }
    last = t;
    if (best.second < best.first || last - first > best.second - best.first) best = {first, last};
  }
  return best;
}

// A crouch also has the pelvis low and the thighs level, but the knees folded and the feet
// under the pelvis. Measured over the stretches found by `seated` (S5-S11): chair sitting has
// a median knee angle of 86-124 degrees and the ankles 230-480 mm (horizontally) from the
// pelvis; crouches in takingphoto, waiting, purchases and walkingdog 36-62 degrees and
// 115-220 mm.
bool chair_like(const std::vector<std::vector<Eigen::Vector3d>>& joints, std::size_t first,
                std::size_t last) {
  std::vector<double> angle, reach;
  for (std::size_t t = first; t <= last; ++t) {
    const auto& p = joints[t];
    for (const auto& [hip, knee, ankle] :
         {std::array<std::size_t, 3>{1, 2, 3}, std::array<std::size_t, 3>{6, 7, 8}}) {
      const double c = (p[hip] - p[knee]).normalized().dot((p[ankle] - p[knee]).normalized());
      angle.push_back(std::acos(std::clamp(c, -1.0, 1.0)) / kDeg);
      reach.push_back((p[ankle] - p[0]).head<2>().norm());
    }
  }
  return percentile(angle, 0.5) > 75.0 && percentile(reach, 0.5) > 225.0;
}

// A box of the given size with its base centre at (forward, left) of `origin` in the seat's
// frame (f forward, l left) and its bottom at height z0.
Solid box_at(const Eigen::Vector3d& origin, const Eigen::Vector2d& f, double forward, double left,
             double z0, const Eigen::Vector3d& size, const Eigen::Vector3d& colour) {
  const Eigen::Vector2d l(-f.y(), f.x());
  const Eigen::Vector2d c = origin.head<2>() + forward * f + left * l;
  return {Solid::Shape::kBox,
          {c.x(), c.y(), z0 + size.z() / 2},
          size / 2,
          std::atan2(f.y(), f.x()),
          colour};
}

Solid cylinder_at(const Eigen::Vector3d& origin, const Eigen::Vector2d& f, double forward,
                  double left, double z0, double radius, double height,
                  const Eigen::Vector3d& colour) {
  const Eigen::Vector2d l(-f.y(), f.x());
  const Eigen::Vector2d c = origin.head<2>() + forward * f + left * l;
  return {Solid::Shape::kCylinder,
          {c.x(), c.y(), z0 + height / 2},
          {radius, radius, height / 2},
          0.0,
          colour};
}

// The frames in which some joint lies inside one of the solids grown by `margin`; frames in
// [skip_first, skip_last] do not count for the first `skipped` solids.
std::size_t collisions(const std::vector<std::vector<Eigen::Vector3d>>& joints,
                       std::span<const Solid> solids, std::span<const Index> points, double margin,
                       std::size_t skipped = 0, std::size_t skip_first = 1,
                       std::size_t skip_last = 0) {
  std::size_t frames = 0;
  for (std::size_t t = 0; t < joints.size(); ++t) {
    const bool skip = t >= skip_first && t <= skip_last;
    bool hit = false;
    for (std::size_t k = skip ? skipped : 0; k < solids.size() && !hit; ++k)
      for (const Index j : points)
        hit = hit || solids[k].contains(joints[t][static_cast<std::size_t>(j)], margin);
    frames += hit ? 1 : 0;
  }
  return frames;
}

// The joints the furniture must keep clear of: the seat the knees and feet (the hips may sink
// into it a little, as into a cushion); the backrest the torso; the table the legs, torso,
// head and shoulders, but not the arms (hands rest on or under a table).
constexpr Index kLowerLegPoints[] = {2, 3, 4, 5, 7, 8, 9, 10};
constexpr Index kTorsoPoints[] = {0, 11, 12, 13, 14, 15};
constexpr Index kTablePoints[] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 17, 25};

}  // namespace

std::vector<Solid> furniture_for(const std::vector<std::vector<Eigen::Vector3d>>& joints,
                                 std::uint64_t seed, const std::string& sequence) {
  ERD_CHECK(!joints.empty() && joints.front().size() == 32, ErrorKind::kShape,
            "furniture_for: needs [T >= 1][32] joints");
  // Every draw is made up front, in one order, so that the choices do not shift each other.
  Rng rng = Rng(seed).split("furniture/" + sequence);
  const bool stool_first = rng.uniform() < 0.5, table = rng.uniform() < 0.5,
             painted = rng.uniform() < 0.5;
  const double wood = rng.uniform(0.4, 1.0);
  const Eigen::Vector3d paint = random_colour(rng, 0.1, 0.8);
  const Eigen::Vector3d seat_colour = painted ? paint : Eigen::Vector3d(0.45, 0.27, 0.12) * wood;
  const Eigen::Vector3d table_colour(rng.uniform(0.3, 0.85), rng.uniform(0.25, 0.7),
                                     rng.uniform(0.15, 0.6));
  const auto [first, last] = longest_seated(joints);
  if (last < first || last - first < 100 || !chair_like(joints, first, last))
    return {};  // 2 s at 50 fps
  // The seat's frame: the median pelvis of the stretch, facing along the thighs.
  std::vector<double> xs, ys, hip_z, knee_z;
  Eigen::Vector2d thighs = Eigen::Vector2d::Zero();
  for (std::size_t t = first; t <= last; ++t) {
    const auto& p = joints[t];
    xs.push_back(p[0].x());
    ys.push_back(p[0].y());
    hip_z.push_back(std::min({p[0].z(), p[1].z(), p[6].z()}));
    knee_z.push_back(std::max(p[2].z(), p[7].z()));
    thighs += (p[2] + p[7] - p[1] - p[6]).head<2>();
  }
  const Eigen::Vector3d origin(percentile(xs, 0.5), percentile(ys, 0.5), 0.0);
  const Eigen::Vector2d f = thighs.normalized();
  // The seat top 60 mm under the lower hips (10th percentile), so the thighs (radius 60-84 mm)
  // rest on it and the buttocks sink in a little rather than float.
  const double seat = std::max(300.0, percentile(hip_z, 0.10) - 60.0);
  // The backrest behind the torso's rearmost joint by the widest torso radius (125 mm x 1.25
  // torso width x 1.2 radius scale = 190 mm).
  double back = 0.0;
  for (std::size_t t = first; t <= last; ++t)
    for (const Index j : kTorsoPoints)
      back = std::min(back,
                      (joints[t][static_cast<std::size_t>(j)].head<2>() - origin.head<2>()).dot(f));
  back -= 190.0;
  // The seat slab first: a foot drawn up onto the seat while sitting is no collision, so the
  // slab is tested only outside the stretch. A glitch of under 1 % of the frames is let pass
  // (a foot grazing a chair leg for a moment).
  const std::size_t allowed = joints.size() / 100;
  // Copies: a lambda may not capture structured bindings (C++20 as Clang 14 implements it).
  const std::size_t seated_first = first, seated_last = last;
  const auto fits = [&](std::span<const Solid> solids, std::size_t slabs) {
    return collisions(joints, solids, kLowerLegPoints, 0.0, slabs, seated_first, seated_last) <=
           allowed;
  };
  std::vector<Solid> room;
  for (const bool stool : {stool_first, !stool_first}) {
    std::vector<Solid> s;
    if (stool) {
      s.push_back(cylinder_at(origin, f, 40, 0, seat - 50, 190, 50, seat_colour));
      s.push_back(cylinder_at(origin, f, 40, 0, 20, 30, seat - 70, seat_colour));
      s.push_back(cylinder_at(origin, f, 40, 0, 0, 210, 20, seat_colour));
    } else {
      const double front = 240.0, width = 460.0;
      s.push_back(box_at(origin, f, (front + back) / 2, 0, seat - 40, {front - back, width, 40},
                         seat_colour));
      for (const double fw : {back + 25, front - 25})
        for (const double lw : {-width / 2 + 25, width / 2 - 25})
          s.push_back(box_at(origin, f, fw, lw, 0, {36, 36, seat - 40}, seat_colour));
      // A backrest the torso leans into would cut it: then the chair goes without one.
      const Solid rest = box_at(origin, f, back + 15, 0, seat, {30, width, 420}, seat_colour);
      if (collisions(joints, std::span<const Solid>(&rest, 1), kTorsoPoints, 120.0) <= allowed)
        s.push_back(rest);
    }
    // A seat the actor walks through is none; try the other kind, whose legs stand elsewhere.
    if (fits(s, 1)) {
      room = std::move(s);
      break;
    }
  }
  if (room.empty() || !table) return room;
  // The table: its top above the knees (720 mm, higher for high knees), its near edge in front
  // of the chest, pushed away until no leg, torso or head joint comes within 40 mm of it.
  const double top = std::max(720.0, percentile(knee_z, 0.95) + 150.0);
  double chest = 0.0;
  for (std::size_t t = first; t <= last; ++t)
    chest = std::max(chest, (joints[t][13].head<2>() - origin.head<2>()).dot(f));
  const double depth = 800.0, width = 1200.0;
  for (double near = std::max(250.0, chest + 200.0); near <= 850.0; near += 100.0) {
    std::vector<Solid> t{
        box_at(origin, f, near + depth / 2, 0, top - 35, {depth, width, 35}, table_colour)};
    for (const double fw : {near + 60, near + depth - 60})
      for (const double lw : {-width / 2 + 60, width / 2 - 60})
        t.push_back(cylinder_at(origin, f, fw, lw, 0, 25, top - 35, table_colour));
    if (collisions(joints, t, kTablePoints, 40.0) > allowed) continue;
    room.insert(room.end(), t.begin(), t.end());
    break;
  }
  return room;
}

}  // namespace erd::video
