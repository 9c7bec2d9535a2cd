#!/usr/bin/env python3
"""Open3D's segment_plane beside weldscan's RANSAC plane, on the same clouds.

Run by hand (not by CI), from the repository root:

    python3 -m venv /tmp/o3d && /tmp/o3d/bin/pip install open3d numpy
    /tmp/o3d/bin/python scripts/compare_open3d.py [--sizes 100000 1000000] [--repeat 5]

Open3D needs libgomp1 and libusb-1.0-0 (Debian packages). The clouds are
the bench's (crates/geometry/benches/ransac.rs): a plane with normal
(0.1, -0.2, 1)/|.|, distance 500 mm, uniform noise of sigma 0.1 mm,
40 % outliers uniform in a 200 x 200 x 200 mm box; threshold 0.3 mm.
Both run on every core of the machine; times are medians of --repeat runs,
file reading excluded. Prints one table row per size.
"""
import argparse
import json
import os
import subprocess
import tempfile
import time

import numpy as np
import open3d as o3d


def cloud(n, rng):
    normal = np.array([0.1, -0.2, 1.0])
    normal /= np.linalg.norm(normal)
    u = np.cross(normal, [1.0, 0.0, 0.0])
    u /= np.linalg.norm(u)
    v = np.cross(normal, u)
    outlier = rng.random(n) < 0.4
    a = rng.uniform(-100, 100, n)
    b = rng.uniform(-100, 100, n)
    e = rng.uniform(-0.173, 0.173, n)
    pts = normal * 500.0 + np.outer(a, u) + np.outer(b, v) + np.outer(e, normal)
    m = int(outlier.sum())
    pts[outlier] = np.column_stack(
        [rng.uniform(-100, 100, m), rng.uniform(-100, 100, m), rng.uniform(400, 600, m)]
    )
    return pts, normal


def angle_deg(n, truth):
    c = abs(float(np.dot(n / np.linalg.norm(n), truth)))
    return float(np.degrees(np.arccos(min(1.0, c))))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--sizes", type=int, nargs="+", default=[100_000, 1_000_000])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--iterations", type=int, default=1000, help="Open3D num_iterations")
    args = ap.parse_args()
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    subprocess.run(
        ["cargo", "build", "--release", "-q", "-p", "weldscan-geometry", "--example", "fit_plane"],
        cwd=root,
        check=True,
    )
    exe = os.path.join(root, "target", "release", "examples", "fit_plane")
    rng = np.random.default_rng(1)
    print("| points | Open3D ms | ours ms | speed-up | Open3D inliers | ours inliers | true inliers | Open3D normal err (deg) | ours normal err (deg) |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    with tempfile.TemporaryDirectory() as tmp:
        for n in args.sizes:
            pts, truth = cloud(n, rng)
            true_inliers = int((np.abs(pts @ truth - 500.0) <= 0.3).sum())
            path = os.path.join(tmp, f"cloud_{n}.xyz")
            np.savetxt(path, pts, fmt="%.6f")
            pcd = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(pts))
            times = []
            for _ in range(args.repeat):
                t0 = time.perf_counter()
                model, inl = pcd.segment_plane(distance_threshold=0.3, ransac_n=3, num_iterations=args.iterations)
                times.append((time.perf_counter() - t0) * 1e3)
            o3d_ms = float(np.median(times))
            o3d_err = angle_deg(np.array(model[:3]), truth)
            out = subprocess.run(
                [exe, "--cloud", path, "--threshold", "0.3", "--repeat", str(args.repeat), "--json"],
                check=True,
                capture_output=True,
                text=True,
            )
            ours = json.loads(out.stdout)
            ours_err = angle_deg(np.array(ours["normal"]), truth)
            print(
                f"| {n} | {o3d_ms:.1f} | {ours['time_ms']:.1f} | {o3d_ms / ours['time_ms']:.1f}x | {len(inl)} | "
                f"{ours['inliers']} | {true_inliers} | {o3d_err:.5f} | {ours_err:.5f} |"
            )


if __name__ == "__main__":
    main()
