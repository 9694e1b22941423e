"""The Python module against the CLI on a tiny simulated recording (two sessions of one frame).

The CLI (CYLHON_BINARY) simulates, reconstructs, describes, evaluates and detects; the bindings read
the same stores, describe the same candidates and detect on the same recording. Descriptor rows are
compared byte for byte, detections row for row (and detections.csv's text whole), the stores with
h5py's reading of them, the depth frames with the simulator's PCD files. Run by ctest (label
python) with PYTHONPATH=build/python and /usr/bin/python3; about 100 s (each ONI file read from
Python waits 2 s: docs/python.md).
"""

import os
import shutil
import subprocess
import tempfile
import unittest

import numpy as np

import cylhon

CLI = os.environ.get("CYLHON_BINARY", "build/cylhon")
SOURCE = os.environ.get("CYLHON_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))


def run_cli(*args):
    """Runs `cylhon ARGS --quiet`; fails the test with its output when it fails."""
    result = subprocess.run([CLI, *args, "--quiet"], capture_output=True, text=True)
    if result.returncode != 0:
        raise AssertionError(f"cylhon {' '.join(args)} exited {result.returncode}:\n"
                             f"{result.stdout}{result.stderr}")
    return result.stdout


def asset_settings():
    """--set dataset.generated_assets=true without the asset cache (scripts/readme_commands.sh)."""
    assets = os.environ.get("CYLHON_ASSET_CACHE", os.path.join(SOURCE, "cache", "assets"))
    if os.path.isfile(os.path.join(assets, ".fetch_assets.done")):
        return []
    return ["--set", "dataset.generated_assets=true"]


class TinyRecording(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="cylhon_python_")
        cls.recording = cls.file("recording")
        run_cli("simulate", "--config", os.path.join(SOURCE, "configs/datasets/tiny.ini"),
                "--set", "dataset.human_captures=1", "--set", "dataset.object_captures=1",
                "--set", "dataset.frames_per_session=1",
                "--set", "calibration_target.enabled=false", *asset_settings(),
                "--out", cls.recording)
        cls.candidates = cls.file("candidates.h5")
        run_cli("reconstruct", "--recording", cls.recording, "--out", cls.candidates)
        cls.descriptors = cls.file("descriptors.h5")
        run_cli("describe", "--candidates", cls.candidates, "--out", cls.descriptors)
        # Not the defaults: other hypotheses, radius and polyhedron, the single views described.
        cls.config = cls.file("descriptor.ini")
        with open(cls.config, "w") as ini:
            ini.write("[descriptor]\nhypotheses = 6\nradius_m = 0.4\npolyhedron = cube\n"
                      "views = all\n")
        cls.descriptors_config = cls.file("descriptors_config.h5")
        run_cli("describe", "--config", cls.config, "--candidates", cls.candidates, "--out",
                cls.descriptors_config)
        cls.model = os.path.join(SOURCE, "models", "cpc.svm.xz")
        cls.scores = cls.file("scores.h5")
        run_cli("evaluate", "--model", cls.model, "--descriptors", cls.descriptors, "--out",
                cls.scores)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.dir)

    @classmethod
    def file(cls, name):
        return os.path.join(cls.dir, name)


