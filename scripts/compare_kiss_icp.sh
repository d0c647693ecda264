#!/usr/bin/env bash
# Compares slammot's LiDAR odometry stages with KISS-ICP on the simulated KITTI scans of the
# bundled scenes: frames per second on one core and ATE against the true sensor poses.
#
# Not part of CI. Needs the Python packages kiss-icp and evo (measured with kiss-icp 1.3.0 and
# evo 1.38) and numpy:
#     pip install kiss-icp evo
# and `taskset` (util-linux).
#
# Usage: scripts/compare_kiss_icp.sh [SCENE ...]     (names under scenarios/, default all)
# Environment: OUT (default out/compare_kiss_icp), CORE (the one core everything is pinned
# to, default 0), CAV (the CAV whose scans are used, default the scene's first perception
# ego), SLAMMOT (the binary, default target/release/slammot, built when missing).
#
# Per scene:
#   1. a copy of the scene with `[output] kitti_scans = true` is run once (`slammot run`):
#      kitti/<cav>/NNNNNN.bin (sensor frame, motion-distorted, no per-point time),
#      kitti/<cav>/times.txt and kitti/<cav>/gt_poses.txt (true sensor pose, world frame);
#   2. kiss_icp_pipeline on the CAV's scans, `taskset -c CORE`, config: deskew false,
#      max_range 100 m, min_range 0 m (its defaults otherwise), one registration thread; its
#      frames per second are those of its own log (`Average Frequency`, whole Hz, time of
#      register_frame alone);
#   3. `slammot odometry --method M --scenario <the run's config.toml>` for every method of the
#      registry (read from its --help), built for the scene's LiDAR as in a run (so `icp` drops
#      the ground returns itself), same core, same scans, period 0.1 s; its frames per second
#      exclude file reading too;
#   (2. and 3. run twice: on the scans as written, `raw`, and on the scans without the returns
#   of the flat ground, `no-ground`: points less than 0.2 m above it dropped, for both alike)
#   4. ATE of the translation, in numpy (below): the true poses are expressed in the frame of
#      the first true pose, which is what both odometries output, then
#        none  no alignment (the error of dead reckoning from the first scan),
#        se3   rigid 3D alignment (Umeyama without scale),
#        se2   rotation about z and translation in x, y only (z left as it is);
#      the unaligned numbers are checked against `evo_ape kitti` when it runs.
#
# What is controlled: the same scans, the same core, no deskew for either (the bins carry no
# per-point time; slammot's stage then has every time_offset_s = 0), the same map voxel
# (1 m) and range (100 m). What is not: KISS-ICP runs from Python with C++ kernels
# (pybind11) while slammot is one Rust binary; slammot's `icp` drops points closer than 1 m
# (KISS-ICP's min_range is 0), checks degeneracy and scales its prediction by the interval
# ratio (see algos/src/slam/odometry/icp.rs); fps of KISS-ICP is rounded down to whole Hz.
# Other processes on the machine share the core unless it is reserved.
set -euo pipefail

root=$(cd "$(dirname "$0")/.." && pwd)
out=${OUT:-$root/out/compare_kiss_icp}
core=${CORE:-0}
slammot=${SLAMMOT:-${CARGO_TARGET_DIR:-$root/target}/release/slammot}
for tool in kiss_icp_pipeline evo_ape taskset python3; do
    command -v "$tool" >/dev/null || { echo "missing $tool (pip install kiss-icp evo)" >&2; exit 2; }
done
if [ ! -x "$slammot" ]; then
    (cd "$root" && cargo build --release --quiet)
