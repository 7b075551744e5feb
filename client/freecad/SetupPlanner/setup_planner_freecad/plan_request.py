"""The PlanRequest for one Part shape: STEP bytes when the server's API reads STEP, else the
shape's tessellation as packed arrays (see tessellation.py)."""

import os
import tempfile

from . import api_stubs
from .tessellation import tessellate


def step_supported(pb2):
    """Whether this API has MESH_FORMAT_STEP (the server reads the B-rep and names faces itself)."""
    return api_stubs.has_enum_value(pb2.MeshFormat, "MESH_FORMAT_STEP")


def step_bytes(shape):
    """The shape written as a STEP file (FreeCAD's exporter), as bytes."""
    fd, path = tempfile.mkstemp(suffix=".step", prefix="setup-planner-")
    os.close(fd)
    try:
        shape.exportStep(path)
        with open(path, "rb") as f:
            return f.read()
    finally:
        os.unlink(path)


def _base_request(pb2, tool_radius, setups, options):
    request = pb2.PlanRequest()
    request.tool.radius = tool_radius
    request.options.setups = setups
    for name, value in (options or {}).items():
        if not api_stubs.has_field(pb2.PlanOptions, name):
            raise ValueError(f"PlanOptions.{name}: this server API has no such option")
        setattr(request.options, name, value)
    return request


def build_arrays(pb2, tess, tool_radius, setups, options=None):
    """A PlanRequest carrying `tess` (a Tessellation) as packed arrays."""
    request = _base_request(pb2, tool_radius, setups, options)
    request.mesh.arrays.coordinates.extend(tess.coordinates)
    request.mesh.arrays.indices.extend(tess.indices)
    return request


def build(pb2, shape, label, tool_radius, setups, upload, deflection, options=None):
    """Returns (PlanRequest, Tessellation or None).

    upload: 'step', 'mesh' or 'auto' (STEP when the API has it). tool_radius: ball radius in
    shape units (mm in FreeCAD). setups: K >= 1, or 0 for the server's default.
    options: extra PlanOptions fields by name (e.g. {"alternatives": 3} when the API has them).
    """
    request = _base_request(pb2, tool_radius, setups, options)
    use_step = upload == "step" or (upload == "auto" and step_supported(pb2))
    if use_step:
        if not step_supported(pb2):
            raise ValueError("upload='step': this server API has no MESH_FORMAT_STEP")
        request.mesh.file.format = pb2.MeshFormat.Value("MESH_FORMAT_STEP")
        request.mesh.file.data = step_bytes(shape)
        request.mesh.file.name = label + ".step"
        if deflection is not None and api_stubs.has_field(pb2.LoadOptions, "step_deflection"):
            request.load.step_deflection = deflection
        return request, None
    tess = tessellate(shape, deflection)
    return build_arrays(pb2, tess, tool_radius, setups, options), tess
