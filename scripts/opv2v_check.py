#!/usr/bin/env python3
"""Checks an OPV2V-format export (`slammot run SCENARIO --export-opv2v DIR`) as OpenCOOD would
read it, with PyYAML and numpy only (no open3d, no OpenCOOD).

Not part of CI. Needs: pip install pyyaml numpy

Usage: scripts/opv2v_check.py DIR [--max-frames N]

For every scene folder of DIR and every CAV folder in it (numeric names, as OpenCOOD sorts
them): the frames (the `.yaml` files, as OpenCOOD lists them) must be the same in every CAV
folder, each with its `.pcd`; per CAV and frame it prints the number of points and of listed
vehicles. Every point is placed in the world with the frame's `lidar_pose` by the rule of
OpenCOOD's `x_to_world` (reimplemented below from its formula: [x, y, z, roll, yaw, pitch] in
metres and degrees), and every listed vehicle's box is built as OpenCOOD builds it
(`location + center`, half sizes `extent`, rotation from `angle` = [roll, yaw, pitch]); a
vehicle with no point within 0.1 m of its box is a failure. Exit code 1 on any failure.
"""

import os
import sys

import numpy as np
import yaml

MARGIN_M = 0.1


def x_to_world(pose):
    """4x4 matrix from the [x, y, z, roll, yaw, pitch] pose (metres, degrees)."""
    x, y, z, roll, yaw, pitch = pose
    cy, sy = np.cos(np.radians(yaw)), np.sin(np.radians(yaw))
    cr, sr = np.cos(np.radians(roll)), np.sin(np.radians(roll))
    cp, sp = np.cos(np.radians(pitch)), np.sin(np.radians(pitch))
    m = np.identity(4)
    m[:3, 3] = [x, y, z]
    m[0, :3] = [cp * cy, cy * sp * sr - sy * cr, -cy * sp * cr - sy * sr]
    m[1, :3] = [sy * cp, sy * sp * sr + cy * cr, -sy * sp * cr + cy * sr]
    m[2, :3] = [sp, -cp * sr, cp * cr]
    return m


def read_pcd(path):
    """(n, 4) float32 x, y, z, intensity of a binary or ASCII float32 PCD."""
    with open(path, "rb") as f:
        data = f.read()
    header, fields, n = {}, [], 0
    at = 0
    while True:
        end = data.index(b"\n", at)
        line = data[at:end].decode().strip()
        at = end + 1
        if not line or line.startswith("#"):
            continue
        key, *rest = line.split()
        header[key] = rest
        if key == "DATA":
            break
    fields = header["FIELDS"]
    n = int(header["POINTS"][0])
    if header["DATA"][0] == "binary":
        arr = np.frombuffer(data[at:at + 4 * n * len(fields)], dtype="<f4").reshape(n, len(fields))
    else:
        arr = np.loadtxt(data[at:].decode().splitlines(), dtype=np.float32, ndmin=2)
    cols = [fields.index(k) for k in ("x", "y", "z")]
    inten = arr[:, fields.index("intensity")] if "intensity" in fields else np.zeros(n, np.float32)
    return np.column_stack([arr[:, cols], inten])


def box_has_points(veh, world_xyz):
    """Whether a point of world_xyz lies in the vehicle's box grown by MARGIN_M."""
    loc, center, ext = np.array(veh["location"]), np.array(veh["center"]), np.array(veh["extent"])
    roll, yaw, pitch = veh["angle"]
    to_world = x_to_world(list(loc + center) + [roll, yaw, pitch])
    local = (np.linalg.inv(to_world) @ np.c_[world_xyz, np.ones(len(world_xyz))].T).T[:, :3]
    return bool(np.any(np.all(np.abs(local) <= ext + MARGIN_M, axis=1)))


def check_scene(scene, max_frames):
    cavs = sorted(d for d in os.listdir(scene) if os.path.isdir(os.path.join(scene, d)))
    cavs.sort(key=int)
    failures = 0
    frames = {c: sorted(f[:-5] for f in os.listdir(os.path.join(scene, c)) if f.endswith(".yaml"))
              for c in cavs}
    names = {}
    names_file = os.path.join(scene, "cav_names.yaml")
    if os.path.exists(names_file):
        with open(names_file) as f:
            names = {str(k): v for k, v in yaml.safe_load(f).items()}
    first = frames[cavs[0]]
    for c in cavs:
        if frames[c] != first:
            print(f"FAIL {scene}: CAV {c} has other frames than CAV {cavs[0]}")
            failures += 1
    print(f"scene {os.path.basename(scene)}: {len(cavs)} CAVs, {len(first)} frames")
    for c in cavs:
        total_pts, total_veh, empty = 0, 0, 0
        for stem in frames[c][:max_frames]:
            base = os.path.join(scene, c, stem)
            with open(base + ".yaml") as f:
                ann = yaml.safe_load(f)
            for key in ("lidar_pose", "true_ego_pos", "ego_speed", "vehicles"):
                if key not in ann:
                    print(f"FAIL {base}.yaml: no {key}")
                    failures += 1
            pts = read_pcd(base + ".pcd")
            world = (x_to_world(ann["lidar_pose"]) @ np.c_[pts[:, :3], np.ones(len(pts))].T).T
            vehicles = ann.get("vehicles") or {}
            for vid, veh in vehicles.items():
                if not box_has_points(veh, world[:, :3]):
                    print(f"FAIL {base}: vehicle {vid} has no point in its box")
                    failures += 1
            total_pts += len(pts)
            total_veh += len(vehicles)
            empty += len(vehicles) == 0
        n = min(len(frames[c]), max_frames)
        print(f"  CAV {c} ({names.get(c, '?')}): {n} frames checked, {total_pts} points "
              f"({total_pts / max(n, 1):.0f} a frame), {total_veh} vehicle boxes "
              f"({total_veh / max(n, 1):.1f} a frame), {empty} frames with none")
    return failures


def main():
    args = sys.argv[1:]
    if not args:
        print(__doc__)
        return 2
    max_frames = 10 ** 9
    if "--max-frames" in args:
        i = args.index("--max-frames")
        max_frames = int(args[i + 1])
        del args[i:i + 2]
    root = args[0]
    scenes = sorted(os.path.join(root, d) for d in os.listdir(root)
                    if os.path.isdir(os.path.join(root, d)))
    failures = sum(check_scene(s, max_frames) for s in scenes)
    print("OK: every listed vehicle has points in its box" if failures == 0
          else f"{failures} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
