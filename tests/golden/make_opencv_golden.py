#!/usr/bin/env python3
"""Golden files for weldscan's OpenCV FileStorage support (tests/interop.rs).

Run by hand, never in CI (needs opencv-python-headless and numpy from PyPI):

    python3 -m venv /tmp/cvenv && /tmp/cvenv/bin/pip install opencv-python-headless numpy
    /tmp/cvenv/bin/python tests/golden/make_opencv_golden.py          # write the golden files
    /tmp/cvenv/bin/python tests/golden/make_opencv_golden.py --check  # load ours in OpenCV

Writing: `opencvN_camera.yml` (distortion 1x5, as cv2.calibrateCamera returns
it) and `opencvN_camera_5x1.yml` (distortion 5x1), N the OpenCV major version
(4 writes the `%YAML:1.0` header, 5 writes `%YAML 1.2`; run the script with
both, e.g. `pip install "opencv-python-headless<5"` in a second venv), are
written by cv2.FileStorage
itself, in the layout of OpenCV's calibration sample (image_width,
image_height, camera_matrix, distortion_coefficients, avg_reprojection_error).

Checking: `weldscan_camera.yml` (written by weldscan's writer; the test
`opencv_writer_matches_golden` keeps it equal to what the writer produces;
`cargo test --test main bless_writer_golden -- --ignored` rewrites it)
is loaded with cv2.FileStorage and `ros_camera_info.yaml` with PyYAML (when
installed), and K and the distortion are compared with the values below.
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


def check_ros(name):
    """The ROS file is plain YAML (camera_calibration_parsers reads it with
    yaml-cpp; OpenCV's FileStorage does not read it: no !!opencv-matrix)."""
    import yaml

    with open(os.path.join(HERE, name)) as f:
        doc = yaml.safe_load(f)
    k = np.array(doc["camera_matrix"]["data"]).reshape(3, 3)
    d = np.array(doc["distortion_coefficients"]["data"])
    p = np.array(doc["projection_matrix"]["data"]).reshape(3, 4)
    ok = (np.abs(k - K).max() < 1e-9 and np.abs(d - DIST.reshape(-1)).max() < 1e-12
          and np.abs(p[:, :3] - K).max() < 1e-9 and doc["distortion_model"] == "plumb_bob"
          and (doc["image_width"], doc["image_height"]) == SIZE)
    print(f"{name}: PyYAML {yaml.__version__} read K, D, P with the ROS field names: {'OK' if ok else 'MISMATCH'}")
    return ok


if __name__ == "__main__":
    if "--check" in sys.argv:
        results = [check("weldscan_camera.yml")]
        try:
            results.append(check_ros("ros_camera_info.yaml"))
        except ImportError:
            print("ros_camera_info.yaml: PyYAML not installed, not checked")
        sys.exit(0 if all(results) else 1)
    major = cv2.__version__.split(".")[0]
    write(f"opencv{major}_camera.yml", DIST)
    write(f"opencv{major}_camera_5x1.yml", DIST.reshape(5, 1))
