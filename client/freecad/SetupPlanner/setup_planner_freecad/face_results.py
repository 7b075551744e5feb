"""Plan results per FreeCAD face ("Face1", "Face2", ...) and the face lists of each setup.

The server plans triangles; a CAM operation takes B-rep faces. When the server read the B-rep
itself (STEP upload) its SetupPlan carries the per-CAD-face results; otherwise they are computed
here from the per-triangle assignment (SetupPlan.face_setup) and the tessellation's triangle ->
face map, by the same rule: a face's area is split among the setups that machine its triangles.
"""


class CadFace:
    """One B-rep face.

    name: FreeCAD sub-element name "FaceN" (N = 1-based index into shape.Faces);
    area: summed triangle area (shape units^2); triangles: its triangle count;
    area_per_setup: one area per setup (shape units^2) machined by that setup;
    unreached_area: area of its triangles no setup reaches (face_setup -1);
    setup: the setup machining the largest part of it, -1 when no setup machines any of it.
    """

    def __init__(self, name, area, triangles, area_per_setup, unreached_area):
        self.name = name
        self.area = area
        self.triangles = triangles
        self.area_per_setup = list(area_per_setup)
        self.unreached_area = unreached_area
        best = max(range(len(self.area_per_setup)), key=lambda s: self.area_per_setup[s], default=-1)
        self.setup = best if best >= 0 and self.area_per_setup[best] > 0 else -1

    def setups(self):
        """Indices of the setups that machine some of this face, ascending."""
        return [s for s, a in enumerate(self.area_per_setup) if a > 0]

    def __repr__(self):
        return f"CadFace({self.name}, setup={self.setup}, area={self.area:.6g})"


def _triangle_area(coordinates, a, b, c):
    ax, ay, az = coordinates[3 * a : 3 * a + 3]
    bx, by, bz = coordinates[3 * b : 3 * b + 3]
    cx, cy, cz = coordinates[3 * c : 3 * c + 3]
    ux, uy, uz = bx - ax, by - ay, bz - az
    vx, vy, vz = cx - ax, cy - ay, cz - az
    nx, ny, nz = uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx
    return 0.5 * (nx * nx + ny * ny + nz * nz) ** 0.5


def from_triangles(tessellation, face_setup, setup_count):
    """CadFaces of a tessellated shape from the per-triangle setup indices.

    face_setup: #F setup indices (-1 unassigned, -2 invalid triangle), in tessellation order.
    Raises ValueError when the plan does not have one entry per triangle.
    """
    if len(face_setup) != tessellation.triangle_count:
        raise ValueError(
            f"the plan has {len(face_setup)} per-face entries for {tessellation.triangle_count} triangles"
        )
    n = tessellation.face_count
    area = [0.0] * n
    triangles = [0] * n
    per_setup = [[0.0] * setup_count for _ in range(n)]
    unreached = [0.0] * n
    idx = tessellation.indices
    for t, face in enumerate(tessellation.triangle_face):
        if face < 0:  # a mesh's degenerate triangle: part of no face
            continue
        a = _triangle_area(tessellation.coordinates, idx[3 * t], idx[3 * t + 1], idx[3 * t + 2])
        area[face] += a
        triangles[face] += 1
        s = face_setup[t]
        if 0 <= s < setup_count:
            per_setup[face][s] += a
        elif s == -1:
            unreached[face] += a
        elif s != -2:
            raise ValueError(f"triangle {t} has setup index {s} outside [-2, {setup_count})")
    return [CadFace(f"Face{i + 1}", area[i], triangles[i], per_setup[i], unreached[i]) for i in range(n)]


def from_plan(plan, setup_count):
    """CadFaces from SetupPlan.cad_faces (the server read the B-rep), or None without them."""
    cad_faces = getattr(plan, "cad_faces", None)
    if cad_faces is None or len(cad_faces) == 0:
        return None
    faces = []
    for f in cad_faces:
        per_setup = list(f.area_per_setup) + [0.0] * (setup_count - len(f.area_per_setup))
        unassigned = getattr(f, "unassigned_area", None)
        unreached = unassigned if unassigned is not None else max(f.area - sum(per_setup), 0.0)
        faces.append(CadFace(f.name, f.area, f.triangles, per_setup[:setup_count], unreached))
    return faces


def faces_of_setup(cad_faces, setup):
    """Names of the faces setup `setup` machines some of, in face order."""
    return [f.name for f in cad_faces if setup < len(f.area_per_setup) and f.area_per_setup[setup] > 0]


def unreached_faces(cad_faces):
    """Names of the faces no setup reaches at all (some area, none of it machined)."""
    return [f.name for f in cad_faces if f.setup == -1 and f.unreached_area > 0]


def unplanned_faces(cad_faces):
    """Names of the faces made only of degenerate or duplicate triangles (never planned)."""
    return [f.name for f in cad_faces if f.setup == -1 and f.unreached_area == 0]


def partly_reached_faces(cad_faces):
    """Names of the faces some setup machines but which keep an unreached part."""
    return [f.name for f in cad_faces if f.setup >= 0 and f.unreached_area > 0]


def mismatch(cad_faces, shape, rel_tol=0.05):
    """Why `cad_faces` (the server's, from STEP bytes) do not describe shape.Faces, or "".

    The names must be Face1..FaceN for the shape's N faces and each face's area (the server's
    triangles) within rel_tol of the B-rep face's area (plus 1e-9 of the whole), so a server
    that numbered the faces differently is caught.
    """
    if cad_faces is None:
        return "the plan has no per-face results"
    n = len(shape.Faces)
    names = [f.name for f in cad_faces]
    if names != [f"Face{i + 1}" for i in range(n)]:
        return f"{len(names)} faces named {', '.join(names[:3])}... for a part of {n} faces"
    total = shape.Area
    for f, face in zip(cad_faces, shape.Faces):
        if abs(f.area - face.Area) > rel_tol * face.Area + 1e-9 * total:
            return f"{f.name} has area {f.area:.6g} on the server, {face.Area:.6g} in FreeCAD"
    return ""
