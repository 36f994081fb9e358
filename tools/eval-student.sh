#!/usr/bin/env bash
# The street-student issue's table for one model: real depth against LiDAR (kitti-raw-lidar), CamVid val
# semantics of the model's own head, synthetic validation, the kitti-seq1 trajectory and the highway run's
# wall time and straightness. Needs ../shared (clips and CamVid) and a built ./build/lfg4d; run it from the
# repository root on an idle machine (it times `run`).
#
#   [MIN_CONF=0.05] tools/eval-student.sh MODEL.safetensors OUT_DIR
#
# Writes OUT_DIR/*.json (each command's own JSON) and prints one line per figure.
set -euo pipefail
model=${1:?usage: tools/eval-student.sh MODEL.safetensors OUT_DIR}
out=${2:?usage: tools/eval-student.sh MODEL.safetensors OUT_DIR}
shared=${LFG_SHARED_DIR:-../shared}
lfg4d=./build/lfg4d
min_conf=${MIN_CONF:-0.2}  # fusion's confidence threshold (the default of run)
mkdir -p "$out"
json() { /usr/bin/python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(eval(sys.argv[2], {'d': d}))" "$@"; }

"$lfg4d" predict --model "$model" --input "$shared/clips/kitti-raw-lidar/image_02" --fps 10 --no-cache \
  --semantics model --out "$out/lidar.npz" 2>/dev/null
"$lfg4d" eval --pred "$out/lidar.npz" --lidar "$shared/clips/kitti-raw-lidar/depth_lidar" --json >"$out/lidar.json" 2>/dev/null
echo "kitti-raw-lidar AbsRel / delta<1.25 (one scale):" \
  "$(json "$out/lidar.json" "'%.3f / %.3f' % (d['one_scale_for_the_clip']['abs_rel'], d['one_scale_for_the_clip']['delta1'])")"

"$lfg4d" validate --model "$model" --clips 1 --camvid "$shared/data/camvid" --semantics model --json \
  >"$out/camvid.json" 2>/dev/null
echo "CamVid val mIoU observed / future, observed road / sky / vehicle (model head):" \
  "$(json "$out/camvid.json" "'%.3f / %.3f, %.3f / %.3f / %.3f' % (d['camvid']['observed']['miou'], d['camvid']['future']['miou'], *(d['camvid']['observed']['iou'][k] for k in ('road', 'sky', 'vehicle')))")"

"$lfg4d" validate --model "$model" --clips 12 --seed 2000000 --threads 1 --json >"$out/synthetic.json" 2>/dev/null
c="d['columns']"
echo "synthetic observed / future / static depth AbsRel:" \
  "$(json "$out/synthetic.json" "' / '.join('%.3f' % $c[k]['depth']['median_scale']['abs_rel'] for k in ('observed', 'future', 'static_baseline_future'))")"
echo "synthetic future mIoU / static, observed motion IoU, observed RPE translation / static:" \
  "$(json "$out/synthetic.json" "'%.3f / %.3f, %.3f, %.3f / %.3f' % ($c['future']['segmentation']['miou'], $c['static_baseline_future']['segmentation']['miou'], $c['observed']['motion']['iou'], $c['observed']['trajectory']['rpe_trans'], $c['static_baseline_future']['trajectory']['rpe_trans'])")"

"$lfg4d" run --model "$model" "$shared/clips/kitti-seq1/image_l" --fps 10 --hz 10 --no-export --min-conf "$min_conf" --out "$out/kitti" 2>/dev/null
"$lfg4d" eval --scene "$out/kitti" --gt "$shared/clips/kitti-seq1/poses.txt" --json >"$out/kitti.json" 2>/dev/null
echo "kitti-seq1 ATE (m, % of path), path ratio:" \
  "$(json "$out/kitti.json" "'%.3f, %.2f %%, %.3f' % (d['trajectories']['prediction']['ate'], 100*d['trajectories']['prediction']['ate']/d['trajectories']['ground_truth']['path_length'], d['trajectories']['prediction']['path_ratio'])")"
# In metres (its calib.txt's 1.65 m camera), without the alignment's scale: issue 31's goals.
echo "kitti-seq1 in metres: path / truth's, ATE without the scale (% of path):" \
  "$(json "$out/kitti.json" "'%.3f, %.2f %%' % (d['trajectories']['prediction']['path_ratio_unscaled'], 100*d['trajectories']['prediction']['ate_unscaled']/d['trajectories']['ground_truth']['path_length'])")"

start=$(date +%s.%N)
"$lfg4d" run --model "$model" "$shared/clips/highway-solid-white-right.mp4" --no-export --min-conf "$min_conf" --out "$out/highway" 2>/dev/null
end=$(date +%s.%N)
echo "highway run wall time (s):" "$(/usr/bin/python3 -c "print(round($end - $start, 1))")"
# The angle between the first and the last camera's orientation, and the camera path's length: the
# observed cameras (the arrays hold each window's predicted cameras too, by time among them).
echo "highway end-to-end rotation (deg), path length (scene units):" "$(/usr/bin/python3 - "$out/highway/scene.npz" <<'PY'
import sys
import numpy as np
scene = np.load(sys.argv[1])
poses = scene["camera_pose"][scene["camera_is_future"] == 0]
r = poses[0, :3, :3].T @ poses[-1, :3, :3]
angle = np.degrees(np.arccos(np.clip((np.trace(r) - 1) / 2, -1, 1)))
print("%.2f, %.2f" % (angle, np.linalg.norm(np.diff(poses[:, :3, 3], axis=0), axis=1).sum()))
PY
)"
