#!/usr/bin/env python3
"""Writes a mesh turned by one of three fixed general rotations (and moved), as a float32 binary
STL: the copy a CAD export in an assembly's coordinates would give (docs/QUALITY.md, "Turned
copies").
    bench/plan/turn_mesh.py IN OUT K      K = 1, 2 or 3
IN: STL (binary or ASCII) or OBJ (v / f lines; polygons fanned)."""
import math
import struct
import sys

# Unit quaternions (w, x, y, z) and translations, fixed so that every table uses the same copies.
TURNS = {
    1: ((0.8660254, 0.2886751, 0.2886751, 0.2886751), (13.0, -7.0, 5.0)),
    2: ((0.3535534, -0.6123724, 0.6123724, 0.3535534), (-40.0, 25.0, 90.0)),
    3: ((0.1, 0.7, -0.5, 0.5), (250.0, 120.0, -310.0)),
}


def read_mesh(path):
    data = open(path, "rb").read()
    tris = []
    if path.lower().endswith(".obj"):
        verts = []
        for line in data.decode("utf-8", "replace").splitlines():
            p = line.split()
            if not p:
                continue
            if p[0] == "v":
                verts.append(tuple(float(c) for c in p[1:4]))
            elif p[0] == "f":
                idx = [int(q.split("/")[0]) for q in p[1:]]
                idx = [i - 1 if i > 0 else len(verts) + i for i in idx]
                for k in range(1, len(idx) - 1):
                    tris.append((verts[idx[0]], verts[idx[k]], verts[idx[k + 1]]))
        return tris
    if len(data) >= 84:
        count = struct.unpack_from("<I", data, 80)[0]
        if 84 + 50 * count == len(data):
            for i in range(count):
                v = struct.unpack_from("<12f", data, 84 + 50 * i)
                tris.append((v[3:6], v[6:9], v[9:12]))
            return tris
    verts = []
    for line in data.decode("utf-8", "replace").splitlines():
        p = line.split()
        if p and p[0] == "vertex":
            verts.append(tuple(float(c) for c in p[1:4]))
            if len(verts) == 3:
                tris.append(tuple(verts))
                verts = []
    return tris


def main():
    src, dst, k = sys.argv[1], sys.argv[2], int(sys.argv[3])
    (w, x, y, z), shift = TURNS[k]
    n = math.sqrt(w * w + x * x + y * y + z * z)
    w, x, y, z = w / n, x / n, y / n, z / n
    r = ((1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)),
         (2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)),
         (2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)))

    def turn(v):
        return tuple(sum(r[i][j] * v[j] for j in range(3)) + shift[i] for i in range(3))

    tris = read_mesh(src)
    with open(dst, "wb") as out:
        out.write(b"turned by bench/plan/turn_mesh.py".ljust(80, b" "))
        out.write(struct.pack("<I", len(tris)))
        for t in tris:
            out.write(struct.pack("<3f", 0.0, 0.0, 0.0))
            for v in t:
                out.write(struct.pack("<3f", *turn(v)))
            out.write(b"\0\0")
    print(f"{dst}: {len(tris)} triangles, turn {k}")


if __name__ == "__main__":
    main()
