#!/usr/bin/env bash
# Cross-checks the odometry figures of a run (odometry.csv) against evo on the run's own TUM
# files. Needs evo (`pip install evo`); not part of CI.
#
#   cargo run --release -- run scenarios/intersection.toml --out /tmp/run
#   scripts/evo_crosscheck.sh /tmp/run            # every CAV of the run
#
# Expected: ATE (no alignment) equal to evo_ape with --project_to_plane xy (our errors are
# planar); RPE per 10 m close to evo_rpe --delta 10 --delta_unit m --all_pairs (evo pairs poses
# whose path distance is within a tolerance of 10 m, ours takes the first pose at least 10 m on).
# evo's SE(3) Umeyama alignment (-a) refuses a ground truth at z = 0 ("degenerate covariance
# rank"), so the SE(2)-aligned figures have no evo counterpart here.
set -euo pipefail
run="${1:?usage: $0 RUN_DIR}"
command -v evo_ape >/dev/null || { echo "evo is not installed: pip install evo" >&2; exit 2; }
csv="$run/odometry.csv"
[[ -f "$csv" ]] || { echo "$csv: no odometry in this run ([slam] odometry)" >&2; exit 2; }
printf "%-8s %14s %14s %16s %16s\n" cav ate_rmse_ours ate_rmse_evo rpe10m_rmse_ours rpe10m_rmse_evo
tail -n +2 "$csv" | while IFS=, read -r _ name _ _ _ _ _ _ ate_rmse _ _ _ rpe_rmse _; do
  gt="$run/tum/${name}_gt.txt" est="$run/tum/${name}_odom.txt"
  evo_ate=$(evo_ape tum "$gt" "$est" --project_to_plane xy 2>&1 | awk '$1=="rmse"{print $2}')
  evo_rpe=$(evo_rpe tum "$gt" "$est" --project_to_plane xy --delta 10 --delta_unit m --all_pairs \
    2>&1 | awk '$1=="rmse"{print $2}')
  printf "%-8s %14s %14s %16s %16s\n" "$name" "$ate_rmse" "${evo_ate:-n/a}" "$rpe_rmse" "${evo_rpe:-n/a}"
done
