"""A Part shape as the triangle mesh the server plans, with the FreeCAD face of every triangle.

Each B-rep face is tessellated on its own (Part.Face.tessellate) so triangle i is known to come
from face shape.Faces[triangle_face[i]], FreeCAD's "Face<triangle_face[i] + 1>". Points shared by
neighbouring faces come out bit-identical from OCCT's mesher (one discretisation per edge) and are
merged here, so a closed solid gives a closed mesh.
"""


class Tessellation:
    """Packed arrays for setupplanner.v1.MeshArrays plus the triangle -> face map.

    coordinates: #V * 3 floats; indices: #F * 3 vertex indices; triangle_face: #F zero-based
    indices into shape.Faces (-1: the triangle belongs to no face, see mesh_model.py);
    face_count: len(shape.Faces).
    """

    def __init__(self, coordinates, indices, triangle_face, face_count):
        self.coordinates = coordinates
        self.indices = indices
        self.triangle_face = triangle_face
        self.face_count = face_count

    @property
    def triangle_count(self):
        return len(self.triangle_face)


def default_deflection(shape):
    """Linear deflection: 1/1000 of the bounding-box diagonal (mesh units)."""
    return max(shape.BoundBox.DiagonalLength * 1e-3, 1e-9)


def tessellate(shape, deflection=None):
    """Triangulates every face of `shape` (a Part.Shape with at least one face).

    deflection: largest distance between a triangle and its face (shape units); None = default.
    Raises ValueError naming the face when a face gives no triangle.
    """
    if not shape.Faces:
        raise ValueError("the shape has no faces to plan")
    tol = deflection if deflection is not None else default_deflection(shape)
    # A copy without the displayed object's mesh (the GUI's view mesh is coarser), meshed anew
    # (mustRefine) as a whole first, so every face reuses one discretisation of each edge and the
    # result does not depend on what was shown before.
    shape = shape.copy()
    shape.tessellate(tol, True)
    point_index = {}
    coordinates = []
    indices = []
    triangle_face = []
    for face_index, face in enumerate(shape.Faces):
        points, triangles = face.tessellate(tol)
        if not triangles:
            raise ValueError(f"Face{face_index + 1}: the tessellation gave no triangle")
        local = []
        for p in points:
            key = (p.x, p.y, p.z)
            index = point_index.get(key)
            if index is None:
                index = len(point_index)
                point_index[key] = index
                coordinates.extend(key)
            local.append(index)
        for a, b, c in triangles:
            indices.extend((local[a], local[b], local[c]))
            triangle_face.append(face_index)
    return Tessellation(coordinates, indices, triangle_face, len(shape.Faces))
