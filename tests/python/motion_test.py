"""The Python module's motion bindings (python/motion.cpp): rotations, skeletons, forward
kinematics, BVH, images and rendering, on synthetic motion; every call once with real shapes,
and wrong shapes refused with the library's messages."""
import shutil
import unittest

import numpy as np

import erd
from test_util import TempDirTest, synthetic_motion


class Rotations(TempDirTest):
    def setUp(self):
        super().setUp()
        # Angles below pi, away from the exp map's kink at |r| = pi.
        self.r = np.random.default_rng(1).uniform(-1.0, 1.0, size=(4, 5, 3))

    def test_round_trip_over_leading_dims(self):
        R = erd.expmap_to_rotmat(self.r)
        self.assertEqual(R.shape, (4, 5, 3, 3))
        np.testing.assert_allclose(R @ np.swapaxes(R, -1, -2), np.broadcast_to(np.eye(3), R.shape),
                                   atol=1e-12)
        np.testing.assert_allclose(erd.rotmat_to_expmap(R), self.r, atol=1e-12)
        q = erd.expmap_to_quat(self.r)
        self.assertEqual(q.shape, (4, 5, 4))
        np.testing.assert_allclose(np.linalg.norm(q, axis=-1), 1.0, atol=1e-12)
        np.testing.assert_allclose(erd.quat_to_expmap(q), self.r, atol=1e-12)
        for order in ("XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"):
            e = erd.rotmat_to_euler(R, order)
            np.testing.assert_allclose(erd.euler_to_rotmat(e, order), R, atol=1e-12)

    def test_follow_the_column_convention(self):
        # A quarter turn about z takes x to y.
        R = erd.expmap_to_rotmat([0.0, 0.0, np.pi / 2])
        np.testing.assert_allclose(R @ [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], atol=1e-12)
        np.testing.assert_allclose(erd.euler_to_rotmat([np.pi / 2, 0.0, 0.0], "ZYX"), R,
                                   atol=1e-12)

    def test_refuse_bad_shapes_and_orders(self):
        self.assertRaisesErd("shape error", "expmap_to_rotmat: r has shape (2, 4), expected "
                             "[..., 3]", erd.expmap_to_rotmat, np.zeros((2, 4)))
        self.assertRaisesErd("shape error", "rotmat_to_expmap: R has shape (3, 2), expected "
                             "[..., 3, 3]", erd.rotmat_to_expmap, np.zeros((3, 2)))
        self.assertRaisesErd("shape error", "quat_to_expmap: q has shape (3,), expected [..., 4]",
                             erd.quat_to_expmap, np.zeros(3))
        self.assertRaisesErd("invalid argument", 'Euler order "ABC": expected XYZ',
                             erd.euler_to_rotmat, np.zeros(3), "ABC")


class Kinematics(TempDirTest):
    def test_the_h36m_skeleton(self):
        s = erd.h36m_skeleton()
        self.assertEqual(len(s), 32)
        self.assertEqual(s.names[:2], ["Hips", "RightUpLeg"])
        self.assertEqual(s.parents[0], -1)
        self.assertEqual(s.offsets.shape, (32, 3))
        self.assertEqual(s.sides[1], "right")
        self.assertEqual(s.find("Hips"), 0)
        self.assertIsNone(s.find("Tail"))

    def test_rest_pose_sums_the_offsets(self):
        s = erd.Skeleton(["root", "spine", "head"], [-1, 0, 1],
                         [[0, 0, 0], [0, 100, 0], [0, 50, 0]], ["centre", "centre", "centre"])
        p = erd.joint_positions(np.zeros((2, 12), np.float32), skeleton=s)
        self.assertEqual(p.shape, (2, 3, 3))
        np.testing.assert_allclose(p[1], [[0, 0, 0], [0, 100, 0], [0, 150, 0]])
        # A root step of 10 mm along x a frame moves the body on the global trajectory.
        frames = np.zeros((3, 12), np.float32)
        frames[:, 0] = 10.0
        g = erd.joint_positions(frames, skeleton=s, root="global")
        np.testing.assert_allclose(g[:, 0, 0], [10.0, 20.0, 30.0])

    def test_h36m_poses(self):
        frames = synthetic_motion(5)
        p = erd.joint_positions(frames)
        self.assertEqual((p.dtype, p.shape), (np.float64, (5, 32, 3)))
        np.testing.assert_allclose(p[:, 0], 0.0)
        self.assertEqual(erd.joint_positions(frames, root="global").shape, (5, 32, 3))

    def test_refuse_bad_input(self):
        self.assertRaisesErd("shape error", "joint_positions: frame has 98 dims, the skeleton of "
                             "32 joints needs 99", erd.joint_positions, np.zeros((2, 98)))
        self.assertRaisesErd("invalid argument", 'joint_positions: root "world"; expected '
                             "relative or global", erd.joint_positions, np.zeros((2, 99)),
                             root="world")
        self.assertRaisesErd("invalid argument", "Skeleton: joint 1 (b) has parent 5",
                             erd.Skeleton, ["a", "b"], [-1, 5], np.zeros((2, 3)))
        self.assertRaisesErd("shape error", "Skeleton: 2 names, 1 parents, 2 offsets",
                             erd.Skeleton, ["a", "b"], [-1], np.zeros((2, 3)))
        self.assertRaisesErd("shape error", "Skeleton: offsets has shape (2, 2), expected "
                             "[joints, 3]", erd.Skeleton, ["a", "b"], [-1, 0], np.zeros((2, 2)))


