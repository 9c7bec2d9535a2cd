#!/usr/bin/env python3
"""Open3D's segment_plane beside weldscan's RANSAC plane, on the same clouds.

Run by hand (not by CI), from the repository root:

    python3 -m venv /tmp/o3d && /tmp/o3d/bin/pip install open3d numpy
    /tmp/o3d/bin/python scripts/compare_open3d.py [--sizes 100000 1000000] [--repeat 5] [--clouds 20]

Open3D needs libgomp1 and libusb-1.0-0 (Debian packages). The clouds are
the bench's (crates/geometry/benches/ransac.rs): a plane with normal
(0.1, -0.2, 1)/|.|, distance 500 mm, uniform noise of sigma 0.1 mm,
40 % outliers uniform in a 200 x 200 x 200 mm box; threshold 0.3 mm.
Both run on every core of the machine; times are medians of --repeat runs
(of every run on every cloud), file reading excluded. Prints one table row
per size. With --clouds N, N clouds per size (seeds 1..N of numpy's
default_rng; seed 1 is the one cloud of the default run) and the row gives
the median and p95 (numpy's linear percentile) over the clouds of each
normal error and of each inlier count minus the true one (points within the
threshold of the true plane).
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
    ap.add_argument("--clouds", type=int, default=1, help="clouds per size (different seeds)")
    args = ap.parse_args()
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    subprocess.run(
        ["cargo", "build", "--release", "-q", "-p", "weldscan-geometry", "--example", "fit_plane"],
        cwd=root,
        check=True,
    )
    exe = os.path.join(root, "target", "release", "examples", "fit_plane")
    if args.clouds == 1:
        print("| points | Open3D ms | ours ms | speed-up | Open3D inliers | ours inliers | true inliers | Open3D normal err (deg) | ours normal err (deg) |")
        print("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    else:
        print(
            "| points | clouds | Open3D ms | ours ms | speed-up | Open3D − true inliers, median / p95 of abs | "
            "ours − true inliers, median / p95 of abs | Open3D normal err (deg), median / p95 | "
            "ours normal err (deg), median / p95 |"
        )
        print("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    # One generator per cloud: cloud k of every size from seed k (the
    # sizes' clouds of a default run come from seed 1 in turn, as before).
    rngs = [np.random.default_rng(k + 1) for k in range(args.clouds)]
    with tempfile.TemporaryDirectory() as tmp:
        for n in args.sizes:
            rows = []
            o3d_times, our_times = [], []
            for rng in rngs:
                pts, truth = cloud(n, rng)
                true_inliers = int((np.abs(pts @ truth - 500.0) <= 0.3).sum())
                path = os.path.join(tmp, f"cloud_{n}.xyz")
                np.savetxt(path, pts, fmt="%.6f")
                pcd = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(pts))
                for _ in range(args.repeat):
                    t0 = time.perf_counter()
                    model, inl = pcd.segment_plane(distance_threshold=0.3, ransac_n=3, num_iterations=args.iterations)
                    o3d_times.append((time.perf_counter() - t0) * 1e3)
                out = subprocess.run(
                    [exe, "--cloud", path, "--threshold", "0.3", "--repeat", str(args.repeat), "--json"],
                    check=True,
                    capture_output=True,
                    text=True,
                )
                ours = json.loads(out.stdout)
                our_times.append(ours["time_ms"])
                rows.append(
                    (
                        len(inl),
                        ours["inliers"],
                        true_inliers,
                        angle_deg(np.array(model[:3]), truth),
                        angle_deg(np.array(ours["normal"]), truth),
                    )
                )
            o3d_ms = float(np.median(o3d_times))
            our_ms = float(np.median(our_times))
            if args.clouds == 1:
                o3d_inl, our_inl, true_inliers, o3d_err, ours_err = rows[0]
                print(
                    f"| {n} | {o3d_ms:.1f} | {our_ms:.1f} | {o3d_ms / our_ms:.1f}x | {o3d_inl} | "
                    f"{our_inl} | {true_inliers} | {o3d_err:.5f} | {ours_err:.5f} |"
                )
                continue
            r = np.array(rows, dtype=float)
            o3d_diff, our_diff = r[:, 0] - r[:, 2], r[:, 1] - r[:, 2]

            def med_p95(v):
                return float(np.median(v)), float(np.percentile(v, 95))

            def counts(d):
                return f"{med_p95(d)[0]:+.1f} / {med_p95(np.abs(d))[1]:.1f}"

            def errs(e):
                m, p = med_p95(e)
                return f"{m:.5f} / {p:.5f}"

            print(
                f"| {n} | {args.clouds} | {o3d_ms:.1f} | {our_ms:.1f} | {o3d_ms / our_ms:.1f}x | {counts(o3d_diff)} | "
                f"{counts(our_diff)} | {errs(r[:, 3])} | {errs(r[:, 4])} |"
            )


if __name__ == "__main__":
    main()
