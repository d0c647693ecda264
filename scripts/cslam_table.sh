#!/usr/bin/env bash
# The cooperative SLAM table (the counterpart of the paper's Table 3 rows and of Table 1): on
# each bundled scene, a sweep over the [cslam] policies on the ideal and the 802.11p radio, one
# seed; prints per scene and policy the ego ATE (odometry alone and cooperative), the SLAM bytes
# offered, the attempts and their outcome, and place recognition.
#
#   scripts/cslam_table.sh [scene ...]        (default: the four bundled scenes)
#   POLICIES="none pr-top1 all-raw" RADIOS="ideal 80211p" scripts/cslam_table.sh intersection
#   DESCRIPTORS="scan-context intensity-iris sequence" POLICIES=pr-top1 RADIOS=ideal \
#     scripts/cslam_table.sh        (the place-recognition table: one column per descriptor)
#
# Every scene's sweep shares its local products (odometry, keyframe products) across its points.
# ATE is over the [cslam] egos (every CAV by default); the `none` row is the single-vehicle
# baseline of the same egos (the odometry itself).
set -euo pipefail
cd "$(dirname "$0")/.."
SCENES=${*:-"t_junction curved_road intersection turning_junction"}
POLICIES=${POLICIES:-"none pr-top1 random-1 all-raw"}
RADIOS=${RADIOS:-"ideal 80211p"}
DESCRIPTORS=${DESCRIPTORS:-}
OUT=${OUT:-out/cslam_table}
mkdir -p "$OUT"
cargo build --release --quiet
for scene in $SCENES; do
  python3 - "$scene" "$OUT" "$POLICIES" "$RADIOS" "$DESCRIPTORS" <<'PY'
import sys
scene, out, policies, radios = sys.argv[1], sys.argv[2], sys.argv[3].split(), sys.argv[4].split()
descriptors = sys.argv[5].split()
text = open(f"scenarios/{scene}.toml").read().split("\n[sweep]")[0]
text += "\n[sweep]\nseeds = [1]\n\n[sweep.grid]\n"
text += '"channel.model" = [' + ", ".join(f'"{r}"' for r in radios) + "]\n"
if descriptors:
    text += '"slam.place.descriptor" = [' + ", ".join(f'"{d}"' for d in descriptors) + "]\n"
for p in policies:
    text += f'\n[[sweep.series]]\nname = "{p}"\noverrides = {{ "cslam.policy" = "{p}" }}\n'
open(f"{out}/{scene}.toml", "w").write(text)
PY
  ./target/release/slammot sweep "$OUT/$scene.toml" --out "$OUT/$scene" --quiet || echo "$scene: some runs failed (see its results.csv)"
done
python3 - "$OUT" $SCENES <<'PY'
import csv, sys
out, scenes = sys.argv[1], sys.argv[2:]
kinds = ["descriptor_query", "descriptor_reply", "feature_request", "local_features", "keyframe_cloud"]
cols = ["cslam_ate_rmse_m", "cslam_attempts", "cslam_accepted",
        "cslam_relpose_within_1m_rate", "cslam_true_place_rate", "cslam_pr_recall_at_1",
        "cslam_pr_recall_at_3", "cslam_pr_recall_curve_auc", "cslam_pr_auc"]
print("| scene | radio | policy | descriptor | slam bytes offered | " + " | ".join(cols) + " |")
print("|---" * (5 + len(cols)) + "|")
for s in scenes:
    for r in csv.DictReader(open(f"{out}/{s}/results.csv")):
        sent = sum(float(r.get(f"{k}_bytes_offered") or 0) for k in kinds)
        vals = []
        for c in cols:
            v = r.get(c, "")
            try:
                vals.append(f"{float(v):.3f}")
            except ValueError:
                vals.append("-")
        d = r.get("slam.place.descriptor") or "sequence"
        print(f"| {s} | {r['channel.model']} | {r['series']} | {d} | {sent:.0f} | " + " | ".join(vals) + " |")
PY
