#!/usr/bin/env python3
"""Writes a closed height-field block as a binary little-endian PLY (shared vertices).

    bench/plan/heightfield.py OUT.ply N

The block spans [0, 100] x [0, 100] x [0, z(x, y)] with a bumpy top z = 15 + 3 sin(x / 7) cos(y / 9)
+ 2 sin((x + y) / 13); the top and the bottom are N x N grids of quads (two triangles each) and the
four walls one quad per boundary cell, so the part has 4 N^2 + 8 N faces (N = 500: 1,004,000). Every
edge is shared by exactly two faces and the faces are wound outward. Used by bench/plan/ for the
1M-face plan figures of docs/PERFORMANCE.md ("Test parts"); needs numpy
(python3-numpy, installed by scripts/install-deps.sh).
"""
import sys

import numpy as np


def main():
    out, n = sys.argv[1], int(sys.argv[2])
    g = np.linspace(0.0, 100.0, n + 1)
    x, y = np.meshgrid(g, g, indexing="ij")  # x[i, j] = g[i], y[i, j] = g[j]
    z = 15.0 + 3.0 * np.sin(x / 7.0) * np.cos(y / 9.0) + 2.0 * np.sin((x + y) / 13.0)
    top = np.stack([x, y, z], axis=-1).reshape(-1, 3)
    bottom = np.stack([x, y, np.zeros_like(z)], axis=-1).reshape(-1, 3)
    vertices = np.concatenate([top, bottom]).astype("<f4")
    m = (n + 1) * (n + 1)

    def t(i, j):
        return i * (n + 1) + j

    i, j = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    i, j = i.ravel(), j.ravel()
    a, b, c, d = t(i, j), t(i + 1, j), t(i + 1, j + 1), t(i, j + 1)
    # Top faces up (+z): (a, b, c), (a, c, d) are counter-clockwise seen from above.
    faces = [np.stack([a, b, c], 1), np.stack([a, c, d], 1)]
    # Bottom faces down.
    faces += [np.stack([a + m, c + m, b + m], 1), np.stack([a + m, d + m, c + m], 1)]
    k = np.arange(n)
    # Walls: each boundary edge p -> q of the top, traversed counter-clockwise seen from above,
    # with the outward wall quad (p, p', q', q) seen from outside.
    loops = [
        (t(k, 0), t(k + 1, 0)),  # y = 0, x increasing
        (t(n, k), t(n, k + 1)),  # x = 100, y increasing
        (t(n - k, n), t(n - k - 1, n)),  # y = 100, x decreasing
        (t(0, n - k), t(0, n - k - 1)),  # x = 0, y decreasing
    ]
    for p, q in loops:
        faces += [np.stack([p, p + m, q + m], 1), np.stack([p, q + m, q], 1)]
    faces = np.concatenate(faces).astype("<i4")
    with open(out, "wb") as f:
        f.write(
            (
                "ply\nformat binary_little_endian 1.0\n"
                f"element vertex {len(vertices)}\nproperty float x\nproperty float y\nproperty float z\n"
                f"element face {len(faces)}\nproperty list uchar int vertex_indices\nend_header\n"
            ).encode()
        )
        rec = np.zeros(len(faces), dtype=[("n", "u1"), ("v", "<i4", 3)])
        rec["n"] = 3
        rec["v"] = faces
        f.write(vertices.tobytes())
        f.write(rec.tobytes())
    print(f"{out}: {len(vertices)} vertices, {len(faces)} faces")


if __name__ == "__main__":
    main()
