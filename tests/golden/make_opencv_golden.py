#!/usr/bin/env python3
"""Golden files for weldscan's OpenCV FileStorage support (tests/interop.rs).

Run by hand, never in CI (needs opencv-python-headless and numpy from PyPI):

    python3 -m venv /tmp/cvenv && /tmp/cvenv/bin/pip install opencv-python-headless numpy
    /tmp/cvenv/bin/python tests/golden/make_opencv_golden.py          # write the golden files
    /tmp/cvenv/bin/python tests/golden/make_opencv_golden.py --check  # load ours in OpenCV

Writing: `opencv_camera.yml` (distortion 1x5, as cv2.calibrateCamera returns it)
and `opencv_camera_5x1.yml` (distortion 5x1) are written by cv2.FileStorage
itself, in the layout of OpenCV's calibration sample (image_width,
image_height, camera_matrix, distortion_coefficients, avg_reprojection_error).

Checking: `weldscan_camera.yml` (written by weldscan's writer; the test
`opencv_writer_matches_golden` keeps it equal to what the writer produces)
and `ros_camera_info.yaml` are loaded with cv2.FileStorage, and K and the
distortion are compared with the values below.
"""
import os
import sys

import cv2
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))

# A camera like the KR16 recording's (0-based principal point), with skew.
K = np.array([[3026.4127, 0.25, 1038.7781],
              [0.0, 3029.8123, 569.4512],
              [0.0, 0.0, 1.0]], dtype=np.float64)
DIST = np.array([[-0.046812, 0.370345, 0.000123, -0.000456, -1.234567]], dtype=np.float64)
SIZE = (2048, 1088)
AVG_ERR = 0.1934


def write(name, dist):
    fs = cv2.FileStorage(os.path.join(HERE, name), cv2.FILE_STORAGE_WRITE)
    fs.write("image_width", SIZE[0])
    fs.write("image_height", SIZE[1])
    fs.write("camera_matrix", K)
    fs.write("distortion_coefficients", dist)
    fs.write("avg_reprojection_error", AVG_ERR)
    fs.release()
    print("wrote", name)


def check(name, dist_key="distortion_coefficients"):
    path = os.path.join(HERE, name)
    fs = cv2.FileStorage(path, cv2.FILE_STORAGE_READ)
    if not fs.isOpened():
        sys.exit(f"{name}: cv2.FileStorage cannot open it")
    k = fs.getNode("camera_matrix").mat()
    d = fs.getNode(dist_key).mat()
    w = int(fs.getNode("image_width").real())
    h = int(fs.getNode("image_height").real())
    fs.release()
    if k is None or d is None:
        sys.exit(f"{name}: camera_matrix or {dist_key} missing")
    dk = np.abs(k - K).max()
    dd = np.abs(d.reshape(-1)[:5] - DIST.reshape(-1)).max()
    ok = dk < 1e-9 and dd < 1e-12 and (w, h) == SIZE
    print(f"{name}: OpenCV {cv2.__version__} read K max|diff| {dk:.3g}, "
          f"distortion max|diff| {dd:.3g}, size {w}x{h}: {'OK' if ok else 'MISMATCH'}")
    return ok


if __name__ == "__main__":
    if "--check" in sys.argv:
        results = [check("weldscan_camera.yml")]
        if os.path.exists(os.path.join(HERE, "ros_camera_info.yaml")):
            results.append(check("ros_camera_info.yaml"))
        sys.exit(0 if all(results) else 1)
    write("opencv_camera.yml", DIST)
    write("opencv_camera_5x1.yml", DIST.reshape(5, 1))
