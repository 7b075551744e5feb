"""The alternative plans a user can switch the Jobs to.

Alternative 0 is always the plan the Jobs were made from. Further ones come from
SetupPlan.alternatives when the server's API has them; otherwise the only other answer the API
returns is the MHP solution before local refinement (SetupPlan.unrefined_directions), offered when
it differs from the refined one. Per-face lists are known only for alternatives that carry their
own per-face results; the others keep the face lists empty and say so.
"""

import FreeCAD

from .placement import rotation_of

# Directions closer than this (radians) count as the same setup.
_SAME_DIRECTION_RAD = 1e-6


class Alternative:
    """label: one line; directions: unit tool axes (FreeCAD.Vector); rotations: FreeCAD.Rotation
    per setup turning its direction to +Z; coverage in [0, 1] or None; served_quality or None;
    cad_faces: list of face_results.CadFace or None when this alternative has no per-face result."""

    def __init__(self, label, directions, rotations, coverage, served_quality, cad_faces):
        self.label = label
        self.directions = directions
        self.rotations = rotations
        self.coverage = coverage
        self.served_quality = served_quality
        self.cad_faces = cad_faces


def _vec(v):
    return FreeCAD.Vector(v.x, v.y, v.z)


def to_plus_z(direction):
    """The shortest rotation taking `direction` (FreeCAD.Vector, unit) to +Z."""
    return FreeCAD.Rotation(direction, FreeCAD.Vector(0, 0, 1))


def of_plan(plan, cad_faces):
    """Alternatives of one SetupPlan; the first is the plan itself."""
    first = Alternative(
        "plan",
        [_vec(s.direction) for s in plan.setups],
        [rotation_of(s) for s in plan.setups],
        plan.coverage,
        plan.served_quality,
        cad_faces,
    )
    result = [first]
    served = getattr(plan, "alternatives", None)
    if served is not None and len(served) > 0:
        for i, alt in enumerate(served):
            result.append(_of_served_alternative(i, alt))
        return result
    unrefined = [_vec(d) for d in plan.unrefined_directions]
    if len(unrefined) == len(first.directions) and any(
        u.getAngle(d) > _SAME_DIRECTION_RAD for u, d in zip(unrefined, first.directions)
    ):
        result.append(
            Alternative(
                "before local refinement (MHP answer)",
                unrefined,
                [to_plus_z(u) for u in unrefined],
                plan.unrefined_coverage,
                plan.unrefined_served_quality,
                None,
            )
        )
    return result


def _of_served_alternative(i, alt):
    """One entry of SetupPlan.alternatives: setups with direction (and rotation when present)."""
    setups = list(getattr(alt, "setups", []))
    if setups:
        directions = [_vec(s.direction) for s in setups]
        rotations = [rotation_of(s) if len(s.rotation) == 9 else to_plus_z(_vec(s.direction)) for s in setups]
    else:
        directions = [_vec(d) for d in alt.directions]
        rotations = [to_plus_z(d) for d in directions]
    coverage = getattr(alt, "coverage", None)
    quality = getattr(alt, "served_quality", None)
    return Alternative(f"alternative {i + 1}", directions, rotations, coverage, quality, None)


def describe(alt):
    parts = [alt.label, f"{len(alt.directions)} setups"]
    if alt.coverage is not None:
        parts.append(f"coverage {100.0 * alt.coverage:.1f} %")
    if alt.served_quality is not None:
        parts.append(f"Q {alt.served_quality:.6g}")
    return ", ".join(parts)
