#!/usr/bin/env python3
"""Builds the bundled register-gps example from the Strecha fountain-P11 ground-truth cameras.

usage: make_gps_example.py STRECHA_CAMERA_DIR OUT_DIR [SEED]

1. The 11 ground-truth cameras (metres) are moved into an arbitrary "SfM" frame by a known
   similarity (scale 0.25, a random rotation, an offset) and written as a COLMAP text model
   (OUT_DIR/model: cameras.txt, images.txt, points3D.txt with no points).
2. The metric camera centres are placed in a local East-North-Up frame at EPFL (heading 30 deg),
   perturbed by GPS-like noise (at most 0.5 m), 3 of the 11 fixes are replaced by wrong ones
   (15-40 m off), and converted to WGS84 latitude/longitude/altitude (OUT_DIR/gps.csv).
3. OUT_DIR/truth.json holds the similarity from SfM centres to that ENU frame (origin = the
   first fix, as register-gps uses), the ENU origin and the indices of the true fixes.
Pure Python (WGS84 formulas as in GeographicLib's LocalCartesian), seeded.
"""
import json
import math
import os
import random
import sys

A = 6378137.0
F = 1 / 298.257223563
E2 = F * (2 - F)


def geodetic_to_ecef(lat, lon, h):
    p, l = math.radians(lat), math.radians(lon)
    n = A / math.sqrt(1 - E2 * math.sin(p) ** 2)
    return [(n + h) * math.cos(p) * math.cos(l), (n + h) * math.cos(p) * math.sin(l),
            (n * (1 - E2) + h) * math.sin(p)]


def ecef_to_geodetic(x, y, z):
    lon = math.atan2(y, x)
    p = math.hypot(x, y)
    lat = math.atan2(z, p * (1 - E2))
    h = 0.0
    for _ in range(20):
        n = A / math.sqrt(1 - E2 * math.sin(lat) ** 2)
        h = p / math.cos(lat) - n
        lat = math.atan2(z, p * (1 - E2 * n / (n + h)))
    return math.degrees(lat), math.degrees(lon), h


def enu_axes(lat, lon):
    p, l = math.radians(lat), math.radians(lon)
    e = [-math.sin(l), math.cos(l), 0.0]
    n = [-math.sin(p) * math.cos(l), -math.sin(p) * math.sin(l), math.cos(p)]
    u = [math.cos(p) * math.cos(l), math.cos(p) * math.sin(l), math.sin(p)]
    return e, n, u


def enu_to_geodetic(enu, origin):
    o = geodetic_to_ecef(*origin)
    e, n, u = enu_axes(origin[0], origin[1])
    x = [o[k] + enu[0] * e[k] + enu[1] * n[k] + enu[2] * u[k] for k in range(3)]
    return ecef_to_geodetic(*x)


def geodetic_to_enu(g, origin):
    o = geodetic_to_ecef(*origin)
    x = geodetic_to_ecef(*g)
    d = [x[k] - o[k] for k in range(3)]
    e, n, u = enu_axes(origin[0], origin[1])
    return [sum(d[k] * a[k] for k in range(3)) for a in (e, n, u)]


def matmul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def matvec(a, v):
    return [sum(a[i][k] * v[k] for k in range(3)) for i in range(3)]


def transpose(a):
    return [[a[j][i] for j in range(3)] for i in range(3)]


def quat_to_rot(w, x, y, z):
    n = math.sqrt(w * w + x * x + y * y + z * z)
    w, x, y, z = w / n, x / n, y / n, z / n
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]


def rot_to_quat(r):
    # Shepperd's method, w >= 0.
    tr = r[0][0] + r[1][1] + r[2][2]
    if tr > 0:
        s = math.sqrt(tr + 1.0) * 2
        q = [0.25 * s, (r[2][1] - r[1][2]) / s, (r[0][2] - r[2][0]) / s, (r[1][0] - r[0][1]) / s]
    elif r[0][0] > r[1][1] and r[0][0] > r[2][2]:
        s = math.sqrt(1.0 + r[0][0] - r[1][1] - r[2][2]) * 2
        q = [(r[2][1] - r[1][2]) / s, 0.25 * s, (r[0][1] + r[1][0]) / s, (r[0][2] + r[2][0]) / s]
    elif r[1][1] > r[2][2]:
        s = math.sqrt(1.0 + r[1][1] - r[0][0] - r[2][2]) * 2
        q = [(r[0][2] - r[2][0]) / s, (r[0][1] + r[1][0]) / s, 0.25 * s, (r[1][2] + r[2][1]) / s]
    else:
        s = math.sqrt(1.0 + r[2][2] - r[0][0] - r[1][1]) * 2
        q = [(r[1][0] - r[0][1]) / s, (r[0][2] + r[2][0]) / s, (r[1][2] + r[2][1]) / s, 0.25 * s]
    return q if q[0] >= 0 else [-c for c in q]


def orthonormalize(r):
    # Gram-Schmidt on columns (Strecha files print R to 6 digits).
    cols = [[r[i][j] for i in range(3)] for j in range(3)]
    out = []
    for c in cols:
        for o in out:
            d = sum(c[k] * o[k] for k in range(3))
            c = [c[k] - d * o[k] for k in range(3)]
        n = math.sqrt(sum(x * x for x in c))
        out.append([x / n for x in c])
    return [[out[j][i] for j in range(3)] for i in range(3)]


