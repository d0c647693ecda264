#!/usr/bin/env bash
# Cross-checks our CLEAR-MOT and identity metrics (the mot_eval example) against py-motmetrics
# on a pair of MOTChallenge-style track files (reports/src/export/mot.rs). Not part of CI.
#
#   scripts/motmetrics_crosscheck.sh                       # synthetic case, seed 1
#   scripts/motmetrics_crosscheck.sh --seed 5 --objects 12 --frames 150
#   scripts/motmetrics_crosscheck.sh GT.txt HYP.txt [--gate-m 2.0]
#   scripts/motmetrics_crosscheck.sh --generate DIR [--seed S --objects N --frames T]
#                                                          # only write DIR/gt.txt, DIR/hyp.txt
#
# Installs motmetrics into a virtual environment at ${VENV:-.venv-mot} (created if missing).
# py-motmetrics reads the files with motmetrics.io.loadtxt(fmt="mot15-2D"), which takes X, Y as
# a top-left corner (and shifts both by 1); ours are box centres in metres, so the distances
# are taken here between X, Y of both files (the shift cancels): the BEV centre distance
# sqrt(norm2squared_matrix(gt, hyp, max_d2=gate^2)), which gates the same pairs as ours
# (distance <= gate) and gives the accumulator's Hungarian the same costs (metres, not m^2).
# Compares MOTA, MOTP, switches, FP, FN, IDF1, IDP, IDR, IDTP, IDFP, IDFN to 1e-6; exits 1 on
# a mismatch.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
venv="${VENV:-$root/.venv-mot}"
gate=2.0 seed=1 objects=10 frames=120 gen_dir="" files=()
while (($#)); do
  case "$1" in
    --gate-m) gate="$2"; shift 2 ;;
    --seed) seed="$2"; shift 2 ;;
    --objects) objects="$2"; shift 2 ;;
    --frames) frames="$2"; shift 2 ;;
    --generate) gen_dir="$2"; shift 2 ;;
    -h|--help) sed -n '2,17p' "$0"; exit 0 ;;
    *) files+=("$1"); shift ;;
  esac
done

if [[ ! -x "$venv/bin/python" ]]; then
  python3 -m venv "$venv"
fi
"$venv/bin/python" -c "import motmetrics" 2>/dev/null || "$venv/bin/pip" install -q motmetrics
py="$venv/bin/python"

