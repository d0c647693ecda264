#!/usr/bin/env bash
# The counterpart of the paper's Table 3 (ego-pose ATE of single-vehicle LiDAR odometry, LOAM and
# LeGO-LOAM rows) on the four bundled scenes: every odometry stage of the registry, one run per
# scene, stage and motion prior (PRIORS, default "wheel none": the wheel / IMU prior or none, as
# LOAM runs) at the scene's own seed, ATE of the scene's perception egos (mean and RMSE,
# no alignment, planar, as docs/metrics.md defines them), with the paper's numbers beside.
# Needs only the slammot binary (built when missing); takes a few minutes.
#
#   scripts/odometry_table.sh            # writes OUT/table.csv (OUT default out/odometry_table)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${OUT:-$root/out/odometry_table}
slammot=${SLAMMOT:-${CARGO_TARGET_DIR:-$root/target}/release/slammot}
[ -x "$slammot" ] || (cd "$root" && cargo build --release --quiet)
mkdir -p "$out"
table="$out/table.csv"
priors=${PRIORS:-wheel none}
echo "scene,method,prior,egos,path_m,ate_mean_m,ate_rmse_m,ate_se2_rmse_m,rpe_10m_pct,degenerate_sweeps,run_s" > "$table"
for scene in t_junction curved_road intersection turning_junction; do
    for method in icp feature; do
      for prior in $priors; do
        dir="$out/$scene-$method-$prior"
        rm -rf "$dir" && mkdir -p "$dir"
        # The scene as bundled, with its odometry stage and motion prior replaced.
        sed -e "s/^odometry = \".*\"/odometry = \"$method\"\nmotion_prior = \"$prior\"/" \
            "$root/scenarios/$scene.toml" > "$dir/scene.toml"
        grep -q "^odometry = \"$method\"" "$dir/scene.toml" \
            || { echo "$scene: no [slam] odometry line to replace" >&2; exit 2; }
        start=$SECONDS
        "$slammot" run "$dir/scene.toml" --out "$dir/run" --quiet > /dev/null
        secs=$((SECONDS - start))
        m="$dir/run/metrics.csv"
        val() { awk -F, -v k="$1" '$1==k {print $2}' "$m"; }
        egos=$(awk -F, 'NR>1 && $3=="true" {printf "%s%s", sep, $2; sep=" "}' "$dir/run/odometry.csv")
        path=$(awk -F, 'NR>1 && $3=="true" {s+=$7; n++} END {if (n) printf "%.1f", s/n}' "$dir/run/odometry.csv")
        printf '%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s\n' "$scene" "$method" "$prior" "$egos" "$path" \
            "$(val odom_ate_mean_m)" "$(val odom_ate_rmse_m)" "$(val odom_ate_se2_rmse_m)" \
            "$(val odom_rpe_10m_pct)" "$(val odom_degenerate_sweeps)" "$secs" >> "$table"
      done
    done
done
column -s, -t "$table"
echo
echo "The paper's Table 3 (OPV2V / V2V4Real data, ATE in m), for comparison, not as a target:"
grep -E "LOAM" "$root/reports/paper_tables/table3_ego_pose.csv" | column -s, -t
