#!/usr/bin/python3
"""A 1,000,000-face binary STL (50,000,084 bytes, generated here) plans through `setup-planner plan
--server`, which streams it with UploadPlan, on a server whose single-message limit is 4 MiB (so
the mesh can only arrive in chunks). The JSON must equal the in-process plan's, stage timings
aside. Run by CTest with the label `heavy` (plain pass only, not under the sanitizers).
"""
import argparse
import json
import math
import os
import struct
import subprocess
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from loopback_server import LoopbackServer  # noqa: E402

ARGS = None


def write_torus_stl(path, nu=1000, nv=500, big=20.0, small=8.0):
    """A closed torus of 2 * nu * nv triangles, outward, as binary STL."""
    points = [[None] * nv for _ in range(nu)]
    for i in range(nu):
        u = 2 * math.pi * i / nu
        for j in range(nv):
            v = 2 * math.pi * j / nv
            ring = big + small * math.cos(v)
            points[i][j] = (ring * math.cos(u), ring * math.sin(u), small * math.sin(v))
    record = struct.Struct("<12fH")
    with open(path, "wb") as f:
        f.write(b"setup-planner upload test torus".ljust(80, b" "))
        f.write(struct.pack("<I", 2 * nu * nv))
        for i in range(nu):
            i1 = (i + 1) % nu
            for j in range(nv):
                j1 = (j + 1) % nv
                a, b, c, d = points[i][j], points[i1][j], points[i1][j1], points[i][j1]
                # Normals are left zero: the reader computes them from the winding.
                f.write(record.pack(0, 0, 0, *a, *b, *c, 0))
                f.write(record.pack(0, 0, 0, *a, *c, *d, 0))


def without_timings(x):
    if isinstance(x, dict):
        return {k: without_timings(v) for k, v in x.items() if k != "timings_s"}
    if isinstance(x, list):
        return [without_timings(v) for v in x]
    return x


class UploadLargeTest(unittest.TestCase):
    def test_million_face_stl_plans_through_the_server(self):
        with tempfile.TemporaryDirectory() as tmp:
            part = os.path.join(tmp, "torus_1m.stl")
            write_torus_stl(part)
            self.assertEqual(os.path.getsize(part), 84 + 50 * 1_000_000)
            server = LoopbackServer(ARGS.server, "--max-message-mb", "4")
            try:
                plan = [ARGS.client, "plan", part, "--tool-radius", "1", "--json", "-"]
                remote = subprocess.run(plan + ["--server", server.address, "--timeout", "1200"],
                                        capture_output=True, text=True, timeout=1300)
                self.assertEqual(remote.returncode, 0, remote.stderr)
            finally:
                _, log = server.stop(timeout=120)
            self.assertRegex(log, r"UploadPlan peer=\S+ bytes=50000084 faces=1000000 status=OK")
            local = subprocess.run(plan, capture_output=True, text=True, timeout=1300)
            self.assertEqual(local.returncode, 0, local.stderr)
            remote_plan = json.loads(remote.stdout)
            self.assertEqual(len(remote_plan["face_setup"]), 1_000_000)
            self.assertEqual(without_timings(remote_plan), without_timings(json.loads(local.stdout)))


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--server", required=True)
    parser.add_argument("--client", required=True)
    ARGS, rest = parser.parse_known_args()
    unittest.main(argv=[sys.argv[0]] + rest)
