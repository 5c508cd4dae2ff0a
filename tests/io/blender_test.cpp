// The Blender integration test (docs/spec/formats.md 2.4, 3.10): a Human3.6M clip exported by erd
// is imported by Blender's own BVH add-on (Debian's blender 3.4, headless, default settings), and
// every bone's world position in Blender equals our forward kinematics of the exp maps.
#include <cstdlib>
#include <fstream>
#include <iostream>

#include <gtest/gtest.h>

#include "erd/data/h36m.h"
#include "erd/io/atomic_file.h"
#include "erd/io/bvh.h"
#include "erd/io/bvh_h36m.h"
#include "erd/io/json.h"
#include "erd/kinematics/forward_kinematics.h"

#include "tests/test_util.h"

namespace erd::io {
namespace {

TEST(Blender, ImportsOurBvhToOurForwardKinematicsOnRealData) {
  ERD_REQUIRE_DATA(dir);
  if (std::system("blender -b --version > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "blender not installed (apt install blender)";
  const data::H36mDataset d(dir);
  const Frames raw = d.load({5, "walking", 1}).frames.slice_rows(0, 300);
  const Bvh bvh = h36m_to_bvh(raw, {50.0, false, 1.0});
  erd::testing::TempDir tmp;
  const auto file = tmp.path() / "walk.bvh", json = tmp.path() / "walk.json";
  write_file_atomic(file, format_bvh(bvh));
  const std::vector<Index> frames = {0, 57, 133, 299};
  std::string cmd = "blender -b --factory-startup --python " + std::string(ERD_SOURCE_DIR) +
                    "/tools/blender/bvh_positions.py -- " + file.string() + " " + json.string();
  for (Index k : frames) cmd += " " + std::to_string(k);
  ASSERT_EQ(std::system((cmd + " > " + (tmp.path() / "blender.log").string() + " 2>&1").c_str()),
            0);
  std::ifstream in(json);
  const JsonValue v =
      parse_json(std::string((std::istreambuf_iterator<char>(in)), {}), "walk.json");
  const JsonValue* bones = v.find("bones");
  ASSERT_NE(bones, nullptr);
  const Frames ref = kinematics::global_joint_positions(kinematics::h36m_skeleton(), raw);
  Index compared = 0;
  double worst = 0.0;
  for (std::size_t j = 0; j < bvh.nodes.size(); ++j) {
    if (bvh.nodes[j].end_site) continue;  // End Sites are not bones in Blender
    const JsonValue* b = bones->find(bvh.nodes[j].name);
    ASSERT_NE(b, nullptr) << bvh.nodes[j].name;
    for (std::size_t f = 0; f < frames.size(); ++f) {
      const auto& p = b->as_array()[f].as_array();
      const Index t = frames[f], J = static_cast<Index>(j);
      // Blender's default import (Forward -Z, Up Y): file (x, y, z) -> Blender (x, -z, y).
      const double dx = p[0].as_double() - ref(t, 3 * J);
      const double dy = p[1].as_double() + ref(t, 3 * J + 2);
      const double dz = p[2].as_double() - ref(t, 3 * J + 1);
      worst = std::max(worst, std::sqrt(dx * dx + dy * dy + dz * dz));
      ++compared;
    }
  }
  // 25 bones (docs/spec/formats.md 2.4).
  EXPECT_EQ(compared, 25 * static_cast<Index>(frames.size()));
  // Blender keeps poses in float32: metres of motion in millimetres leave ~1e-3 mm of rounding.
  EXPECT_LT(worst, 0.01) << "mm";
  std::cout << "largest distance Blender - our FK over " << compared << " bone positions: " << worst
            << " mm\n";
}

}  // namespace
}  // namespace erd::io
