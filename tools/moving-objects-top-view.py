#!/usr/bin/python3
"""The moving objects of a fused scene seen from above, with a list of them (issue 30).

    tools/moving-objects-top-view.py SCENE_DIR [OUT.png]

Prints one line per moving object of SCENE_DIR/scene.json: id, class, first and last frame, poses,
track length and speed (scene units; metres where the scene is metric), and the angle between its
track (first to last pose) and the camera's travel over the same frames, then how many objects move
with the traffic (angle under 30 degrees), against it (over 150) and across it.

With OUT.png, draws the scene's ground plane from above, the camera's forward axis (z) to the right and
its left (-x) up, on a 10-unit grid: the observed camera path in black, each object's track (2+ poses)
in its own colour from a square at its first pose.
Reads scene.json and scene.npz only (numpy); writes the PNG with zlib, so nothing else is needed.
"""
import json
import struct
import sys
import zlib

import numpy as np

CLASSES = ["road", "vehicle", "person", "traffic light", "traffic sign", "sky", "background"]


def camera_path(scene_dir):
    arrays = np.load(f"{scene_dir}/scene.npz")
    observed = arrays["camera_is_future"] == 0
    return arrays["camera_pose"][observed][:, :3, 3]


def camera_frames(scene):
    return [c["frame_index"] for c in scene["cameras"] if not c.get("is_future", False)]


def travel_angle(track, first, last, frames, path):
    """Degrees between the object's move and the camera's over the object's frames."""
    moved = np.asarray(track[-1]) - np.asarray(track[0])
    index = {f: k for k, f in enumerate(frames)}
    a, b = index.get(first), index.get(last)
    if a is None or b is None or a == b:
        a, b = 0, len(path) - 1
    ego = path[b] - path[a]
    move, ego = moved[[0, 2]], ego[[0, 2]]
    if np.linalg.norm(move) == 0 or np.linalg.norm(ego) == 0:
        return float("nan")
    cos = np.dot(move, ego) / (np.linalg.norm(move) * np.linalg.norm(ego))
    return float(np.degrees(np.arccos(np.clip(cos, -1, 1))))


def write_png(path, rgb):
    height, width, _ = rgb.shape
    raw = b"".join(b"\x00" + rgb[y].tobytes() for y in range(height))

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")
    with open(path, "wb") as f:
        f.write(png)


def draw(out, path, instances, pixels_per_unit=5.0, margin=10.0):
    points = [path[:, [0, 2]]] + [np.asarray(i["track"])[:, [0, 2]] for i in instances]
    allp = np.concatenate(points)
    lo, hi = allp.min(axis=0) - margin, allp.max(axis=0) + margin
    width = int((hi[0] - lo[0]) * pixels_per_unit)
    height = int((hi[1] - lo[1]) * pixels_per_unit)
    img = np.full((height, width, 3), 255, np.uint8)

    def pixel(p):
        return int((p[0] - lo[0]) * pixels_per_unit), int(height - 1 - (p[1] - lo[1]) * pixels_per_unit)

    for gx in np.arange(np.ceil(lo[0] / 10) * 10, hi[0], 10):
        img[:, pixel((gx, lo[1]))[0]] = 225
    for gz in np.arange(np.ceil(lo[1] / 10) * 10, hi[1], 10):
        img[pixel((lo[0], gz))[1], :] = 225

    def dot(p, colour, r):
        x, y = pixel(p)
        img[max(y - r, 0):y + r + 1, max(x - r, 0):x + r + 1] = colour

    def line(a, b, colour):
        steps = max(2, int(np.linalg.norm(b - a) * pixels_per_unit * 2))
        for f in np.linspace(0, 1, steps):
            dot(a * (1 - f) + b * f, colour, 1)

    for a, b in zip(path[:-1, [0, 2]], path[1:, [0, 2]]):
        line(a, b, (0, 0, 0))
    rng = np.random.default_rng(7)
    for inst in instances:
        track = np.asarray(inst["track"])[:, [0, 2]]
        colour = tuple(int(c) for c in rng.integers(30, 220, 3))
        for a, b in zip(track[:-1], track[1:]):
            line(a, b, colour)
        dot(track[0], colour, 4)
    write_png(out, np.ascontiguousarray(np.rot90(img, k=-1)))  # forward to the right, the camera's left up


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    scene_dir = sys.argv[1]
    with open(f"{scene_dir}/scene.json") as f:
        scene = json.load(f)
    path = camera_path(scene_dir)
    frames = camera_frames(scene)
    instances = [i for i in scene.get("instances", []) if len(i.get("track", [])) >= 1]
    unit = "m" if scene.get("units", {}).get("name") == "metres" else "units"
    along = against = across = 0
    for inst in instances:
        angle = travel_angle(inst["track"], inst["first_frame"], inst["last_frame"], frames, path)
        if angle < 30:
            along += 1
        elif angle > 150:
            against += 1
        else:
            across += 1
        print(f"object {inst['id']:3d}  {CLASSES[inst['label']]:10s} frames {inst['first_frame']:4d}-{inst['last_frame']:4d}"
              f"  {len(inst['track']):3d} poses  {inst['track_length']:6.1f} {unit} at {inst['speed']:5.1f} {unit}/s"
              f"  {angle:5.1f} deg from the camera's travel")
    print(f"{len(instances)} moving objects: {along} with the camera's travel, {against} against it, {across} across it")
    if len(sys.argv) == 3:
        draw(sys.argv[2], path, [i for i in instances if len(i["track"]) >= 2])


if __name__ == "__main__":
    main()