fi
if [ $# -eq 0 ]; then
    set -- intersection t_junction curved_road turning_junction
fi
methods=$("$slammot" odometry --help | sed -n 's/.*--method.*\[possible values: \(.*\)\].*/\1/p' | tr -d ',')
mkdir -p "$out"
rows="$out/rows.tsv"
: > "$rows"

for scene in "$@"; do
    src="$root/scenarios/$scene.toml"
    [ -f "$src" ] || { echo "no scene $src" >&2; exit 2; }
    dir="$out/$scene"
    rm -rf "$dir"
    mkdir -p "$dir"
    cp "$src" "$dir/scene.toml"
    if grep -q '^\[output\]' "$dir/scene.toml"; then
        sed -i 's/^\[output\]$/[output]\nkitti_scans = true/' "$dir/scene.toml"
    else
        printf '\n[output]\nkitti_scans = true\nrun_plots = false\n' >> "$dir/scene.toml"
    fi
    echo "== $scene: run" >&2
    "$slammot" run "$dir/scene.toml" --out "$dir/run" --quiet >&2
    cav=${CAV:-$(python3 -c 'import sys, tomllib; print(tomllib.load(open(sys.argv[1], "rb"))["perception"]["egos"][0])' "$dir/run/config.toml")}
    scans="$dir/run/kitti/$cav"
    frames=$(find "$scans" -maxdepth 1 -name '*.bin' | wc -l)

    # The variant `no-ground` drops the returns less than 0.2 m above the flat ground (sensor
    # z below 0.2 - mount_height_m) from every scan, for both odometries alike.
    mount=$(python3 -c 'import sys, tomllib; print(tomllib.load(open(sys.argv[1], "rb"))["sensors"]["lidar"]["mount_height_m"])' "$dir/run/config.toml")
    mkdir -p "$dir/scans-no-ground"
    python3 - "$scans" "$dir/scans-no-ground" "$mount" <<'PY'
import sys
from pathlib import Path
import numpy as np
src, dst, cut = Path(sys.argv[1]), Path(sys.argv[2]), 0.2 - float(sys.argv[3])
for f in sorted(src.glob("*.bin")):
    p = np.fromfile(f, dtype=np.float32).reshape(-1, 4)
    p[p[:, 2] >= cut].tofile(dst / f.name)
PY
    for variant in raw no-ground; do
        if [ "$variant" = raw ]; then vscans=$scans; else vscans=$dir/scans-no-ground; fi
        vdir="$dir/$variant"
        echo "== $scene ($variant): kiss-icp on $cav ($frames scans)" >&2
        cat > "$vdir.kiss_icp.yaml" <<EOF
out_dir: $vdir/kiss_icp
data:
  deskew: false
  max_range: 100.0
  min_range: 0.0
registration:
  max_num_threads: 1
EOF
        taskset -c "$core" kiss_icp_pipeline --config "$vdir.kiss_icp.yaml" "$vscans" \
            > "$vdir.kiss_icp.log" 2>&1
        kdir="$vdir/kiss_icp/latest"
        seq=$(basename "$vscans")
        fps=$(sed -n 's/.*Average Frequency *| *\([0-9.]*\).*/\1/p' "$kdir/result_metrics.log" | head -1)
        printf '%s\t%s\t%s\tkiss-icp\t%s\t%s\t%s\n' "$scene" "$cav" "$variant" "$frames" \
            "${fps:-nan}" "$kdir/${seq}_poses_kitti.txt" >> "$rows"
        for m in $methods; do
            echo "== $scene ($variant): slammot $m on $cav" >&2
            taskset -c "$core" "$slammot" odometry "$vscans" --method "$m" --out "$vdir/$m" \
                --scenario "$dir/run/config.toml" --tum "$vdir/$m/poses_tum.txt" > "$vdir.$m.log"
            fps=$(sed -n 's/.* \([0-9.]*\) frames\/s.*/\1/p' "$vdir.$m.log")
            printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$scene" "$cav" "$variant" "$m" "$frames" \
                "$fps" "$vdir/$m/poses.txt" >> "$rows"
        done
    done
done

python3 - "$rows" "$out" <<'PY'
"""ATE of every row; writes OUT/table.tsv and prints the table."""
import re
import subprocess
import sys
from pathlib import Path

import numpy as np


def load(path):
    m = np.loadtxt(path, ndmin=2).reshape(-1, 3, 4)
    t = np.tile(np.eye(4), (len(m), 1, 1))
    t[:, :3, :] = m
    return t


def align(est, gt, dims):
    """Rotation and translation on the first `dims` axes (Umeyama, no scale) taking est to gt."""
    e, g = est[:, :dims], gt[:, :dims]
    me, mg = e.mean(0), g.mean(0)
    u, _, vt = np.linalg.svd((g - mg).T @ (e - me) / len(e))
    s = np.eye(dims)
    s[-1, -1] = np.sign(np.linalg.det(u) * np.linalg.det(vt)) or 1.0
    r = u @ s @ vt
    out = est.copy()
    out[:, :dims] = e @ r.T + (mg - r @ me)
    return out


def ate(est, gt):
    d = np.linalg.norm(est - gt, axis=1)
    return d.mean(), np.sqrt((d**2).mean())


def evo_rmse(gt_file, est_file):
    try:
        text = subprocess.run(["evo_ape", "kitti", gt_file, est_file], capture_output=True,
                              text=True, check=True).stdout
    except (OSError, subprocess.CalledProcessError):
        return None
    m = re.search(r"rmse\s+([0-9.eE+-]+)", text)
    return float(m.group(1)) if m else None


rows_file, out = sys.argv[1], Path(sys.argv[2])
header = ["scene", "cav", "scans", "method", "frames", "fps", "ate_mean_m", "ate_rmse_m",
          "se3_mean_m", "se3_rmse_m", "se2_mean_m", "se2_rmse_m"]
table = []
for line in Path(rows_file).read_text().splitlines():
    scene, cav, variant, method, frames, fps, est_file = line.split("\t")
    world = load(out / scene / "run" / "kitti" / cav / "gt_poses.txt")
    rel = np.linalg.inv(world[0]) @ world
    gt_file = out / scene / f"gt_{cav}_rel_kitti.txt"
    np.savetxt(gt_file, rel[:, :3, :].reshape(-1, 12), fmt="%.9f")
    est = load(est_file)
    if len(est) != len(rel):
        sys.exit(f"{est_file}: {len(est)} poses for {len(rel)} scans")
    g, e = rel[:, :3, 3], est[:, :3, 3]
    none = ate(e, g)
    check = evo_rmse(str(gt_file), est_file)
    if check is not None and abs(check - none[1]) > 1e-3 * max(1.0, none[1]):
        print(f"warning: {scene} {variant} {method}: evo_ape rmse {check} vs {none[1]}", file=sys.stderr)
    se3, se2 = ate(align(e, g, 3), g), ate(align(e, g, 2), g)
    table.append([scene, cav, variant, method, frames, fps] +
                 [f"{v:.3f}" for v in (*none, *se3, *se2)])
with open(out / "table.tsv", "w") as f:
    for r in [header] + table:
        f.write("\t".join(r) + "\n")
widths = [max(len(r[i]) for r in [header] + table) for i in range(len(header))]
for r in [header] + table:
    print("  ".join(c.rjust(w) if i >= 4 else c.ljust(w) for i, (c, w) in enumerate(zip(r, widths))))
PY