class Bvh(TempDirTest):
    def test_round_trips_human36m_motion(self):
        frames = synthetic_motion(20)
        path = self.tmp / "walk.bvh"
        erd.write_bvh(path, frames, fps=25.0, root_steps=2.0)
        bvh = erd.read_bvh(path)
        self.assertEqual((bvh.frames, bvh.channels), (20, 78))
        self.assertAlmostEqual(bvh.frame_time, 0.04)
        self.assertEqual(bvh.values.shape, (20, 78))
        self.assertEqual(bvh.warnings, [])
        self.assertFalse(bvh.values.flags.writeable)
        self.assertEqual(bvh.nodes[0]["name"], "Hips")
        self.assertEqual(len(bvh.nodes[0]["channels"]), 6)
        self.assertEqual(bvh.positions(0).shape, (len(bvh.nodes), 3))
        self.assertEqual(erd.motion_to_bvh(frames, fps=25.0, root_steps=2.0).text(), bvh.text())
        motion, skeleton, fps = bvh.to_motion()
        self.assertEqual((motion.shape, len(skeleton), fps), ((20, 99), 32, 25.0))
        # The same body: positions agree to the 6 decimals of the file's degrees.
        np.testing.assert_allclose(erd.joint_positions(motion, skeleton=skeleton),
                                   erd.joint_positions(frames), atol=0.05)
        again = self.tmp / "again.bvh"
        bvh.write(again)
        self.assertEqual(erd.read_bvh(again).text(), bvh.text())

    def test_of_any_skeleton(self):
        s = erd.Skeleton(["Root", "Spine"], [-1, 0], [[0, 0, 0], [0, 100, 0]])
        bvh = erd.motion_to_bvh(np.zeros((3, 9), np.float32), skeleton=s, fps=30.0)
        self.assertEqual([n["name"] for n in bvh.nodes], ["Root", ""])  # the leaf: an End Site
        self.assertTrue(bvh.nodes[1]["end_site"])

    def test_errors_name_the_source_and_line(self):
        self.assertRaisesErd("parse error", "bad.bvh:2:", erd.parse_bvh, "HIERARCHY\nMOTION\n",
                             "bad.bvh")
        self.assertRaisesErd("not found", "missing.bvh", erd.read_bvh, self.tmp / "missing.bvh")
        self.assertRaisesErd("shape error", "BVH export: frames have 98 dims", erd.motion_to_bvh,
                             np.zeros((2, 98)))


class Images(TempDirTest):
    def setUp(self):
        super().setUp()
        self.poses = erd.joint_positions(synthetic_motion(6))

    def test_render_one_pose_and_a_clip(self):
        img = erd.render(self.poses[0], width=160, height=200)
        self.assertEqual((img.dtype, img.shape), (np.uint8, (200, 160, 3)))
        self.assertGreater(len(np.unique(img.reshape(-1, 3), axis=0)), 10)
        clip = erd.render(self.poses, ghost=self.poses + [0.0, 0.0, 300.0], width=160, height=200,
                          palette=((0, 0, 255), (255, 0, 0), (0, 0, 0)))
        self.assertEqual(clip.shape, (6, 200, 160, 3))
        camera = erd.camera_for(self.poses, width=160, height=200)
        self.assertEqual((len(camera.eye), len(camera.target)), (3, 3))
        self.assertGreater(camera.focal_px, 0.0)
        np.testing.assert_array_equal(
            erd.render(self.poses[0], camera=camera, width=160, height=200),
            erd.render(self.poses, width=160, height=200)[0])
        own = erd.Camera(eye=(0.0, 1000.0, 4000.0), target=(0.0, 0.0, 0.0), focal_px=300.0)
        self.assertEqual(erd.render(self.poses[0], camera=own).shape, (400, 320, 3))

    def test_render_refuses_bad_shapes(self):
        self.assertRaisesErd("shape error", "render: poses has shape (32, 4), expected [joints, 3] "
                             "or [frames, joints, 3]", erd.render, np.zeros((32, 4)))
        self.assertRaisesErd("shape error", "renderer: 5 joint positions for a skeleton of 32",
                             erd.render, np.zeros((5, 3)))
        self.assertRaisesErd("shape error", "render: ghost has shape (32, 3), expected that of "
                             "poses, (6, 32, 3)", erd.render, self.poses, ghost=self.poses[0])

    def test_png_gif_and_mp4(self):
        img = erd.render(self.poses[0], width=64, height=80)
        erd.draw_text(img, 2, 2, "ab", color=(255, 0, 0), scale=1)
        self.assertTrue((img[2:9, 2:13] == [255, 0, 0]).all(axis=-1).any())
        self.assertEqual(erd.text_width("ab", 1), 11)
        with self.assertRaises(TypeError):  # a copy would be drawn on, not the caller's array
            erd.draw_text(img.astype(np.float32), 0, 0, "a")
        erd.write_png(self.tmp / "a.png", img)
        np.testing.assert_array_equal(erd.read_png(self.tmp / "a.png"), img)
        clip = erd.render(self.poses, width=64, height=80)
        erd.write_gif(self.tmp / "a.gif", clip, delay_cs=8)
        self.assertEqual((self.tmp / "a.gif").read_bytes()[:6], b"GIF89a")
        erd.write_gif(self.tmp / "list.gif", list(clip))
        self.assertRaisesErd("shape error", "write_png: image has shape (8, 8), expected "
                             "[height, width, 3]", erd.write_png, self.tmp / "b.png",
                             np.zeros((8, 8), np.uint8))
        self.assertRaisesErd("shape error", "GIF: frames differ in size", erd.write_gif,
                             self.tmp / "b.gif", [img, img[:10]])
        if shutil.which("ffmpeg") is None:
            self.skipTest("ffmpeg is not installed: write_mp4 not exercised")
        erd.write_mp4(self.tmp / "a.mp4", clip, fps=25.0)
        self.assertGreater((self.tmp / "a.mp4").stat().st_size, 0)


if __name__ == "__main__":
    unittest.main(verbosity=2)