class Stores(TinyRecording):
    def test_candidates(self):
        store = cylhon.read_candidates(self.candidates)
        count = len(store["label"])
        self.assertGreater(count, 0)
        self.assertEqual(store["offsets"].shape, (count + 1,))
        self.assertEqual(store["offsets"][-1], store["points"].shape[0])
        self.assertEqual(store["points"].shape, store["normals"].shape)
        self.assertEqual(store["points"].dtype, np.float32)
        self.assertEqual(len(store["sample_id"]), count)
        self.assertEqual(len(store["subject"]), count)
        self.assertIn(1, store["label"])  # the person
        self.assertIn(-1, store["view"])  # complete clouds
        self.assertEqual(store["attributes"]["cylhon_store"], "candidates")

    def test_descriptors(self):
        store = cylhon.read_descriptors(self.descriptors)
        self.assertEqual(store["dimension"], 2560)
        rows = len(store["label"])
        self.assertGreater(rows, 0)
        self.assertEqual(store["descriptors"].shape, (rows, 2560))
        self.assertEqual(store["descriptors"].dtype, np.float32)
        for key in ("view", "hypothesis_deg", "true_front", "frontal_deg", "candidate"):
            self.assertEqual(store[key].shape, (rows,), key)
        self.assertEqual(len(store["subject"]), rows)
        self.assertEqual(int(store["true_front"].sum()), 1)  # the one person's true-front row
        self.assertEqual(store["attributes"]["cylhon_store"], "descriptors")

    def test_scores(self):
        store = cylhon.read_scores(self.scores)
        self.assertGreater(len(store["score"]), 0)
        self.assertEqual(store["score"].dtype, np.float64)
        self.assertTrue(np.all((store["score"] >= 0) & (store["score"] <= 1)))
        self.assertEqual(len(store["sample_id"]), len(store["score"]))
        self.assertEqual(store["attributes"]["cylhon_store"], "scores")

    def test_the_stores_read_as_h5py_reads_them(self):
        try:
            import h5py
        except ImportError:
            self.skipTest("no h5py for this interpreter")
        with h5py.File(self.descriptors, "r") as h5:
            store = cylhon.read_descriptors(self.descriptors)
            self.assertEqual(store["descriptors"].tobytes(), h5["descriptors"][()].tobytes())
            np.testing.assert_array_equal(store["label"], h5["label"][()])
            np.testing.assert_array_equal(store["candidate"], h5["candidate"][()])
            self.assertEqual(store["subject"], [s.decode() for s in h5["subject"][()]])
        with h5py.File(self.candidates, "r") as h5:
            store = cylhon.read_candidates(self.candidates)
            np.testing.assert_array_equal(store["points"], h5["points"][()])
            np.testing.assert_array_equal(store["offsets"], h5["offsets"][()])
        with h5py.File(self.scores, "r") as h5:
            np.testing.assert_array_equal(cylhon.read_scores(self.scores)["score"], h5["score"][()])

    def test_a_store_of_another_kind_is_an_error(self):
        with self.assertRaises(RuntimeError) as raised:
            cylhon.read_descriptors(self.candidates)
        self.assertIn(self.candidates, str(raised.exception))
        with self.assertRaises(RuntimeError):
            cylhon.read_candidates(self.file("missing.h5"))


class Describe(TinyRecording):
    def check_rows(self, descriptors_path, config):
        """Every described candidate: describe()'s rows are the CLI's hypothesis rows, bytes."""
        candidates = cylhon.read_candidates(self.candidates)
        store = cylhon.read_descriptors(descriptors_path)
        offsets = candidates["offsets"]
        hypotheses = cylhon.hypotheses(config)
        described = 0
        for i in sorted(set(store["candidate"].tolist())):
            points = candidates["points"][offsets[i]:offsets[i + 1]]
            normals = candidates["normals"][offsets[i]:offsets[i + 1]]
            mine = cylhon.describe(points, normals, config)
            theirs = store["descriptors"][(store["candidate"] == i) & (store["true_front"] == 0)]
            self.assertEqual(mine.shape, (len(hypotheses), store["dimension"]))
            self.assertEqual(mine.dtype, np.float32)
            self.assertEqual(mine.tobytes(), theirs.tobytes(), f"candidate {i}")
            rows = store["hypothesis_deg"][(store["candidate"] == i) & (store["true_front"] == 0)]
            np.testing.assert_array_equal(rows, np.float32(hypotheses))
            described += 1
        self.assertGreater(described, 0)
        return described

    def test_the_default_rows_are_the_clis_byte_for_byte(self):
        self.assertEqual(cylhon.hypotheses(), [0.0, 90.0, 180.0, 270.0])
        self.check_rows(self.descriptors, None)

    def test_a_configs_rows_are_the_clis_byte_for_byte(self):
        self.assertEqual(len(cylhon.hypotheses(self.config)), 6)
        described = self.check_rows(self.descriptors_config, self.config)
        # views = all: the single views as well as the complete clouds.
        self.assertGreater(described, len(set(cylhon.read_descriptors(self.descriptors)
                                               ["candidate"].tolist())))

    def test_no_points_inside_gives_no_rows(self):
        # The axis is the points' centroid; at 3 m they are above the 2 m cylinder: skipped.
        above = np.array([[1.0, 2.0, 3.0], [1.1, 2.0, 3.0]], dtype=np.float32)
        up = np.array([[0, 0, 1], [0, 0, 1]], dtype=np.float32)
        self.assertEqual(cylhon.describe(above, up).shape, (0, 2560))
        self.assertEqual(cylhon.describe(above - [0, 0, 2], up).shape, (4, 2560))
        self.assertEqual(cylhon.describe(np.zeros((0, 3)), np.zeros((0, 3))).shape, (0, 2560))

    def test_bad_input(self):
        with self.assertRaises(ValueError):
            cylhon.describe(np.zeros((3, 3)))  # no normals
        with self.assertRaises(ValueError):
            cylhon.describe(np.zeros((3, 2)), np.zeros((3, 2)))
        with self.assertRaises(RuntimeError):  # as many normals as points
            cylhon.describe(np.zeros((3, 3)), np.zeros((2, 3)))
        bad = self.file("bad.ini")
        with open(bad, "w") as ini:
            ini.write("[descriptor]\nradius = 0.4\n")
        with self.assertRaises(RuntimeError) as raised:
            cylhon.describe(np.zeros((3, 3)), np.zeros((3, 3)), bad)
        self.assertIn("radius", str(raised.exception))


