#!/usr/bin/python3
"""How a fused scene's camera path moves, from its scene.npz and scene.json (issue 31).

    tools/camera-path.py SCENE_DIR [SCENE_DIR ...]

Per folder, two lines:
  observed:  the camera path (the observed cameras by time, what the viewer draws as the trajectory and
             `lfg4d render --path follow` rides): steps going backwards along the end-to-end direction,
             path length over end-to-end distance, largest distance off the straight line (of the
             end-to-end distance), the spread of the speed (coefficient of variation of step length over time
             step: the highway clip's 25 fps sampled at 10 Hz has steps of 0.12 and 0.08 s).
  predicted: each window's predicted cameras against the observed camera of the same frame, both seen
             from the camera they were predicted from: the median ratio of the predicted travel to the
             observed travel, the median angle between the two directions, and the median distance between
             the two cameras over the observed travel.
Also, as a check on how the issue measured it, the same step count over every camera in the arrays.
"""
import json
import sys

import numpy as np


def path_figures(centres, times):
    steps = np.diff(centres, axis=0)
    span = centres[-1] - centres[0]
    distance = np.linalg.norm(span)
    direction = span / distance
    lengths = np.linalg.norm(steps, axis=1)
    speeds = lengths / np.maximum(np.diff(times), 1e-9)
    offsets = centres - centres[0]
    off_line = np.linalg.norm(offsets - np.outer(offsets @ direction, direction), axis=1).max()
    return {
        "steps": len(steps),
        "backward": int((steps @ direction < 0).sum()),
        "path_ratio": lengths.sum() / distance,
        "off_line": off_line / distance,
        "speed_cv": speeds.std() / speeds.mean(),
    }


def main(folders):
    for folder in folders:
        arrays = np.load(folder + "/scene.npz")
        cameras = json.load(open(folder + "/scene.json"))["cameras"]
        poses = arrays["camera_pose"].astype(np.float64)
        future = np.array([c["is_future"] for c in cameras], dtype=bool)
        times = np.array([c["time"] for c in cameras])
        if "camera_is_future" in arrays.files and not np.array_equal(arrays["camera_is_future"].astype(bool), future):
            sys.exit(folder + ": scene.npz's camera_is_future disagrees with scene.json")
        observed = path_figures(poses[~future, :3, 3], times[~future])
        every = path_figures(poses[:, :3, 3], times)
        print("%s\n  observed:  %d cameras, %d of %d steps backward, path / end-to-end %.3f, off the line %.3f, speed CV %.2f"
              % (folder, (~future).sum(), observed["backward"], observed["steps"], observed["path_ratio"],
                 observed["off_line"], observed["speed_cv"]))
        seen = {c["frame_index"]: poses[i] for i, c in enumerate(cameras) if not c["is_future"]}
        ratios, angles, misses = [], [], []
        for i, c in enumerate(cameras):
            if not c["is_future"] or c["frame_index"] not in seen or c["predicted_from"] not in seen:
                continue
            origin = seen[c["predicted_from"]][:3, 3]
            predicted, truth = poses[i][:3, 3] - origin, seen[c["frame_index"]][:3, 3] - origin
            ratios.append(np.linalg.norm(predicted) / np.linalg.norm(truth))
            misses.append(np.linalg.norm(predicted - truth) / np.linalg.norm(truth))
            cosine = predicted @ truth / (np.linalg.norm(predicted) * np.linalg.norm(truth))
            angles.append(np.degrees(np.arccos(np.clip(cosine, -1, 1))))
        if ratios:
            print("  predicted: %d cameras with an observed one of their frame: travel %.3f of the observed (median; "
                  "10-90 %%: %.3f-%.3f), %.1f deg off its direction, %.3f of the observed travel away from the observed "
                  "camera (medians)"
                  % (len(ratios), np.median(ratios), np.percentile(ratios, 10), np.percentile(ratios, 90), np.median(angles),
                     np.median(misses)))
        print("  all %d cameras as one path (not the camera path): %d of %d steps backward, path / end-to-end %.3f"
              % (len(poses), every["backward"], every["steps"], every["path_ratio"]))


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
