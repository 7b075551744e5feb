"""Tests of the FreeCAD CAM add-on (client/freecad/) in headless FreeCAD against a real
setup-planner-server started on a loopback port.

Run by CTest (tests/freecad/CMakeLists.txt) as
    SP_SERVER=<setup-planner-server> SETUP_PLANNER_STUBS=<build>/proto/python \
        /usr/lib/freecad/bin/freecadcmd-python3 tests/freecad/plan_jobs_test.py
FreeCAD's interpreter takes no script arguments, hence the environment variables.
"""

import hashlib
import os
import random
import socket
import subprocess
import sys
import tempfile
import traceback
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "client", "freecad", "SetupPlanner"))
sys.path.insert(0, os.path.join(ROOT, "tests", "support"))

import FreeCAD  # noqa: E402
from loopback_server import LoopbackServer  # noqa: E402
from test_certificates import issue, make_ca  # noqa: E402
import Part  # noqa: E402

import setup_planner_freecad as spf  # noqa: E402
from setup_planner_freecad import face_results, jobs as jobs_mod, placement, preferences, tessellation  # noqa: E402

STEP_PART = os.path.join(HERE, "data", "pocket_block.step")
TOOL_RADIUS = 3.0
SERVER = None


def free_port():
    """A loopback port nothing listens on (bound, then released)."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def new_doc_with_part(name):
    doc = FreeCAD.newDocument(name)
    obj = doc.addObject("Part::Feature", "PocketBlock")
    obj.Shape = Part.read(STEP_PART)
    doc.recompute()
    return doc, obj


def object_names(doc):
    return sorted(o.Name for o in doc.Objects)


def unit(v):
    return v.normalize() if v.Length > 0 else v


class PlanJobsTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.doc, cls.obj = new_doc_with_part("PlanJobs")
        cls.jobs = spf.plan_jobs(cls.doc, cls.obj, server=SERVER, tool_radius=TOOL_RADIUS, setups=3)
        cls.plan = cls.jobs.response.plan

    def test_one_job_per_setup_named_after_it(self):
        self.assertEqual(len(self.jobs), len(self.plan.setups))
        self.assertEqual(len(self.jobs), 3)
        for i, job in enumerate(self.jobs):
            self.assertTrue(job.Label.startswith(f"Setup {i + 1} ("), job.Label)
            self.assertEqual(job.SetupIndex, i)
            self.assertIs(self.doc.getObject(job.Name), job)
            self.assertEqual(job.Model.Group[0].Objects[0], self.obj)

    def test_model_clone_placement_turns_setup_direction_to_plus_z(self):
        for job, setup in zip(self.jobs, self.plan.setups):
            d = FreeCAD.Vector(setup.direction.x, setup.direction.y, setup.direction.z)
            turned = job.Model.Group[0].Placement.multVec(d)
            self.assertLess((turned - FreeCAD.Vector(0, 0, 1)).Length, 1e-9, job.Label)
            self.assertLess((job.SetupDirection - d).Length, 1e-12)

    def test_stock_is_rotated_model_bounding_box_plus_allowance(self):
        for job in self.jobs:
            clone = job.Model.Group[0]
            # The rotated part, computed here independently of the clone.
            expected = self.obj.Shape.copy()
            expected.Placement = clone.Placement
            model_bb = clone.Shape.BoundBox
            stock_bb = job.Stock.Shape.BoundBox
            self.assertLess(abs(model_bb.XMin - expected.BoundBox.XMin), 1e-6)
            self.assertLess(abs(model_bb.ZMax - expected.BoundBox.ZMax), 1e-6)
            for lo, hi, slo, shi in (
                (model_bb.XMin, model_bb.XMax, stock_bb.XMin, stock_bb.XMax),
                (model_bb.YMin, model_bb.YMax, stock_bb.YMin, stock_bb.YMax),
                (model_bb.ZMin, model_bb.ZMax, stock_bb.ZMin, stock_bb.ZMax),
            ):
                self.assertAlmostEqual(slo, lo - 1.0, delta=1e-6)
                self.assertAlmostEqual(shi, hi + 1.0, delta=1e-6)

    def test_face_lists_cover_the_per_face_results(self):
        names = {f"Face{i + 1}" for i in range(len(self.obj.Shape.Faces))}
        cad = self.jobs.cad_faces
        self.assertEqual({f.name for f in cad}, names)
        listed = set()
        for s, job in enumerate(self.jobs):
            expected = [f.name for f in cad if f.area_per_setup[s] > 0]
            self.assertEqual(list(job.SetupFaces), expected)
            listed.update(job.SetupFaces)
            self.assertEqual(list(job.UnreachedFaces), face_results.unreached_faces(cad))
        listed.update(self.jobs[0].UnreachedFaces)
        listed.update(face_results.unplanned_faces(cad))
        self.assertEqual(listed, names)
        # Per-face areas add up to the plan's own totals.
        self.assertAlmostEqual(sum(f.area for f in cad), self.plan.total_area, delta=1e-6 * self.plan.total_area)
        assigned = sum(sum(f.area_per_setup) for f in cad)
        self.assertAlmostEqual(assigned, self.plan.assigned_area, delta=1e-6 * self.plan.total_area)
        # Every face area is the B-rep face's own area (the tessellation is within 1 %).
        for f, face in zip(cad, self.obj.Shape.Faces):
            self.assertAlmostEqual(f.area, face.Area, delta=0.01 * face.Area, msg=f.name)

    def test_blind_hole_too_narrow_for_the_ball_is_unreached(self):
        # The 2 mm-radius blind hole's bottom (a plane at y = 32) cannot hold a 3 mm ball.
        bottom = [
            f"Face{i + 1}"
            for i, face in enumerate(self.obj.Shape.Faces)
            if face.Surface.TypeId == "Part::GeomPlane" and abs(face.CenterOfMass.y - 32.0) < 1e-6
        ]
        self.assertEqual(len(bottom), 1)
        self.assertIn(bottom[0], self.jobs[0].UnreachedFaces)
        for job in self.jobs:
            self.assertNotIn(bottom[0], job.SetupFaces)

    def test_server_read_a_closed_mesh(self):
        # Per-face tessellation with merged points must still close the solid.
        mesh = self.jobs.response.mesh
        self.assertTrue(mesh.closed)
        self.assertEqual(mesh.degenerate_faces, 0)

    def test_alternatives_switch_and_back(self):
        alts = self.jobs.alternatives
        # The API offers at least the plan and the MHP answer before refinement.
        self.assertGreaterEqual(len(alts), 2)
        self.assertEqual(alts[0].label, "the plan")
        for k in list(range(1, len(alts))) + [0]:
            self.jobs.switch(k)
            for job, d in zip(self.jobs, alts[k].directions):
                turned = job.Model.Group[0].Placement.multVec(d)
                self.assertLess((turned - FreeCAD.Vector(0, 0, 1)).Length, 1e-9)
                bb, sb = job.Model.Group[0].Shape.BoundBox, job.Stock.Shape.BoundBox
                self.assertAlmostEqual(sb.ZMax, bb.ZMax + 1.0, delta=1e-6)
        self.assertEqual(self.jobs.current, 0)
        self.assertEqual(list(self.jobs[0].SetupFaces), face_results.faces_of_setup(self.jobs.cad_faces, 0))
        with self.assertRaises(IndexError):
            self.jobs.switch(len(alts))


class ToolControllerTest(unittest.TestCase):
    def test_radius_is_half_the_tool_controllers_diameter(self):
        doc, obj = new_doc_with_part("ToolController")
        try:
            from setup_planner_freecad.freecad_cam import PathJob  # noqa: F401 (loads the CAM modules)
            try:  # FreeCAD 1.0
                from Path.Tool import Controller as PathToolController
            except ImportError:
                from PathScripts import PathToolController
            tc = PathToolController.Create()
            tc.Tool.Diameter = 7.0
            self.assertEqual(spf._tool_radius(tc), 3.5)
            self.assertEqual(spf._tool_radius(tc.Tool), 3.5)
            jobs = spf.plan_jobs(doc, obj, server=SERVER, tool_radius=tc, setups=2)
            self.assertEqual(len(jobs), 2)
        finally:
            FreeCAD.closeDocument(doc.Name)


class UploadTest(unittest.TestCase):
    """STEP bytes (when the server's API reads STEP) and our own tessellation name the same faces."""

    def test_step_and_tessellation_agree_on_every_face(self):
        from setup_planner_freecad import api_stubs, plan_request

        pb2, _ = api_stubs.load()
        doc, obj = new_doc_with_part("Uploads")
        try:
            mesh_jobs = spf.plan_jobs(doc, obj, server=SERVER, tool_radius=TOOL_RADIUS, setups=2, upload="mesh")
            self.assertEqual(len(mesh_jobs.response.plan.face_setup), sum(f.triangles for f in mesh_jobs.cad_faces))
            if not plan_request.step_supported(pb2):
                before = object_names(doc)
                with self.assertRaises(spf.PlanError) as ctx:
                    spf.plan_jobs(doc, obj, server=SERVER, tool_radius=TOOL_RADIUS, upload="step")
                self.assertIn("has no MESH_FORMAT_STEP", ctx.exception.message)
                self.assertEqual(object_names(doc), before)
                return
            step_jobs = spf.plan_jobs(doc, obj, server=SERVER, tool_radius=TOOL_RADIUS, setups=2, upload="step")
            self.assertEqual(step_jobs.response.mesh.faces, len(step_jobs.response.plan.face_setup))
            by_name = {f.name: f for f in mesh_jobs.cad_faces}
            self.assertEqual([f.name for f in step_jobs.cad_faces], [f.name for f in mesh_jobs.cad_faces])
            for f in step_jobs.cad_faces:
                self.assertAlmostEqual(f.area, by_name[f.name].area, delta=0.02 * f.area, msg=f.name)
            # The faces no 3 mm ball reaches are the same whatever was sent.
            self.assertIn("Face19", step_jobs[0].UnreachedFaces)
            self.assertIn("Face19", mesh_jobs[0].UnreachedFaces)
        finally:
            FreeCAD.closeDocument(doc.Name)


class StreamedUploadTest(unittest.TestCase):
    """With an API that has UploadPlan the request travels in chunks; the plan is Plan's."""

    def test_upload_matches_plan(self):
        import grpc
        from setup_planner_freecad import api_stubs, planner_call, plan_request, upload

        pb2, pb2_grpc = api_stubs.load()
        shape = Part.read(STEP_PART)
        request, tess = plan_request.build(pb2, shape, "PocketBlock", TOOL_RADIUS, 2, "mesh", None, {})
        if not upload.has_upload(pb2):
            # Without UploadPlan in the API, plan() is the unary Plan call.
            self.assertFalse(hasattr(pb2_grpc.SetupPlannerStub(grpc.insecure_channel(SERVER)), "UploadPlan"))
            return
        msgs = list(upload.messages(pb2, request))
        header = msgs[0].header
        data = b"".join(m.chunk for m in msgs[1:])
        self.assertTrue(all(0 < len(m.chunk) <= upload.CHUNK_BYTES for m in msgs[1:]))
        self.assertEqual(header.total_size, len(data))
        self.assertEqual(header.arrays.faces, tess.triangle_count)
        self.assertFalse(header.request.HasField("mesh"))
        coordinates, indices = upload.unpack_arrays(data, header.arrays.vertices, header.arrays.faces)
        self.assertEqual(coordinates, list(request.mesh.arrays.coordinates))
        self.assertEqual(indices, list(request.mesh.arrays.indices))
        stages = []
        streamed = planner_call.plan(pb2, pb2_grpc, SERVER, request, 120, lambda s, f: stages.append(s))
        self.assertIn("load", stages)
        with grpc.insecure_channel(SERVER) as channel:
            unary = pb2_grpc.SetupPlannerStub(channel).Plan(request, timeout=120)
        self.assertEqual(list(streamed.plan.face_setup), list(unary.plan.face_setup))
        self.assertEqual(
            [(s.direction.x, s.direction.y, s.direction.z) for s in streamed.plan.setups],
            [(s.direction.x, s.direction.y, s.direction.z) for s in unary.plan.setups],
        )


class AlternativesTest(unittest.TestCase):
    """alternatives.of_plan on hand-made plans: served alternatives, or the unrefined fallback."""

    def plan(self, directions):
        from setup_planner_freecad import api_stubs

        pb2, _ = api_stubs.load()
        plan = pb2.SetupPlan()
        for d in directions:
            s = plan.setups.add()
            s.direction.x, s.direction.y, s.direction.z = d
            m = FreeCAD.Rotation(FreeCAD.Vector(*d), FreeCAD.Vector(0, 0, 1)).toMatrix()
            s.rotation.extend([m.A11, m.A12, m.A13, m.A21, m.A22, m.A23, m.A31, m.A32, m.A33])
        return plan

    def test_unrefined_directions_are_the_fallback_alternative(self):
        from setup_planner_freecad import alternatives

        plan = self.plan([(0, 0, 1), (0, 0, -1)])
        for d in ((0, 0.6, 0.8), (0, 0, -1)):
            v = plan.unrefined_directions.add()
            v.x, v.y, v.z = d
        alts = alternatives.of_plan(plan, None)
        self.assertEqual([a.label for a in alts], ["the plan", "before local refinement (MHP answer)"])
        self.assertLess((alts[1].rotations[0].multVec(FreeCAD.Vector(0, 0.6, 0.8)) - FreeCAD.Vector(0, 0, 1)).Length,
                        1e-12)
        # Unrefined directions equal to the plan's are no alternative.
        same = self.plan([(0, 0, 1), (0, 0, -1)])
        same.unrefined_directions.extend(s.direction for s in same.setups)
        self.assertEqual(len(alternatives.of_plan(same, None)), 1)

    def test_served_alternatives_skip_the_plan_itself(self):
        from setup_planner_freecad import alternatives

        plan = self.plan([(0, 0, 1), (1, 0, 0)])
        if "alternatives" not in plan.DESCRIPTOR.fields_by_name:
            self.assertEqual(len(alternatives.of_plan(plan, None)), 1)
            return
        for dirs in (((0, 0, 1), (1, 0, 0)), ((0, 0, 1), (-1, 0, 0))):
            a = plan.alternatives.add()
            for d in dirs:
                v = a.directions.add()
                v.x, v.y, v.z = d
            a.coverage = 0.5
        alts = alternatives.of_plan(plan, None)
        self.assertEqual([a.label for a in alts], ["the plan", "ranked 2 by the server"])
        self.assertEqual(alts[1].axis_labels, ["+Z", "-X"])
        self.assertLess((alts[1].rotations[1].multVec(FreeCAD.Vector(-1, 0, 0)) - FreeCAD.Vector(0, 0, 1)).Length,
                        1e-12)


class UndoTest(unittest.TestCase):
    def test_one_undo_step_removes_every_job(self):
        doc, obj = new_doc_with_part("Undo")
        try:
            doc.UndoMode = 1
            before = object_names(doc)
            jobs = spf.plan_jobs(doc, obj, server=SERVER, tool_radius=TOOL_RADIUS, setups=2)
            self.assertEqual(len(jobs), 2)
            self.assertIn("Setup planner: Jobs", doc.UndoNames)
            doc.undo()
            self.assertEqual(object_names(doc), before)
        finally:
            FreeCAD.closeDocument(doc.Name)


class MeshObjectTest(unittest.TestCase):
    def test_mesh_triangles_are_planned_and_named_as_faces(self):
        import Mesh

        doc = FreeCAD.newDocument("MeshPart")
        try:
            mesh = doc.addObject("Mesh::Feature", "ScannedBlock")
            mesh.Mesh = Mesh.Mesh(Part.read(STEP_PART).tessellate(0.5))
            mesh.Placement = FreeCAD.Placement(FreeCAD.Vector(5, -3, 2), FreeCAD.Rotation(FreeCAD.Vector(1, 1, 0), 30))
            doc.recompute()
            points, facets = mesh.Mesh.Topology
            before = object_names(doc)
            with self.assertRaises(spf.PlanError):
                spf.plan_jobs(doc, mesh, server=f"127.0.0.1:{free_port()}", tool_radius=TOOL_RADIUS)
            self.assertEqual(object_names(doc), before)

            jobs = spf.plan_jobs(doc, mesh, server=SERVER, tool_radius=TOOL_RADIUS, setups=2)
            plan = jobs.response.plan
            self.assertEqual(len(jobs), 2)
            self.assertEqual(len(plan.face_setup), len(facets))
            model = jobs[0].Model.Group[0].Objects[0]
            self.assertEqual(model.Name, "ScannedBlock_faces")
            self.assertEqual(len(model.Shape.Faces), len(facets))  # no degenerate triangle here
            # The faces shape sits where the mesh is shown (placement applied).
            mb, fb = mesh.Mesh.BoundBox, model.Shape.BoundBox
            self.assertLess(abs(mb.XMin - fb.XMin) + abs(mb.ZMax - fb.ZMax), 1e-6)
            rng = random.Random(5)
            for t in rng.sample(range(len(facets)), 100):
                a, b, c = facets[t]
                centre = (points[a] + points[b] + points[c]) * (1.0 / 3.0)
                self.assertLess((model.Shape.Faces[t].CenterOfMass - centre).Length, 1e-9)
            for s, job in enumerate(jobs):
                expected = sorted({f"Face{t + 1}" for t, fs in enumerate(plan.face_setup) if fs == s})
                self.assertEqual(sorted(job.SetupFaces), expected)
                d = job.SetupDirection
                self.assertLess((job.Model.Group[0].Placement.multVec(d) - FreeCAD.Vector(0, 0, 1)).Length, 1e-9)
        finally:
            FreeCAD.closeDocument(doc.Name)


class FaceMismatchTest(unittest.TestCase):
    """The check that a server's per-face results (from STEP bytes) name FreeCAD's faces."""

    def setUp(self):
        self.shape = Part.read(STEP_PART)
        tess = tessellation.tessellate(self.shape)
        self.faces = face_results.from_triangles(tess, [0] * tess.triangle_count, 1)

    def test_faces_of_our_own_tessellation_match(self):
        self.assertEqual(face_results.mismatch(self.faces, self.shape), "")

    def test_renumbered_faces_are_caught(self):
        # Face3 (1800 mm^2) and Face4 (1760 mm^2) are within 5 % of each other: swap a pair that is not.
        faces = list(self.faces)
        faces[0].name, faces[18].name = faces[18].name, faces[0].name
        faces[0], faces[18] = faces[18], faces[0]
        self.assertIn("has area", face_results.mismatch(faces, self.shape))

    def test_missing_faces_are_caught(self):
        self.assertIn("for a part of 19 faces", face_results.mismatch(self.faces[:-1], self.shape))
        self.assertIn("no per-face results", face_results.mismatch(None, self.shape))


class TessellationTest(unittest.TestCase):
    def test_every_triangle_lies_on_the_face_it_is_named_after(self):
        shape = Part.read(STEP_PART)
        tess = tessellation.tessellate(shape)
        self.assertEqual(tess.face_count, len(shape.Faces))
        self.assertEqual(set(tess.triangle_face), set(range(len(shape.Faces))))
        c, idx = tess.coordinates, tess.indices
        rng = random.Random(7)
        deflection = tessellation.default_deflection(shape)
        for t in rng.sample(range(tess.triangle_count), 150):
            p = FreeCAD.Vector(0, 0, 0)
            for k in range(3):
                v = idx[3 * t + k]
                p += FreeCAD.Vector(c[3 * v], c[3 * v + 1], c[3 * v + 2])
            p = p * (1.0 / 3.0)
            vertex = Part.Vertex(p)
            distances = [vertex.distToShape(face)[0] for face in shape.Faces]
            own = distances[tess.triangle_face[t]]
            self.assertLessEqual(own, 2 * deflection, f"triangle {t}")
            # No other face is clearly closer than the face the triangle is attributed to.
            self.assertLessEqual(own, min(distances) + 2 * deflection)

    def test_shared_points_are_merged(self):
        tess = tessellation.tessellate(Part.makeBox(1, 2, 3))
        self.assertEqual(len(tess.coordinates), 8 * 3)
        self.assertEqual(tess.triangle_count, 12)


class PlacementTest(unittest.TestCase):
    class FakeSetup:
        def __init__(self, rotation):
            self.rotation = rotation

    def test_rotation_matrix_rows_become_the_placement(self):
        rng = random.Random(3)
        for _ in range(200):
            axis = FreeCAD.Vector(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1))
            if axis.Length < 1e-3:
                continue
            r = FreeCAD.Rotation(unit(axis), rng.uniform(-180, 180))
            m = r.toMatrix()
            rows = [m.A11, m.A12, m.A13, m.A21, m.A22, m.A23, m.A31, m.A32, m.A33]
            got = placement.rotation_of(self.FakeSetup(rows))
            for v in (FreeCAD.Vector(1, 0, 0), FreeCAD.Vector(0, 1, 0), FreeCAD.Vector(0.3, -0.2, 0.9)):
                self.assertLess((got.multVec(v) - r.multVec(v)).Length, 1e-12)

    def test_bad_rotation_is_rejected(self):
        with self.assertRaises(ValueError):
            placement.rotation_of(self.FakeSetup([1, 0, 0]))

    def test_axis_names(self):
        self.assertEqual(placement.axis_name(FreeCAD.Vector(0, 0, -1)), "-Z")
        self.assertEqual(placement.axis_name(FreeCAD.Vector(1, 0, 0)), "+X")
        self.assertEqual(placement.axis_name(FreeCAD.Vector(0.6, 0.8, 0)), "(0.600, 0.800, 0.000)")


