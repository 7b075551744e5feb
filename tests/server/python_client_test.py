#!/usr/bin/python3
"""A client that is not ours: Debian's python3-grpcio, with stubs generated from proto/ by protoc
and grpc_python_plugin, calls Plan and the standard health service of a real
setup-planner-server started on a loopback port. Run by CTest (tests/server/CMakeLists.txt).

Checks: health SERVING; a plan of a 2 x 2 x 2 cube given as packed arrays returns one entry per
face, unit setup directions and consistent areas; bad input is INVALID_ARGUMENT naming the field.
"""
import argparse
import importlib.util
import os
import subprocess
import sys
import unittest

import grpc

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from loopback_server import LoopbackServer  # noqa: E402

ARGS = None


def load_stubs(stubs_dir):
    sys.path.insert(0, stubs_dir)
    from setupplanner.v1 import setup_planner_pb2, setup_planner_pb2_grpc  # noqa: E402
    # grpc/health/v1/ cannot be imported as a package next to the real grpc package: load the
    # generated messages by path and call the method by name.
    path = os.path.join(stubs_dir, "grpc", "health", "v1", "health_pb2.py")
    spec = importlib.util.spec_from_file_location("sp_health_pb2", path)
    health_pb2 = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(health_pb2)
    return setup_planner_pb2, setup_planner_pb2_grpc, health_pb2


def cube_arrays(pb2):
    """A closed, outward cube [-1, 1]^3: 8 vertices, 12 triangles."""
    v = [(x, y, z) for x in (-1.0, 1.0) for y in (-1.0, 1.0) for z in (-1.0, 1.0)]
    idx = lambda x, y, z: 4 * x + 2 * y + z
    quads = [
        (idx(0, 0, 0), idx(0, 0, 1), idx(0, 1, 1), idx(0, 1, 0)),  # -x
        (idx(1, 0, 0), idx(1, 1, 0), idx(1, 1, 1), idx(1, 0, 1)),  # +x
        (idx(0, 0, 0), idx(1, 0, 0), idx(1, 0, 1), idx(0, 0, 1)),  # -y
        (idx(0, 1, 0), idx(0, 1, 1), idx(1, 1, 1), idx(1, 1, 0)),  # +y
        (idx(0, 0, 0), idx(0, 1, 0), idx(1, 1, 0), idx(1, 0, 0)),  # -z
        (idx(0, 0, 1), idx(1, 0, 1), idx(1, 1, 1), idx(0, 1, 1)),  # +z
    ]
    arrays = pb2.MeshArrays()
    for p in v:
        arrays.coordinates.extend(p)
    for a, b, c, d in quads:
        arrays.indices.extend([a, b, c, a, c, d])
    return arrays


class PythonClientTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.pb2, cls.pb2_grpc, cls.health_pb2 = load_stubs(ARGS.stubs)
        cls.server = LoopbackServer(ARGS.server)
        cls.channel = grpc.insecure_channel(cls.server.address)
        cls.stub = cls.pb2_grpc.SetupPlannerStub(cls.channel)

    @classmethod
    def tearDownClass(cls):
        cls.channel.close()
        cls.assert_exit, _ = cls.server.stop()

    def health(self, service):
        check = self.channel.unary_unary(
            "/grpc.health.v1.Health/Check",
            request_serializer=self.health_pb2.HealthCheckRequest.SerializeToString,
            response_deserializer=self.health_pb2.HealthCheckResponse.FromString)
        return check(self.health_pb2.HealthCheckRequest(service=service), timeout=10).status

    def test_health_reports_serving(self):
        serving = self.health_pb2.HealthCheckResponse.SERVING
        self.assertEqual(self.health(""), serving)
        self.assertEqual(self.health("setupplanner.v1.SetupPlanner"), serving)

    def test_plan_of_a_cube(self):
        request = self.pb2.PlanRequest(mesh=self.pb2.Mesh(arrays=cube_arrays(self.pb2)))
        request.tool.radius = 0.1
        request.options.seed = 7
        response = self.stub.Plan(request, timeout=120)
        plan = response.plan
        self.assertEqual(response.mesh.faces, 12)
        self.assertTrue(response.mesh.closed)
        self.assertEqual(len(plan.setups), 2)  # setups 0 = the default 2
        self.assertEqual(len(plan.face_setup), 12)
        for s in plan.face_setup:
            self.assertIn(s, (-1, 0, 1))
        for setup in plan.setups:
            d = setup.direction
            self.assertAlmostEqual(d.x * d.x + d.y * d.y + d.z * d.z, 1.0, places=9)
            self.assertEqual(len(setup.rotation), 9)
            self.assertEqual(len(setup.quaternion), 4)
        self.assertAlmostEqual(plan.total_area, 24.0, places=9)
        self.assertAlmostEqual(sum(s.area for s in plan.setups), plan.assigned_area, places=9)
        self.assertAlmostEqual(plan.coverage, plan.assigned_area / plan.total_area, places=12)
        # Deterministic: the same request gives the same plan.
        again = self.stub.Plan(request, timeout=120).plan
        again.stats.ClearField("timings")
        plan.stats.ClearField("timings")
        self.assertEqual(again, plan)

    def test_bad_input_names_the_field(self):
        request = self.pb2.PlanRequest(mesh=self.pb2.Mesh(arrays=cube_arrays(self.pb2)))
        request.mesh.arrays.indices[5] = 1000
        with self.assertRaises(grpc.RpcError) as raised:
            self.stub.Plan(request, timeout=60)
        self.assertEqual(raised.exception.code(), grpc.StatusCode.INVALID_ARGUMENT)
        self.assertIn("mesh.arrays: triangle 1 has vertex index 1000", raised.exception.details())


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--server", required=True)
    parser.add_argument("--stubs", required=True)
    ARGS, rest = parser.parse_known_args()
    unittest.main(argv=[sys.argv[0]] + rest)
