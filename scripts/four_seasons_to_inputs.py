#!/usr/bin/env python3
"""Turns the 4Seasons sample (../shared/data/4seasons_vo_gnss_sample) into register-gps inputs.

usage: four_seasons_to_inputs.py SAMPLE_DIR OUT_DIR [STRIDE]

VO keyframe poses (result.txt) are matched to GNSS-fused poses (GNSSPoses.txt) by timestamp
(nearest, < 1 ms).  Every STRIDE-th match (default 1) becomes an image of a COLMAP text model
whose camera centre is the VO position, and a GPS fix: the GNSS position mapped to ECEF with
transform_e_gpsw, then to WGS84 latitude/longitude/altitude.  The data stay outside the
repository (their licence is unverified); this script is how the figures in docs were made.
"""
import bisect
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from make_gps_example import ecef_to_geodetic, quat_to_rot, matvec, transpose, rot_to_quat  # noqa


def read_transform(path, name):
    lines = [l.strip() for l in open(path)]
    for i, l in enumerate(lines):
        if l.startswith("#") and name in l:
            v = list(map(float, lines[i + 1].split(",")))
            return v[:3], v[3:7]  # translation, quaternion (x, y, z, w)
    raise SystemExit(f"{name} not found in {path}")


def main():
    src, out = sys.argv[1], sys.argv[2]
    stride = int(sys.argv[3]) if len(sys.argv) > 3 else 1
    t_e, q_e = read_transform(os.path.join(src, "Transformations.txt"), "transform_e_gpsw")
    R_e = quat_to_rot(q_e[3], q_e[0], q_e[1], q_e[2])
    vo = []
    for line in open(os.path.join(src, "result.txt")):
        f = line.split()
        if len(f) == 8:
            vo.append((float(f[0]), [float(x) for x in f[1:4]], [float(x) for x in f[4:8]]))
    vo.sort()
    times = [v[0] for v in vo]
    pairs = []
    for line in open(os.path.join(src, "GNSSPoses.txt")):
        if line.startswith("#") or not line.strip():
            continue
        f = line.split(",")
        ts = int(f[0]) * 1e-9
        k = bisect.bisect_left(times, ts)
        best = min((j for j in (k - 1, k) if 0 <= j < len(vo)), key=lambda j: abs(times[j] - ts))
        if abs(times[best] - ts) < 1e-3:
            pairs.append((vo[best], [float(x) for x in f[1:4]]))
    pairs = pairs[::stride]
    os.makedirs(os.path.join(out, "model"), exist_ok=True)
    with open(os.path.join(out, "model", "cameras.txt"), "w") as f:
        f.write("1 PINHOLE 800 400 500 500 400 200\n")
    with open(os.path.join(out, "model", "images.txt"), "w") as f, \
            open(os.path.join(out, "gps.csv"), "w") as g:
        g.write("image_name,latitude,longitude,altitude\n")
        for i, ((ts, c, q), p) in enumerate(pairs):
            r_cw = transpose(quat_to_rot(q[3], q[0], q[1], q[2]))  # VO pose is camera-to-world
            t = [-x for x in matvec(r_cw, c)]
            qw = rot_to_quat(r_cw)
            name = f"{ts:.6f}.png"
            f.write(f"{i + 1} {qw[0]!r} {qw[1]!r} {qw[2]!r} {qw[3]!r} {t[0]!r} {t[1]!r} {t[2]!r} 1 "
                    f"{name}\n\n")
            ecef = [v + t_e[j] for j, v in enumerate(matvec(R_e, p))]
            lat, lon, alt = ecef_to_geodetic(*ecef)
            g.write(f"{name},{lat:.10f},{lon:.10f},{alt:.4f}\n")
    open(os.path.join(out, "model", "points3D.txt"), "w").close()
    print(f"{len(pairs)} matched poses written to {out}")


if __name__ == "__main__":
    main()
