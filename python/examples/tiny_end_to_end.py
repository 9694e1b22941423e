"""cylhon from Python on a tiny simulated recording, end to end (seconds).

    PYTHONPATH=build/python /usr/bin/python3 python/examples/tiny_end_to_end.py [build/cylhon]

The CLI simulates two one-frame sessions (a person, an object) and reconstructs their candidates;
Python reads the candidates, describes each complete cloud, compares the rows with the CLI's
descriptors.h5 (read without h5py), and runs the shipped detector on the recording.
"""

import os
import subprocess
import sys
import tempfile

import numpy as np

import cylhon

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.normpath(os.path.join(HERE, "..", ".."))


def main():
    cli = sys.argv[1] if len(sys.argv) > 1 else os.path.join(SOURCE, "build", "cylhon")
    assets = os.environ.get("CYLHON_ASSET_CACHE", os.path.join(SOURCE, "cache", "assets"))
    generated = ([] if os.path.isfile(os.path.join(assets, ".fetch_assets.done")) else
                 ["--set", "dataset.generated_assets=true"])
    with tempfile.TemporaryDirectory(prefix="cylhon_example_") as work:
        recording = os.path.join(work, "recording")
        candidates_path = os.path.join(work, "candidates.h5")
        descriptors_path = os.path.join(work, "descriptors.h5")

        def run(*args):
            subprocess.run([cli, *args, "--quiet"], check=True, stdout=subprocess.DEVNULL)

        run("simulate", "--config", os.path.join(SOURCE, "configs/datasets/tiny.ini"),
            "--set", "dataset.human_captures=1", "--set", "dataset.object_captures=1",
            "--set", "dataset.frames_per_session=1", "--set", "calibration_target.enabled=false",
            *generated, "--out", recording)
        run("reconstruct", "--recording", recording, "--out", candidates_path)
        run("describe", "--candidates", candidates_path, "--out", descriptors_path)

        candidates = cylhon.read_candidates(candidates_path)
        descriptors = cylhon.read_descriptors(descriptors_path)
        offsets = candidates["offsets"]
        print(f"{len(candidates['label'])} candidates, {candidates['points'].shape[0]} points; "
              f"descriptors {descriptors['descriptors'].shape}")
        for i, view in enumerate(candidates["view"]):
            if view != -1:
                continue  # [descriptor] views = cpc: the complete clouds only
            rows = cylhon.describe(candidates["points"][offsets[i]:offsets[i + 1]],
                                   candidates["normals"][offsets[i]:offsets[i + 1]])
            written = descriptors["descriptors"][(descriptors["candidate"] == i) &
                                                 (descriptors["true_front"] == 0)]
            same = rows.tobytes() == written.tobytes()
            print(f"candidate {i} ({candidates['sample_id'][i]}, label {candidates['label'][i]}): "
                  f"{rows.shape[0]} rows, the CLI's bytes: {same}")
            if not same:
                return 1
        detector = cylhon.Detector()
        for session, frame, x_m, y_m, score, facing_deg, method in detector.detect(recording):
            print(f"{session}/{frame}: ({x_m:.2f}, {y_m:.2f}) m, score {score:.3f}, facing "
                  f"{facing_deg:.0f} deg ({method})")
        print("model:", os.path.relpath(detector.model_path, SOURCE))
        mean = np.mean(descriptors["descriptors"], axis=0)
        print(f"mean descriptor row: {np.count_nonzero(mean)} of {mean.size} bins non-zero")
    return 0


if __name__ == "__main__":
    sys.exit(main())
