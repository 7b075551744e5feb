"""A FreeCAD mesh object (Mesh::Feature) as the part: its triangles are planned as they are, and
the CAM Jobs get a Part object made of one planar face per triangle, in triangle order, so
"FaceN" names the N-th non-degenerate triangle (FreeCAD 0.20's CAM Job cannot take a mesh).

Part.Shape.makeShapeFromMesh is not used: it does not keep the facets' order.
"""

import FreeCAD
import Part

from .tessellation import Tessellation


def is_mesh(obj):
    return getattr(obj, "TypeId", "").startswith("Mesh::") and hasattr(obj, "Mesh")


def tessellation_of(obj):
    """Tessellation of the mesh's triangles (placement applied) and the Part shape of its faces.

    Returns (Tessellation, Part.Compound): triangle t is face triangle_face[t] of the compound, or
    -1 for a degenerate triangle (no face can be made of it; the server marks it invalid too).
    Raises ValueError for an empty mesh.
    """
    points, facets = obj.Mesh.Topology
    if not facets:
        raise ValueError(f"{obj.Label}: the mesh has no triangles")
    coordinates = []
    for p in points:
        coordinates.extend((p.x, p.y, p.z))
    indices = []
    triangle_face = []
    faces = []
    for a, b, c in facets:
        indices.extend((a, b, c))
        pa, pb, pc = points[a], points[b], points[c]
        if (pb - pa).cross(pc - pa).Length <= 0.0:
            triangle_face.append(-1)
            continue
        try:
            faces.append(Part.Face(Part.makePolygon([pa, pb, pc, pa])))
            triangle_face.append(len(faces) - 1)
        except Part.OCCError:
            triangle_face.append(-1)
    if not faces:
        raise ValueError(f"{obj.Label}: every triangle of the mesh is degenerate")
    return Tessellation(coordinates, indices, triangle_face, len(faces)), Part.Compound(faces)


def add_model(doc, obj, shape):
    """The Part object the Jobs of a mesh use (removed again if the Jobs cannot be made)."""
    model = doc.addObject("Part::Feature", f"{obj.Name}_faces")
    model.Label = f"{obj.Label} (faces)"
    model.Shape = shape
    if FreeCAD.GuiUp and model.ViewObject is not None:
        model.ViewObject.Visibility = False
    return model
