#!/usr/bin/python3
"""examples/python_client.py against a real setup-planner-server. Run by CTest.

The example generates its own stubs from proto/ (protoc + grpc_python_plugin) and streams a bundled
part with UploadPlan; its JSON must hold the plan the in-process `setup-planner plan` computes for
the same options (every face's setup, the setup directions bit for bit, the coverage), its summary
must name each setup, and a bad option must end with INVALID_ARGUMENT naming the field.
"""
import argparse
import json
import os
import subprocess
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from loopback_server import LoopbackServer  # noqa: E402

ARGS = None
PART = "block_featuretype.stl"


class PythonExampleTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.server = LoopbackServer(ARGS.server)
        cls.address = cls.server.address
        cls.part = os.path.join(ARGS.source, "examples", PART)

    @classmethod
    def tearDownClass(cls):
        cls.server.stop()

    def example(self, *extra):
        return subprocess.run(
            ["/usr/bin/python3", os.path.join(ARGS.source, "examples", "python_client.py"), self.part,
             "--server", self.address, "--weld-tolerance", "1e-6", "--seed", "3", *extra],
            capture_output=True, text=True, timeout=600)

    def test_json_holds_the_in_process_plan(self):
        run = self.example("--tool-radius", "0.5", "--json")
        self.assertEqual(run.returncode, 0, run.stderr)
        remote = json.loads(run.stdout)
        local = json.loads(subprocess.run(
            [ARGS.client, "plan", self.part, "--weld-tolerance", "1e-6", "--seed", "3", "--tool-radius", "0.5",
             "--json", "-"], capture_output=True, text=True, check=True, timeout=600).stdout)
        plan = remote["plan"]
        self.assertEqual(int(remote["mesh"]["faces"]), len(local["face_setup"]))
        self.assertEqual([s for s in plan["face_setup"]], local["face_setup"])
        self.assertEqual(len(plan["setups"]), len(local["setups"]))
        for mine, theirs in zip(plan["setups"], local["setups"]):
            d = mine["direction"]
            # Proto JSON leaves zero components out; int64 travels as a string.
            self.assertEqual([d.get("x", 0.0), d.get("y", 0.0), d.get("z", 0.0)], theirs["direction"])
            self.assertEqual(int(mine["face_count"]), theirs["face_count"])
        self.assertEqual(plan["coverage"], local["coverage"])

    def test_summary_names_every_setup(self):
        run = self.example("--tool-radius", "0.5", "--setups", "3")
        self.assertEqual(run.returncode, 0, run.stderr)
        self.assertIn(f"{PART}: 3476 faces", run.stdout)
        for k in range(3):
            self.assertRegex(run.stdout, rf"setup {k}: direction \(")
        self.assertIn("load 1.00", run.stderr)  # the server's progress events

    def test_bad_option_is_invalid_argument_naming_the_field(self):
        run = self.example("--tool-radius", "-1")
        self.assertEqual(run.returncode, 1)
        self.assertIn("INVALID_ARGUMENT", run.stderr)
        self.assertIn("tool.radius", run.stderr)


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--server", required=True)
    parser.add_argument("--client", required=True)
    parser.add_argument("--source", required=True)
    ARGS, rest = parser.parse_known_args()
    unittest.main(argv=[sys.argv[0]] + rest)