def read_pcd_xyz(path):
    """x, y, z (camera frame, metres, NaN without depth) of an organized binary PCD: [H, W, 3]."""
    with open(path, "rb") as pcd:
        data = pcd.read()
    end = data.index(b"DATA binary\n") + len(b"DATA binary\n")
    header = dict(line.split(" ", 1) for line in data[:end].decode().splitlines()
                  if not line.startswith("#"))
    assert header["FIELDS"] == "x y z rgba", header
    width, height = int(header["WIDTH"]), int(header["HEIGHT"])
    points = np.frombuffer(data[end:end + width * height * 16], dtype=np.float32)
    return points.reshape(height, width, 4)[:, :, :3]


class Recording(TinyRecording):
    def test_recording_and_calibration(self):
        info = cylhon.read_recording(self.recording)
        self.assertEqual(info["kinect_count"], 3)
        self.assertEqual(info["sessions"], ["s0000", "s0001"])
        self.assertTrue(info["has_oni"])
        self.assertTrue(info["calibration_path"].endswith("calibration_initial.yml"))
        kinects = info["calibration"]["kinects"]
        self.assertEqual(len(kinects), 3)
        for kinect in kinects:
            self.assertEqual((kinect["width"], kinect["height"]), (640, 480))
            matrix = kinect["world_from_kinect"]
            self.assertEqual(matrix.shape, (4, 4))
            np.testing.assert_array_equal(matrix[3], [0, 0, 0, 1])
            np.testing.assert_allclose(matrix[:3, :3] @ matrix[:3, :3].T, np.eye(3), atol=1e-9)
            self.assertAlmostEqual(matrix[2, 3], 2.0, delta=0.1)  # [platform] height_m, perturbed
        truth = cylhon.read_calibration(os.path.join(self.recording, "ground_truth.yml"))
        self.assertEqual(len(truth["kinects"]), 3)
        with self.assertRaises(RuntimeError):
            cylhon.read_calibration(self.file("missing.yml"))

    def test_depth_is_the_simulators_pcd_and_lands_on_the_floor(self):
        truth = cylhon.read_calibration(os.path.join(self.recording, "ground_truth.yml"))
        for kinect in (1, 2, 3):
            frames = cylhon.read_depth(self.recording, "s0000", kinect)
            depth = frames["depth_mm"]
            self.assertEqual(depth.shape, (1, 480, 640))
            self.assertEqual(depth.dtype, np.uint16)
            self.assertEqual(frames["rgb"].shape, (1, 480, 640, 3))
            valid = depth[0] > 0
            self.assertGreater(valid.mean(), 0.2)
            # [kinect] 0.8 to 4 m, the disparity noise added after the range cut.
            self.assertTrue(np.all((depth[0][valid] >= 800) & (depth[0][valid] <= 4100)))
            # The PCD the simulator wrote of the same frame: the same depths.
            xyz = read_pcd_xyz(os.path.join(self.recording, "sessions", "s0000",
                                            "kinect%d_0000.pcd" % kinect))
            # Every row but the last; there, a few of the last pixels of a frame read from the
            # ONI file have been seen to differ from what the simulator wrote (ReadOni's, not the
            # module's: it copies ReadOni's frames), so that row is only mostly the same.
            pcd_mm = np.where(np.isfinite(xyz[:, :, 2]), np.round(xyz[:, :, 2] * 1000), 0)
            np.testing.assert_array_equal(pcd_mm[:-1], depth[0][:-1])
            self.assertGreater(np.mean(pcd_mm[-1] == depth[0][-1]), 0.98)
            # Back-projected with the true calibration, the lowest points are the floor (z = 0).
            k = truth["kinects"][kinect - 1]
            v, u = np.nonzero(valid)
            z = depth[0][valid] / 1000.0
            cam = np.stack([(u - k["cx"]) * z / k["fx"], (v - k["cy"]) * z / k["fy"], z, z * 0 + 1])
            world_z = (k["world_from_kinect"] @ cam)[2]
            self.assertAlmostEqual(float(np.percentile(world_z, 5)), 0.0, delta=0.03)
            self.assertGreater(float(np.mean(np.abs(world_z) < 0.03)), 0.3)
        with self.assertRaises(RuntimeError):
            cylhon.read_depth(self.recording, "s0009", 1)