class FailureTest(unittest.TestCase):
    def setUp(self):
        self.doc, self.obj = new_doc_with_part("Failures")
        self.before = object_names(self.doc)

    def tearDown(self):
        FreeCAD.closeDocument(self.doc.Name)

    def assert_unchanged(self):
        self.assertEqual(object_names(self.doc), self.before)

    def test_server_down_is_a_clear_message_and_no_job(self):
        address = f"127.0.0.1:{free_port()}"
        with self.assertRaises(spf.PlanError) as ctx:
            spf.plan_jobs(self.doc, self.obj, server=address, tool_radius=TOOL_RADIUS, deadline_s=20)
        self.assertEqual(ctx.exception.kind, "unreachable")
        self.assertIn(f"cannot reach setup-planner-server at {address}", ctx.exception.message)
        self.assertIn("Mod/SetupPlanner/Server", ctx.exception.message)
        self.assert_unchanged()

    def test_deadline_is_reported(self):
        with self.assertRaises(spf.PlanError) as ctx:
            spf.plan_jobs(self.doc, self.obj, server=SERVER, tool_radius=TOOL_RADIUS, deadline_s=1e-4)
        self.assertEqual(ctx.exception.kind, "deadline")
        self.assertIn("deadline of 0.0001 s", ctx.exception.message)
        self.assert_unchanged()

    def test_input_the_server_rejects_names_the_field(self):
        with self.assertRaises(spf.PlanError) as ctx:
            spf.plan_jobs(self.doc, self.obj, server=SERVER, tool_radius=TOOL_RADIUS, plan_options={"clusters": -4})
        self.assertEqual(ctx.exception.kind, "invalid_input")
        self.assertIn("the server rejected the part: clusters: -4", ctx.exception.message)
        self.assert_unchanged()

    def test_bad_arguments_never_reach_the_server(self):
        for kwargs in ({"tool_radius": -1.0}, {"tool_radius": float("nan")}, {"tool_radius": 1.0, "setups": -2},
                       {"tool_radius": 1.0, "upload": "iges"}, {"tool_radius": None}):
            with self.assertRaises(spf.PlanError) as ctx:
                spf.plan_jobs(self.doc, self.obj, server=SERVER, **kwargs)
            self.assertEqual(ctx.exception.kind, "client", kwargs)
        self.assert_unchanged()

    def test_object_without_shape_is_rejected(self):
        empty = self.doc.addObject("App::FeaturePython", "NoShape")
        self.before = object_names(self.doc)
        with self.assertRaises(spf.PlanError) as ctx:
            spf.plan_jobs(self.doc, empty, server=SERVER, tool_radius=1.0)
        self.assertIn("is neither a Part shape with faces nor a mesh", ctx.exception.message)
        self.assert_unchanged()

    def test_failure_while_making_jobs_leaves_no_half_made_document(self):
        real = jobs_mod.set_setup
        calls = []

        def failing(job, index, *args):
            calls.append(index)
            if index == 1:
                raise RuntimeError("injected failure in the second Job")
            return real(job, index, *args)

        jobs_mod.set_setup = failing
        try:
            with self.assertRaises(RuntimeError):
                spf.plan_jobs(self.doc, self.obj, server=SERVER, tool_radius=TOOL_RADIUS, setups=2)
        finally:
            jobs_mod.set_setup = real
        self.assertEqual(calls, [0, 1])
        self.assert_unchanged()


