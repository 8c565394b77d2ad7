#!/usr/bin/env python3
"""Generates the example meshes (ASCII STL): the UR5's parallel gripper and the table.

Run from anywhere: python3 examples/robots/ur5/make_meshes.py
Every part is a closed axis-aligned box; a mesh is the union of its boxes' surfaces.
"""
import os

HERE = os.path.dirname(os.path.abspath(__file__))


def box_triangles(lo, hi):
    x0, y0, z0 = lo
    x1, y1, z1 = hi
    v = [(x0, y0, z0), (x1, y0, z0), (x1, y1, z0), (x0, y1, z0),
         (x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)]
    # faces as quads with outward normals (counter-clockwise seen from outside)
    quads = [((0, 3, 2, 1), (0, 0, -1)), ((4, 5, 6, 7), (0, 0, 1)),
             ((0, 1, 5, 4), (0, -1, 0)), ((2, 3, 7, 6), (0, 1, 0)),
             ((1, 2, 6, 5), (1, 0, 0)), ((0, 4, 7, 3), (-1, 0, 0))]
    tris = []
    for (a, b, c, d), n in quads:
        tris.append((n, v[a], v[b], v[c]))
        tris.append((n, v[a], v[c], v[d]))
    return tris


def write_stl(path, name, boxes):
    with open(path, "w") as f:
        f.write("solid %s\n" % name)
        for lo, hi in boxes:
            for n, a, b, c in box_triangles(lo, hi):
                f.write("  facet normal %g %g %g\n    outer loop\n" % n)
                for p in (a, b, c):
                    f.write("      vertex %.6f %.6f %.6f\n" % p)
                f.write("    endloop\n  endfacet\n")
        f.write("endsolid %s\n" % name)


# Gripper, in the frame of tool0 (z out of the flange). Palm 0.09 x 0.04 x 0.03; two fingers
# 0.01 x 0.02 x 0.08 whose inner faces are 0.054 apart (holds 0.05 m blocks with 2 mm play
# per side). The TCP (finger middle) is at z = 0.07.
GRIPPER = [
    ((-0.045, -0.02, 0.0), (0.045, 0.02, 0.03)),
    ((0.027, -0.01, 0.03), (0.037, 0.01, 0.11)),
    ((-0.037, -0.01, 0.03), (-0.027, 0.01, 0.11)),
]

# Table, in its own frame: top surface at z = 0, 1.0 x 1.4 x 0.04 top, four legs.
TABLE = [((-0.5, -0.7, -0.04), (0.5, 0.7, 0.0))]
for sx in (-1, 1):
    for sy in (-1, 1):
        cx, cy = sx * 0.45, sy * 0.65
        TABLE.append(((cx - 0.03, cy - 0.03, -0.74), (cx + 0.03, cy + 0.03, -0.04)))

if __name__ == "__main__":
    write_stl(os.path.join(HERE, "meshes", "gripper.stl"), "gripper", GRIPPER)
    write_stl(os.path.join(HERE, "..", "..", "meshes", "table.stl"), "table", TABLE)