class Detect(TinyRecording):
    def check_detector(self, detector, cli_args):
        out = self.file("detections_%d.csv" % len(os.listdir(self.dir)))
        run_cli("detect", "--recording", self.recording, "--out", out, *cli_args)
        with open(out) as csv:
            expected = csv.read()
        self.assertEqual(detector.detect_csv(self.recording), expected)
        rows = detector.detect(self.recording)
        lines = expected.splitlines()
        self.assertEqual(lines[0], "session,frame,x_m,y_m,score,facing_deg,method")
        self.assertEqual(len(rows), len(lines) - 1)
        for row, line in zip(rows, lines[1:]):
            session, frame, x_m, y_m, score, facing_deg, method = row
            self.assertEqual("%s,%d,%.3f,%.3f,%.4f,%.1f,%s" % row, line)
            self.assertIsInstance(frame, int)
            self.assertIsInstance(score, float)
        return rows

    def test_the_shipped_model_detects_as_the_cli(self):
        detector = cylhon.Detector()
        self.check_detector(detector, [])  # with stand-in meshes maybe nobody: the header alone
        self.assertEqual(os.path.realpath(detector.model_path), os.path.realpath(self.model))
        # min_score 0: every cell NMS keeps is a detection, rows to compare whatever the meshes.
        config = self.file("scan_all.ini")
        with open(config, "w") as ini:
            ini.write("[scan]\nmin_score = 0\n")
        rows = self.check_detector(cylhon.Detector(config=config), ["--config", config])
        self.assertGreaterEqual(len(rows), 2)  # at least one in each session's frame
        self.assertEqual({row[0] for row in rows}, {"s0000", "s0001"})

    def test_a_given_model_and_config_detect_as_the_cli(self):
        config = self.file("clusters.ini")
        with open(config, "w") as ini:
            ini.write("[scan]\nmin_score = 0\n")
        rows = self.check_detector(cylhon.Detector(self.model, config, "clusters"),
                                   ["--model", self.model, "--config", config, "--method",
                                    "clusters"])
        self.assertGreaterEqual(len(rows), 2)
        self.assertEqual({row[6] for row in rows}, {"clusters"})

    def test_a_model_of_another_layout_is_refused(self):
        with self.assertRaises(RuntimeError) as raised:
            cylhon.Detector(self.model, self.config)
        self.assertIn("cpc.svm.descriptors", str(raised.exception))


if __name__ == "__main__":
    unittest.main()