# The synthetic case: objects on straight lines through a common area (so tracks cross), born
# and dying at random frames; the tracker output has position noise, missed detections,
# fragments (a gap, then a new id), ID switches (a new id without a gap), identity swaps of two
# nearby objects, detections beyond the gate, short-lived false tracks, and whole frames
# missing from both files or from the hypotheses only. Fixed seed, numpy's default_rng.
generator=$(cat <<'PY'
import sys
import numpy as np

out_dir, seed, n_obj, n_frames = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
rng = np.random.default_rng(seed)
gt, hyp = [], []          # rows (frame, id, x, y), 0-based
next_hyp = [0]
def new_id():
    next_hyp[0] += 1
    return next_hyp[0] - 1
skip_all = set(rng.choice(n_frames, size=max(1, n_frames // 30), replace=False).tolist())
skip_hyp = set(rng.choice(n_frames, size=max(1, n_frames // 40), replace=False).tolist())
tracks = {}
for o in range(n_obj):
    start = int(rng.integers(0, n_frames // 2))
    end = int(rng.integers(start + n_frames // 4, n_frames + 1))
    heading = rng.uniform(0, 2 * np.pi)
    speed = rng.uniform(0.3, 1.2)  # metres per frame
    mid = (start + end) / 2
    centre = rng.normal(0, 4, size=2)
    d = np.array([np.cos(heading), np.sin(heading)])
    pos = {f: centre + d * speed * (f - mid) for f in range(start, end)}
    tracks[o] = pos
    hid = new_id()
    gap = 0
    for f in range(start, end):
        if f in skip_all:
            continue
        gt.append((f, o, *pos[f]))
        if gap > 0:
            gap -= 1
            if gap == 0:
                hid = new_id()        # fragment: re-acquired under a new id
            continue
        u = rng.random()
        if u < 0.05:
            gap = int(rng.integers(2, 6))
            continue
        if u < 0.12:
            continue                  # single missed detection
        if u < 0.14:
            hid = new_id()            # ID switch
        noise = rng.normal(0, 0.4, size=2)
        if rng.random() < 0.03:
            noise = rng.normal(0, 1.0, size=2) * 3.0  # a detection likely beyond the gate
        hyp.append((f, hid, *(pos[f] + noise)))
# Identity swaps: for pairs of objects that come within 3 m, exchange their hypothesis ids
# from that frame on (the tracker confuses them where they cross).
by_frame = {}
for row in hyp:
    by_frame.setdefault(row[0], []).append(list(row))
for f in sorted(by_frame):
    rows = by_frame[f]
    if len(rows) >= 2 and rng.random() < 0.05:
        a, b = rng.choice(len(rows), size=2, replace=False)
        if np.hypot(rows[a][2] - rows[b][2], rows[a][3] - rows[b][3]) < 6.0:
            ia, ib = rows[a][1], rows[b][1]
            for g in by_frame:
                if g >= f:
                    for r in by_frame[g]:
                        r[1] = ib if r[1] == ia else ia if r[1] == ib else r[1]
hyp = [tuple(r) for f in sorted(by_frame) for r in by_frame[f]]
# False tracks: short clutter tracks anywhere in the area.
for _ in range(max(1, n_obj // 2)):
    hid = new_id()
    start = int(rng.integers(0, n_frames - 3))
    p = rng.uniform(-25, 25, size=2)
    v = rng.normal(0, 0.5, size=2)
    for f in range(start, min(n_frames, start + int(rng.integers(2, 10)))):
        if f not in skip_all:
            hyp.append((f, hid, *(p + v * (f - start))))
hyp = [r for r in hyp if r[0] not in skip_hyp]
def write(path, rows):
    with open(path, "w") as fh:
        for f, i, x, y in sorted(rows, key=lambda r: (r[0], r[1])):
            fh.write(f"{f + 1},{i + 1},{x:.6f},{y:.6f},4.500000,1.800000,1.000000,0.000000000,0.000000\n")
write(f"{out_dir}/gt.txt", gt)
write(f"{out_dir}/hyp.txt", hyp)
print(f"{out_dir}: {len(gt)} ground-truth rows, {len(hyp)} hypothesis rows, "
      f"{len(set(r[1] for r in hyp))} hypothesis ids", file=sys.stderr)
PY
)

evaluator=$(cat <<'PY'
import json, sys
import numpy as np
import motmetrics as mm

gt_path, hyp_path, gate = sys.argv[1], sys.argv[2], float(sys.argv[3])
gt = mm.io.loadtxt(gt_path, fmt="mot15-2D")
hyp = mm.io.loadtxt(hyp_path, fmt="mot15-2D")
frames = sorted(set(gt.index.get_level_values(0)) | set(hyp.index.get_level_values(0)))
acc = mm.MOTAccumulator(auto_id=False)
def at(df, f):
    if f not in df.index.get_level_values(0):
        return np.empty(0, dtype=int), np.empty((0, 2))
    s = df.xs(f, level=0)
    return s.index.to_numpy(), s[["X", "Y"]].to_numpy(dtype=float)
for f in frames:
    oids, oxy = at(gt, f)
    hids, hxy = at(hyp, f)
    d2 = mm.distances.norm2squared_matrix(oxy, hxy, max_d2=gate ** 2)
    acc.update(oids, hids, np.sqrt(d2), frameid=f)
names = ["mota", "motp", "num_switches", "num_false_positives", "num_misses", "idf1", "idp",
         "idr", "idtp", "idfp", "idfn", "num_objects", "num_predictions", "num_frames"]
summary = mm.metrics.create().compute(acc, metrics=names, name="all")
print(json.dumps({k: float(summary[k].iloc[0]) for k in names}))
PY
)

if [[ -n "$gen_dir" ]]; then
  mkdir -p "$gen_dir"
  "$py" -c "$generator" "$gen_dir" "$seed" "$objects" "$frames"
  exit 0
fi
if ((${#files[@]} == 0)); then
  tmp="$(mktemp -d)"
  "$py" -c "$generator" "$tmp" "$seed" "$objects" "$frames"
  files=("$tmp/gt.txt" "$tmp/hyp.txt")
elif ((${#files[@]} != 2)); then
  echo "usage: $0 [GT.txt HYP.txt] [--gate-m G] [--seed S --objects N --frames T]" >&2
  exit 2
fi

ours=$(cd "$root" && cargo run -q -p slammot-reports --example mot_eval -- \
  "${files[0]}" "${files[1]}" --gate-m "$gate")
theirs=$("$py" -c "$evaluator" "${files[0]}" "${files[1]}" "$gate")
"$py" - "$ours" "$theirs" <<'PY'
import json, math, sys
ours, theirs = json.loads(sys.argv[1]), json.loads(sys.argv[2])
pairs = [("mota", "mota"), ("motp_m", "motp"), ("num_switches", "num_switches"),
         ("num_false_positives", "num_false_positives"), ("num_misses", "num_misses"),
         ("idf1", "idf1"), ("idp", "idp"), ("idr", "idr"), ("idtp", "idtp"), ("idfp", "idfp"),
         ("idfn", "idfn"), ("num_gt", "num_objects"), ("num_predictions", "num_predictions"),
         ("num_frames", "num_frames")]
bad = 0
print(f"{'metric':<20} {'ours':>14} {'py-motmetrics':>14}")
for a, b in pairs:
    x = ours.get(a)
    x = math.nan if x is None else float(x)
    y = theirs[b]
    same = (math.isnan(x) and math.isnan(y)) or abs(x - y) <= 1e-6
    bad += not same
    print(f"{a:<20} {x:>14.6f} {y:>14.6f}{'' if same else '   MISMATCH'}")
print("all equal to 1e-6" if not bad else f"{bad} mismatches")
sys.exit(1 if bad else 0)
PY
