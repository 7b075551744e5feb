"""setup-planner for FreeCAD CAM: plan the setups of a part on a setup-planner-server and turn
the plan into one CAM Job per setup.

    import setup_planner_freecad as spf
    jobs = spf.plan_jobs(doc, obj, server="127.0.0.1:50051", tool_radius=3.0, setups=2)
    for job in jobs:
        print(job.Label, job.SetupDirection, job.SetupFaces)
    jobs.switch(1)  # move the Jobs to the next alternative, when the plan has one

The workbench command (InitGui.py) and the macro (PlanSetups.FCMacro) call plan_jobs too.
"""

import math

import FreeCAD

from . import alternatives as alternatives_mod
from . import api_stubs, face_results, jobs as jobs_mod, mesh_model, plan_request, planner_call, preferences, report_view
from .planner_call import PlanError

__all__ = ["plan_jobs", "PlanError", "PlannedJobs"]


class PlannedJobs(list):
    """The Jobs plan_jobs made (a list, one Job per setup, in setup order), plus what they came from.

    response: the server's PlanResponse; cad_faces: per FreeCAD face results (face_results.CadFace);
    alternatives: alternatives.Alternative list, [0] = the plan; current: index of the alternative
    the Jobs follow now.
    """

    def __init__(self, jobs, response, cad_faces, alternatives, allowance):
        super().__init__(jobs)
        self.response = response
        self.cad_faces = cad_faces
        self.alternatives = alternatives
        self.current = 0
        self._allowance = allowance

    def switch(self, index):
        """Turns the Jobs to alternative `index` (same number of setups), restocks and updates
        their face lists (empty when that alternative has no per-face results)."""
        if not 0 <= index < len(self.alternatives):
            raise IndexError(f"alternative {index}: the plan has {len(self.alternatives)}")
        alt = self.alternatives[index]
        if len(alt.directions) != len(self):
            raise ValueError(f"alternative {index} has {len(alt.directions)} setups, the Jobs {len(self)}")
        for i, job in enumerate(self):
            jobs_mod.set_setup(job, i, alt, self._allowance)
        self[0].Document.recompute()
        self.current = index
        report_view.report(self)


def _tool_radius(tool):
    """A number (mm), a ToolController (its tool's Diameter / 2) or a ToolBit."""
    if tool is None:
        raise PlanError("client", "setup-planner: tool_radius: give a radius (mm) or a tool controller")
    if hasattr(tool, "Tool"):
        tool = tool.Tool
    if hasattr(tool, "Diameter"):
        d = tool.Diameter
        radius = float(getattr(d, "Value", d)) / 2.0
    else:
        try:
            radius = float(tool)
        except (TypeError, ValueError):
            raise PlanError("client", f"setup-planner: tool_radius: {tool!r} is not a number or a tool") from None
    if not math.isfinite(radius) or radius < 0:
        raise PlanError("client", f"setup-planner: tool_radius: {radius} must be finite and >= 0")
    return radius


def _shape_of(obj):
    shape = getattr(obj, "Shape", None)
    if shape is None or shape.isNull() or not shape.Faces:
        raise PlanError(
            "client", f"setup-planner: {getattr(obj, 'Label', obj)!r} is neither a Part shape with faces nor a mesh"
        )
    return shape


def plan_jobs(
    doc,
    obj,
    server=None,
    tool_radius=None,
    setups=0,
    deadline_s=None,
    upload="auto",
    deflection=None,
    stock_allowance=1.0,
    plan_options=None,
    alternatives=3,
):
    """Plans the setups of `obj` (a Part object of `doc`, or a mesh object: see below) and makes
    one CAM Job per setup.

    server: "HOST:PORT" of a setup-planner-server; None = the add-on's preference. TLS and the
    token always come from the preferences (preferences.security()).
    tool_radius: ball-end radius in mm, or a ToolController / ToolBit (radius = Diameter / 2).
    setups: number of setups K >= 1; 0 = the server's default (2); "auto" = the fewest setups
    that reach everything reachable (needs a server API with PlanOptions.auto_setups).
    deadline_s: seconds the server may take; None = the preference (default 300).
    upload: 'auto' (STEP bytes when the server's API reads STEP, else a tessellation), 'step'
    or 'mesh'. deflection: tessellation tolerance in mm (None: 1/1000 of the bounding-box
    diagonal). stock_allowance: mm added on every side of the rotated model's bounding box.
    plan_options: further PlanOptions fields by name, e.g. {"refine": False}.
    alternatives: how many ranked alternative plans to ask for, when the server's API has
    PlanOptions.alternatives (else the MHP answer before refinement is the only alternative).

    A mesh object (Mesh::Feature) is planned triangle by triangle; its Jobs use a new Part object
    "<name>_faces" with one face per non-degenerate triangle, so FaceN names triangles.

    Returns a PlannedJobs (a list of the Jobs, setup order; .alternatives, .switch(k)).
    Raises PlanError (also printed to the report view) when no plan could be made; the document
    is then unchanged.
    """
    try:
        return _plan_jobs(
            doc, obj, server, tool_radius, setups, deadline_s, upload, deflection, stock_allowance, plan_options,
            alternatives,
        )
    except PlanError as e:
        FreeCAD.Console.PrintError(e.message + "\n")
        raise