class SecureServerTest(unittest.TestCase):
    """The preferences' CA file and token file against a server with TLS and tokens (certificates
    made by openssl at test time)."""

    TOKEN = "freecad-office-token-51"

    @classmethod
    def setUpClass(cls):
        cls.folder = tempfile.TemporaryDirectory(prefix="sp-freecad-tls-")
        d = cls.folder.name
        cls.ca = make_ca(d, "ca")
        server_cert = issue(d, cls.ca, "server", True)
        tokens = os.path.join(d, "tokens")
        with open(tokens, "w") as f:
            f.write(f"freecad-office {hashlib.sha256(cls.TOKEN.encode()).hexdigest()} plan\n")
        cls.token_file = os.path.join(d, "token")
        with open(cls.token_file, "w") as f:
            f.write(cls.TOKEN + "\n")
        cls.server = LoopbackServer(os.environ["SP_SERVER"], "--workers", "2", "--tls-cert", server_cert[0],
                                    "--tls-key", server_cert[1], "--auth-tokens", tokens)

    @classmethod
    def tearDownClass(cls):
        cls.server.stop()
        cls.folder.cleanup()

    def setUp(self):
        self.doc, self.obj = new_doc_with_part("Secure")

    def tearDown(self):
        preferences.set_security()
        FreeCAD.closeDocument(self.doc.Name)

    def plan(self):
        return spf.plan_jobs(self.doc, self.obj, server=self.server.address, tool_radius=TOOL_RADIUS, setups=2,
                             deadline_s=120)

    def test_ca_and_token_from_the_preferences_plan(self):
        preferences.set_security(ca_file=self.ca[0], token_file=self.token_file)
        self.assertEqual(preferences.security().token_file, self.token_file)
        self.assertEqual(len(self.plan()), 2)

    def test_without_a_token_the_message_says_where_to_set_it(self):
        preferences.set_security(ca_file=self.ca[0])
        with self.assertRaises(spf.PlanError) as ctx:
            self.plan()
        self.assertEqual(ctx.exception.kind, "auth")
        self.assertIn("Edit > Preferences > Setup Planner", ctx.exception.message)

    def test_plaintext_against_tls_is_unreachable_and_names_the_ca_file(self):
        preferences.set_security(token_file=self.token_file)
        with self.assertRaises(spf.PlanError) as ctx:
            self.plan()
        self.assertEqual(ctx.exception.kind, "unreachable")
        self.assertIn("CA file", ctx.exception.message)

    def test_a_missing_ca_file_is_a_client_error(self):
        preferences.set_security(ca_file=os.path.join(self.folder.name, "missing.crt"))
        with self.assertRaises(spf.PlanError) as ctx:
            self.plan()
        self.assertEqual(ctx.exception.kind, "client")
        self.assertIn("missing.crt", ctx.exception.message)


def main():
    global SERVER
    server = LoopbackServer(os.environ["SP_SERVER"], "--workers", "2")
    SERVER = server.address
    try:
        suite = unittest.defaultTestLoader.loadTestsFromModule(sys.modules[__name__])
        result = unittest.TextTestRunner(stream=sys.stdout, verbosity=2).run(suite)
        ok = result.wasSuccessful() and result.testsRun > 0
    except Exception:
        traceback.print_exc()
        ok = False
    finally:
        server.stop()
    sys.stdout.flush()
    sys.stderr.flush()
    # FreeCAD's interpreter ignores sys.exit's code: leave with the verdict directly.
    os._exit(0 if ok else 1)


main()
