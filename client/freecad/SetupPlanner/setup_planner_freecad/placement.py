"""The plan's rotation of a setup as a FreeCAD Placement.

SetupPlan.setups[i].rotation is the row-major 3 x 3 matrix R with R * direction = +Z (the setup's
tool axis, part -> spindle, turned to the machine's +Z). Giving a Job's model clone the Placement
with rotation R (about the document origin, no translation) puts the part the way it is fixed on
the machine for that setup.
"""

import FreeCAD


def rotation_of(setup):
    """FreeCAD.Rotation of one setupplanner.v1.Setup; ValueError when rotation is not 9 values."""
    r = list(setup.rotation)
    if len(r) != 9:
        raise ValueError(f"setup rotation has {len(r)} values, expected 9")
    m = FreeCAD.Matrix(r[0], r[1], r[2], 0.0, r[3], r[4], r[5], 0.0, r[6], r[7], r[8], 0.0, 0.0, 0.0, 0.0, 1.0)
    return FreeCAD.Rotation(m)


def placement_of(setup):
    return FreeCAD.Placement(FreeCAD.Vector(0, 0, 0), rotation_of(setup))


def axis_name(direction, tol=1e-9):
    """'+X', '-Z', ... for a coordinate axis, else the rounded components."""
    d = (direction.x, direction.y, direction.z)
    for i, axis in enumerate("XYZ"):
        others = [abs(d[j]) for j in range(3) if j != i]
        if max(others) <= tol and abs(abs(d[i]) - 1.0) <= tol:
            return ("+" if d[i] > 0 else "-") + axis
    return "({:.3f}, {:.3f}, {:.3f})".format(*d)