def read_camera(path):
    rows = [list(map(float, line.split())) for line in open(path) if line.strip()]
    k = rows[0:3]
    r_wc = orthonormalize(rows[4:7])  # camera-to-world
    c = rows[7]
    w, h = int(rows[8][0]), int(rows[8][1])
    return k, r_wc, c, w, h


def main():
    cam_dir, out_dir = sys.argv[1], sys.argv[2]
    rng = random.Random(int(sys.argv[3]) if len(sys.argv) > 3 else 11)
    files = sorted(f for f in os.listdir(cam_dir) if f.endswith(".camera"))
    cams = [read_camera(os.path.join(cam_dir, f)) for f in files]
    names = [f.replace(".camera", "") for f in files]
    # World (metres) -> SfM frame: x_sfm = s_w R_w x + t_w.
    s_w = 0.25
    R_w = quat_to_rot(*[rng.gauss(0, 1) for _ in range(4)])
    t_w = [rng.uniform(-5, 5) for _ in range(3)]
    # World -> ENU: heading rotation about up, plus an offset.
    hdg = math.radians(30.0)
    R_e = [[math.cos(hdg), -math.sin(hdg), 0], [math.sin(hdg), math.cos(hdg), 0], [0, 0, 1]]
    t_e = [12.0, -7.0, 1.5]
    origin_site = (46.5191, 6.5668, 400.0)
    os.makedirs(os.path.join(out_dir, "model"), exist_ok=True)
    with open(os.path.join(out_dir, "model", "cameras.txt"), "w") as f:
        f.write("# Camera list with one line of data per camera:\n")
        f.write("#   CAMERA_ID, MODEL, WIDTH, HEIGHT, PARAMS[]\n")
        for i, (k, _, _, w, h) in enumerate(cams):
            f.write(f"{i + 1} PINHOLE {w} {h} {k[0][0]!r} {k[1][1]!r} {k[0][2]!r} {k[1][2]!r}\n")
    sfm_centres = []
    with open(os.path.join(out_dir, "model", "images.txt"), "w") as f:
        f.write("# Image list with two lines of data per image:\n")
        f.write("#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME\n")
        f.write("#   POINTS2D[] as (X, Y, POINT3D_ID)\n")
        for i, (_, r_wc, c, _, _) in enumerate(cams):
            # In the SfM frame: camera-to-world rotation R_w r_wc, centre s_w R_w c + t_w.
            r_cw_sfm = transpose(matmul(R_w, r_wc))
            c_sfm = [s_w * v + t_w[j] for j, v in enumerate(matvec(R_w, c))]
            sfm_centres.append(c_sfm)
            t_sfm = [-v for v in matvec(r_cw_sfm, c_sfm)]
            q = rot_to_quat(r_cw_sfm)
            f.write(f"{i + 1} {q[0]!r} {q[1]!r} {q[2]!r} {q[3]!r} {t_sfm[0]!r} {t_sfm[1]!r} "
                    f"{t_sfm[2]!r} {i + 1} {names[i]}\n\n")
    with open(os.path.join(out_dir, "model", "points3D.txt"), "w") as f:
        f.write("# 3D point list (empty: only the cameras matter for GPS registration)\n")
    wrong = sorted(rng.sample(range(len(cams)), 3))
    fixes = []
    for i, (_, _, c, _, _) in enumerate(cams):
        enu = [v + t_e[j] for j, v in enumerate(matvec(R_e, c))]
        d = [rng.gauss(0, 1) for _ in range(3)]
        dn = math.sqrt(sum(x * x for x in d))
        mag = 0.5 * rng.random() if i not in wrong else rng.uniform(15, 40)
        enu = [enu[j] + mag * d[j] / dn for j in range(3)]
        fixes.append(enu_to_geodetic(enu, origin_site))
    with open(os.path.join(out_dir, "gps.csv"), "w") as f:
        f.write("image_name,latitude,longitude,altitude\n")
        for name, (lat, lon, alt) in zip(names, fixes):
            f.write(f"{name},{lat:.10f},{lon:.10f},{alt:.4f}\n")
    # Truth in register-gps's frame: ENU at the first fix.
    origin = fixes[0]
    shift = geodetic_to_enu(origin_site, origin)  # site ENU -> first-fix ENU, up to curvature
    # SfM -> world: x = R_w^T (x_sfm - t_w) / s_w; world -> site ENU: R_e x + t_e.
    R = matmul(R_e, transpose(R_w))
    s = 1.0 / s_w
    t = [v + t_e[j] + shift[j] for j, v in enumerate(matvec(R, [-x / s_w for x in t_w]))]
    truth = {"scale": s, "R": R, "t": t, "enu_origin": list(origin),
             "true_fixes": [i for i in range(len(cams)) if i not in wrong],
             "wrong_fixes": wrong, "names": names,
             "note": "t is approximate to ~1e-6 m (the two ENU frames differ by a tiny rotation)"}
    json.dump(truth, open(os.path.join(out_dir, "truth.json"), "w"), indent=1)


if __name__ == "__main__":
    main()
