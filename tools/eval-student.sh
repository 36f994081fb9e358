#!/usr/bin/env bash
# The street-student issue's table for one model: real depth against LiDAR (kitti-raw-lidar), CamVid val
# semantics of the model's own head, synthetic validation, the kitti-seq1 trajectory and the highway run's
# wall time and straightness. Needs ../shared (clips and CamVid) and a built ./build/lfg4d; run it from the
# repository root on an idle machine (it times `run`).
#
#   tools/eval-student.sh MODEL.safetensors OUT_DIR
#
# Writes OUT_DIR/*.json (each command's own JSON) and prints one line per figure.
set -euo pipefail
model=${1:?usage: tools/eval-student.sh MODEL.safetensors OUT_DIR}
out=${2:?usage: tools/eval-student.sh MODEL.safetensors OUT_DIR}
shared=${LFG_SHARED_DIR:-../shared}
lfg4d=./build/lfg4d
mkdir -p "$out"
json() { /usr/bin/python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(eval(sys.argv[2], {}, {'d': d}))" "$@"; }

"$lfg4d" predict --model "$model" --input "$shared/clips/kitti-raw-lidar/image_02" --fps 10 --no-cache \
  --semantics model --out "$out/lidar.npz" 2>/dev/null
"$lfg4d" eval --pred "$out/lidar.npz" --lidar "$shared/clips/kitti-raw-lidar/depth_lidar" --json >"$out/lidar.json" 2>/dev/null
echo "kitti-raw-lidar AbsRel / delta<1.25 (one scale):" \
  "$(json "$out/lidar.json" "'%.3f / %.3f' % (d['one_scale_for_the_clip']['abs_rel'], d['one_scale_for_the_clip']['delta1'])")"

"$lfg4d" validate --model "$model" --clips 1 --camvid "$shared/data/camvid" --semantics model --json \
  >"$out/camvid.json" 2>/dev/null
echo "CamVid val mIoU (model head):" "$(json "$out/camvid.json" "d['camvid']")"

"$lfg4d" validate --model "$model" --clips 12 --seed 2000000 --threads 1 --json >"$out/synthetic.json" 2>/dev/null
echo "synthetic validation:" "$(json "$out/synthetic.json" "{k: d[k] for k in d if k != 'camvid'}")"

"$lfg4d" run --model "$model" "$shared/clips/kitti-seq1/image_l" --fps 10 --hz 10 --no-export --out "$out/kitti" 2>/dev/null
"$lfg4d" eval --scene "$out/kitti" --gt "$shared/clips/kitti-seq1/poses.txt" --json >"$out/kitti.json" 2>/dev/null
echo "kitti-seq1 ATE (m, % of path), path ratio:" \
  "$(json "$out/kitti.json" "'%.3f, %.2f %%, %.3f' % (d['trajectories']['prediction']['ate'], 100*d['trajectories']['prediction']['ate']/d['trajectories']['ground_truth']['path_length'], d['trajectories']['prediction']['path_ratio'])")"

start=$(date +%s.%N)
"$lfg4d" run --model "$model" "$shared/clips/highway-solid-white-right.mp4" --no-export --out "$out/highway" 2>/dev/null
end=$(date +%s.%N)
echo "highway run wall time (s):" "$(/usr/bin/python3 -c "print(round($end - $start, 1))")"
# The angle between the first and the last camera's orientation (TUM lines: t x y z qx qy qz qw).
echo "highway end-to-end rotation (deg):" "$(/usr/bin/python3 - "$out/highway/trajectory_observed.txt" <<'PY'
import math, sys
rows = [list(map(float, l.split())) for l in open(sys.argv[1]) if l.strip() and not l.startswith('#')]
a, b = rows[0][4:8], rows[-1][4:8]
dot = abs(sum(x * y for x, y in zip(a, b))) / math.sqrt(sum(x * x for x in a) * sum(y * y for y in b))
print(round(math.degrees(2 * math.acos(min(1.0, dot))), 2))
PY
)"
