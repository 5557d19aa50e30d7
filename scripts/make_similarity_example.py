#!/usr/bin/env python3
"""Writes a synthetic similarity problem with planted outliers (pure Python, seeded).

usage: make_similarity_example.py N OUTLIER_RATIO SEED OUT.json
The first round(N (1 - ratio)) points are inliers of a random similarity (scale in [0.2, 5])
with noise below 0.3 epsilon; the rest are moved far away.  The truth goes into "truth".
"""
import json
import math
import os
import random
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from make_gps_example import quat_to_rot  # noqa: E402


def main():
    n, ratio, seed, out = int(sys.argv[1]), float(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
    rng = random.Random(seed)
    eps = 0.05
    R = quat_to_rot(*[rng.gauss(0, 1) for _ in range(4)])
    s = math.exp(rng.uniform(math.log(0.2), math.log(5.0)))
    t = [rng.uniform(-10, 10) for _ in range(3)]
    n_in = round(n * (1 - ratio))
    src, dst = [], []
    for i in range(n):
        u = [rng.uniform(-1, 1) for _ in range(3)]
        v = [s * sum(R[r][c] * u[c] for c in range(3)) + t[r] for r in range(3)]
        if i < n_in:
            d = [rng.gauss(0, 1) for _ in range(3)]
            dn = math.sqrt(sum(x * x for x in d))
            mag = 0.3 * eps * rng.random()
            v = [v[r] + mag * d[r] / dn for r in range(3)]
        else:
            v = [t[r] + 20 * s * rng.uniform(-1, 1) for r in range(3)]
        src.append(u)
        dst.append(v)
    json.dump({"kind": "similarity", "source": src, "target": dst, "epsilon": eps,
               "scale_range": [0.2, 5.0],
               "truth": {"scale": s, "R": R, "t": t, "inliers": list(range(n_in))}},
              open(out, "w"), indent=1)


if __name__ == "__main__":
    main()