def _plan_options(pb2, setups, alternatives, plan_options):
    """PlanOptions fields by name from the arguments; PlanError when the API lacks one asked for."""
    options = dict(plan_options or {})
    if setups == "auto":
        if not api_stubs.has_field(pb2.PlanOptions, "auto_setups"):
            raise PlanError("client", "setup-planner: setups='auto': this server API has no automatic setup count")
        options["auto_setups"] = True
        setups = 0
    elif not isinstance(setups, int) or isinstance(setups, bool) or setups < 0:
        raise PlanError(
            "client", f"setup-planner: setups: {setups!r} must be an integer >= 1, 0 = default, or 'auto'"
        )
    if not isinstance(alternatives, int) or alternatives < 0:
        raise PlanError("client", f"setup-planner: alternatives: {alternatives!r} must be an integer >= 0")
    if alternatives > 0 and api_stubs.has_field(pb2.PlanOptions, "alternatives"):
        options.setdefault("alternatives", alternatives)
    return setups, options


def _plan_jobs(
    doc, obj, server, tool_radius, setups, deadline_s, upload, deflection, allowance, plan_options, alternatives
):
    server = server or preferences.server()
    deadline_s = deadline_s if deadline_s is not None else preferences.deadline_s()
    radius = _tool_radius(tool_radius)
    if upload not in ("auto", "step", "mesh"):
        raise PlanError("client", f"setup-planner: upload: {upload!r} is not 'auto', 'step' or 'mesh'")
    mesh = mesh_model.is_mesh(obj)
    shape = None if mesh else _shape_of(obj)
    try:
        pb2, pb2_grpc = api_stubs.load()
    except api_stubs.StubsMissing as e:
        raise PlanError("client", str(e)) from None
    setups, options = _plan_options(pb2, setups, alternatives, plan_options)
    make_model = None
    if mesh:
        # A mesh's own triangles are planned; the Jobs get a Part object of one face each.
        try:
            tess, faces_shape = mesh_model.tessellation_of(obj)
            request = plan_request.build_arrays(pb2, tess, radius, setups, options)
        except ValueError as e:
            raise PlanError("client", f"setup-planner: {obj.Label}: {e}") from None
        make_model = lambda d: mesh_model.add_model(d, obj, faces_shape)  # noqa: E731
        response, cad_faces = _call(pb2, pb2_grpc, server, obj, request, tess, None, radius, deadline_s)
    else:
        try:
            request, tess = plan_request.build(pb2, shape, obj.Label, radius, setups, upload, deflection, options)
        except ValueError as e:
            raise PlanError("client", f"setup-planner: {obj.Label}: {e}") from None
        try:
            response, cad_faces = _call(pb2, pb2_grpc, server, obj, request, tess, shape, radius, deadline_s)
        except _FacesMismatch as e:
            if upload == "step":
                raise PlanError("server", f"setup-planner: {e}") from None
            # The server's reading of our STEP bytes does not name faces as FreeCAD does: plan our
            # own tessellation instead, whose triangle -> face map is ours.
            FreeCAD.Console.PrintWarning(f"setup-planner: {e}; planning a tessellation instead\n")
            request, tess = plan_request.build(pb2, shape, obj.Label, radius, setups, "mesh", deflection, options)
            response, cad_faces = _call(pb2, pb2_grpc, server, obj, request, tess, shape, radius, deadline_s)
    try:
        alts = alternatives_mod.of_plan(response.plan, cad_faces)
    except ValueError as e:
        raise PlanError("server", f"setup-planner: the server's plan does not fit the part: {e}") from None

    made = jobs_mod.create(doc, obj, alts[0], allowance, make_model)
    result = PlannedJobs(made, response, cad_faces, alts, allowance)
    report_view.report(result)
    return result


class _FacesMismatch(Exception):
    pass


def _call(pb2, pb2_grpc, server, obj, request, tess, shape, radius, deadline_s):
    """One Plan call; returns (PlanResponse, CadFaces). tess: the tessellation sent, or None for
    STEP bytes (then the server's cad_faces, checked against `shape`: _FacesMismatch if they do
    not describe its faces)."""
    FreeCAD.Console.PrintMessage(
        f"setup-planner: planning {obj.Label} on {server} ("
        + (
            f"{tess.triangle_count} triangles of {tess.face_count} faces"
            if tess
            else f"STEP, {len(request.mesh.file.data) / 1024:.0f} KiB"
        )
        + f", tool radius {radius:g} mm)\n"
    )
    response = planner_call.plan(
        pb2, pb2_grpc, server, request, deadline_s, report_view.progress_printer(), preferences.security()
    )
    plan = response.plan
    if not plan.setups:
        raise PlanError("server", "setup-planner: the server returned a plan without setups")
    try:
        if tess is None:
            cad_faces = face_results.from_plan(plan, len(plan.setups))
            problem = face_results.mismatch(cad_faces, shape)
            if problem:
                raise _FacesMismatch(f"the server's faces of the STEP bytes do not match the part: {problem}")
        else:
            cad_faces = face_results.from_triangles(tess, list(plan.face_setup), len(plan.setups))
    except ValueError as e:
        raise PlanError("server", f"setup-planner: the server's plan does not fit the part: {e}") from None
    return response, cad_faces
