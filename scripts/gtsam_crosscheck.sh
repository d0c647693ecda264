#!/usr/bin/env bash
# Cross-checks the `incremental-lm` back end against GTSAM's Levenberg-Marquardt on one g2o file.
#
#   scripts/gtsam_crosscheck.sh            generate the deterministic test graph (300 poses) and
#                                          check it
#   scripts/gtsam_crosscheck.sh FILE.g2o   check FILE.g2o
#
# Needs python3 with gtsam (`pip install gtsam`, installed here if missing). Writes into
# $WORK (default: a fresh temporary directory). See docs/backend.md.
set -euo pipefail
cd "$(dirname "$0")/.."
WORK=${WORK:-$(mktemp -d)}
python3 -c "import gtsam" 2>/dev/null || pip install gtsam
run() { cargo run --release -q -p slammot-algos --example optimize_g2o -- "$@"; }
if [ $# -ge 1 ]; then
    FILE=$1
else
    FILE=$WORK/crosscheck_graph.g2o
    run generate "$FILE"
fi
run "$FILE" "$WORK/slammot_poses.g2o" | tee "$WORK/slammot_stdout.txt"
python3 scripts/gtsam_crosscheck.py "$FILE" "$WORK/slammot_poses.g2o" "$WORK/slammot_stdout.txt"
