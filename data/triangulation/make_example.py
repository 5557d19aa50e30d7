#!/usr/bin/env python3
"""Builds data/triangulation/maupertuis_300/ from the kapture "maupertuis" COLMAP model.

Keeps every camera and image, the first 300 points3D (ascending POINT3D_ID), and in each image only
the 2D points observed by a kept point (in their original order); POINT2D_IDX is remapped.  All
numbers are copied as text, untouched.  Usage:
    python3 data/triangulation/make_example.py ../shared/data/kapture_maupertuis_colmap/sparse \
        data/triangulation/maupertuis_300
"""
import os
import sys

KEEP = 300


def data_lines(path):
    with open(path) as f:
        return [l.rstrip("\n") for l in f if l.strip() and not l.startswith("#")]


def main(src, dst):
    points = {}
    for line in data_lines(os.path.join(src, "points3D.txt")):
        tok = line.split()
        points[int(tok[0])] = tok
    kept = set(sorted(points)[:KEEP])
    lines = data_lines(os.path.join(src, "images.txt"))
    remap = {}  # (image_id, old idx) -> new idx
    images_out = []
    for head, obs in zip(lines[0::2], lines[1::2]):
        image_id = int(head.split()[0])
        tok = obs.split()
        new_obs = []
        for old in range(len(tok) // 3):
            x, y, pid = tok[3 * old:3 * old + 3]
            if int(pid) in kept:
                remap[(image_id, old)] = len(new_obs)
                new_obs.append(f"{x} {y} {pid}")
        images_out.append(head + "\n" + " ".join(new_obs))
    os.makedirs(dst, exist_ok=True)
    with open(os.path.join(src, "cameras.txt")) as f, open(os.path.join(dst, "cameras.txt"), "w") as g:
        g.write(f.read())
    with open(os.path.join(dst, "images.txt"), "w") as g:
        g.write("# IMAGE_ID QW QX QY QZ TX TY TZ CAMERA_ID NAME / POINTS2D[] as (X Y POINT3D_ID)\n")
        g.write("\n".join(images_out) + "\n")
    with open(os.path.join(dst, "points3D.txt"), "w") as g:
        g.write("# POINT3D_ID X Y Z R G B ERROR TRACK[] as (IMAGE_ID POINT2D_IDX)\n")
        for pid in sorted(kept):
            tok = points[pid]
            track = tok[8:]
            new_track = []
            for i in range(0, len(track), 2):
                image_id, old = int(track[i]), int(track[i + 1])
                new_track.append(f"{image_id} {remap[(image_id, old)]}")
            g.write(" ".join(tok[:8] + new_track) + "\n")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
