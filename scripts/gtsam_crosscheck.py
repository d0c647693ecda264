#!/usr/bin/env python3
"""GTSAM side of the back-end cross-check (see gtsam_crosscheck.sh and docs/backend.md).

    gtsam_crosscheck.py GRAPH.g2o OURS_POSES.g2o OURS_STDOUT.txt

Reads GRAPH.g2o with gtsam.readG2o(file, False). Edges from a vertex named on a `FIX` line (the
anchor that slammot writes for unary factors) become PriorFactorPose2 on their target with the
same measurement and noise model, and the anchor is dropped; without unary factors a prior on
the first pose (its initial value, sigma 1e-3 on each axis) is added, as slammot's
optimize_g2o example does. Optimises with Levenberg-Marquardt (tolerances 1e-14, at most 200
iterations), prints the initial and final errors (GTSAM's 0.5 sum of squared whitened errors),
compares them with slammot's final cost, evaluates GTSAM's error at slammot's poses, and
compares the poses. Exits 1 if the final costs differ by more than 1e-6 (relative to
max(1, cost)).
"""
import math
import sys

import gtsam
import numpy as np

PRIOR_SIGMA = 1e-3
TOLERANCE = 1e-6


def fixed_vertices(path):
    fixed = set()
    with open(path) as f:
        for line in f:
            fields = line.split()
            if fields and fields[0] == "FIX":
                fixed.update(int(x) for x in fields[1:])
    return fixed


def read_poses(path):
    poses = {}
    with open(path) as f:
        for line in f:
            fields = line.split()
            if fields and fields[0] == "VERTEX_SE2":
                poses[int(fields[1])] = gtsam.Pose2(*map(float, fields[2:5]))
    return poses


def read_ours(path):
    values = {}
    with open(path) as f:
        for line in f:
            fields = line.split()
            if len(fields) == 2:
                values[fields[0]] = fields[1]
    return values


def build(path):
    loaded, initial = gtsam.readG2o(path, False)
    fixed = fixed_vertices(path)
    graph = gtsam.NonlinearFactorGraph()
    unary = 0
    for i in range(loaded.size()):
        factor = loaded.at(i)
        k1, k2 = factor.keys()
        if k2 in fixed:
            raise SystemExit(f"edge {k1} -> {k2} ends at a fixed vertex")
        if k1 in fixed:
            graph.add(gtsam.PriorFactorPose2(k2, factor.measured(), factor.noiseModel()))
            unary += 1
        else:
            graph.add(factor)
    for a in fixed:
        if initial.exists(a):
            initial.erase(a)
    if unary == 0:
        first = min(initial.keys())
        noise = gtsam.noiseModel.Diagonal.Sigmas(np.full(3, PRIOR_SIGMA))
        graph.add(gtsam.PriorFactorPose2(first, initial.atPose2(first), noise))
        print(f"added a prior on vertex {first} (sigma {PRIOR_SIGMA})")
    return graph, initial


def main():
    if len(sys.argv) != 4:
        raise SystemExit(__doc__)
    path, ours_poses_path, ours_stdout_path = sys.argv[1:]
    graph, initial = build(path)
    params = gtsam.LevenbergMarquardtParams()
    params.setMaxIterations(200)
    params.setRelativeErrorTol(1e-14)
    params.setAbsoluteErrorTol(1e-14)
    optimizer = gtsam.LevenbergMarquardtOptimizer(graph, initial, params)
    result = optimizer.optimize()
    gtsam_initial, gtsam_final = graph.error(initial), graph.error(result)
    print(f"gtsam   poses {initial.size()} factors {graph.size()} iterations {optimizer.iterations()}")
    print(f"gtsam   initial_cost {gtsam_initial:.12e}")
    print(f"gtsam   final_cost   {gtsam_final:.12e}")

    ours = read_ours(ours_stdout_path)
    ours_initial, ours_final = float(ours["initial_cost"]), float(ours["final_cost"])
    ours_poses = read_poses(ours_poses_path)
    ours_values = gtsam.Values()
    for key, pose in ours_poses.items():
        ours_values.insert(key, pose)
    print(f"slammot initial_cost {ours_initial:.12e}")
    print(f"slammot final_cost   {ours_final:.12e}")
    print(f"gtsam error at slammot's poses {graph.error(ours_values):.12e}")

    dx = dy = dt = 0.0
    for key in initial.keys():
        a, b = result.atPose2(key), ours_poses[key]
        dx = max(dx, abs(a.x() - b.x()))
        dy = max(dy, abs(a.y() - b.y()))
        dt = max(dt, abs(math.remainder(a.theta() - b.theta(), 2 * math.pi)))
    print(f"max pose difference: x {dx:.3e} m, y {dy:.3e} m, theta {dt:.3e} rad")
    initial_diff = abs(gtsam_initial - ours_initial)
    final_diff = abs(gtsam_final - ours_final)
    print(f"|initial cost difference| {initial_diff:.3e}, |final cost difference| {final_diff:.3e}")
    if final_diff > TOLERANCE * max(1.0, gtsam_final):
        print("FAIL: final costs differ by more than the tolerance")
        sys.exit(1)
    print("OK: final costs agree within 1e-6")


if __name__ == "__main__":
    main()
