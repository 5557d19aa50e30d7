"""Shared fixtures of the Python tests: the repository's data and the CLI binary."""

from __future__ import annotations

import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
DATA = ROOT / "data"
# The CLI the results are compared with: CERTIGEO_BINARY, else the README's build/bin/certigeo.
CLI = pathlib.Path(os.environ.get("CERTIGEO_BINARY", ROOT / "build" / "bin" / "certigeo"))

# Fields that measure time, not the answer.
TIME_KEYS = frozenset({"time_s", "wall_time_s", "solve_time_s", "setup_time_s"})


def load(path: pathlib.Path | str) -> dict:
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def run_cli(*args: str, timeout: float = 300) -> tuple[int, dict]:
    """Runs the certigeo binary with --json; (exit code, parsed stdout)."""
    proc = subprocess.run([str(CLI), *args, "--json"], capture_output=True, text=True,
                          timeout=timeout)
    return proc.returncode, json.loads(proc.stdout) if proc.stdout.strip() else {}


def cli_or_skip() -> pathlib.Path:
    if not CLI.exists():
        pytest.skip(f"{CLI} not built: the CLI comparison needs `bash scripts/build.sh` first")
    return CLI


def without_times(x):
    """x with every timing field removed, recursively (for equality of two solves)."""
    if isinstance(x, dict):
        return {k: without_times(v) for k, v in x.items() if k not in TIME_KEYS}
    if isinstance(x, list):
        return [without_times(v) for v in x]
    return x


def quat_to_R(qw: float, qx: float, qy: float, qz: float) -> np.ndarray:
    q = np.array([qw, qx, qy, qz]) / np.linalg.norm([qw, qx, qy, qz])
    w, x, y, z = q
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])


def colmap_tracks(model_dir: pathlib.Path, min_views: int = 3) -> list[dict]:
    """Triangulation problems from a COLMAP text model (SIMPLE_PINHOLE / PINHOLE cameras):
    one per 3D point seen in at least `min_views` images, with COLMAP's point as "colmap_xyz"."""
    cams = {}
    for line in (model_dir / "cameras.txt").read_text().splitlines():
        if not line.strip() or line.startswith("#"):
            continue
        f = line.split()
        p = [float(v) for v in f[4:]]
        if f[1] == "SIMPLE_PINHOLE":
            K = [[p[0], 0, p[1]], [0, p[0], p[2]], [0, 0, 1]]
        elif f[1] == "PINHOLE":
            K = [[p[0], 0, p[2]], [0, p[1], p[3]], [0, 0, 1]]
        else:
            continue
        cams[int(f[0])] = K
    images = {}
    lines = [l for l in (model_dir / "images.txt").read_text().splitlines() if not l.startswith("#")]
    for head, pts in zip(lines[0::2], lines[1::2]):
        f = head.split()
        xy = pts.split()
        images[int(f[0])] = {
            "R": quat_to_R(*map(float, f[1:5])), "t": np.array([float(v) for v in f[5:8]]),
            "K": cams[int(f[8])],
            "points2D": [(float(xy[k]), float(xy[k + 1])) for k in range(0, len(xy), 3)]}
    problems = []
    for line in (model_dir / "points3D.txt").read_text().splitlines():
        if not line.strip() or line.startswith("#"):
            continue
        f = line.split()
        track = [(int(f[k]), int(f[k + 1])) for k in range(8, len(f), 2)]
        if len(track) < min_views:
            continue
        cameras, obs = [], []
        for image_id, idx in track:
            im = images[image_id]
            cameras.append({"K": im["K"], "R": im["R"].tolist(), "t": im["t"].tolist()})
            obs.append(list(im["points2D"][idx]))
        problems.append({"kind": "triangulation", "cameras": cameras, "observations": obs,
                         "threshold_px": 10.0, "relaxation": "auto",
                         "colmap_xyz": [float(v) for v in f[1:4]]})
    return problems


@pytest.fixture(scope="session")
def similarity_problem() -> dict:
    return load(DATA / "similarity" / "synthetic_n50_o75.json")


@pytest.fixture(scope="session")
def absolute_pose_problem() -> dict:
    return load(DATA / "absolute_pose" / "synthetic_n40_o45.json")


@pytest.fixture(scope="session")
def relative_pose_problem() -> dict:
    return load(DATA / "relative_pose" / "synthetic_n8_o15.json")


@pytest.fixture(scope="session")
def triangulation_problems() -> list[dict]:
    return colmap_tracks(DATA / "triangulation" / "maupertuis_300", min_views=4)
