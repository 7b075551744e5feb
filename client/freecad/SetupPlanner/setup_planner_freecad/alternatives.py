"""The alternative plans a user can switch the Jobs to.

Alternative 0 is always the plan the Jobs were made from. Further ones come from
SetupPlan.alternatives when the server's API has them (PlanOptions.alternatives = N; the served
list starts with the plan itself, which is not repeated here); otherwise the only other answer the
API returns is the MHP solution before local refinement (SetupPlan.unrefined_directions), offered
when it differs from the refined one. Per-face lists are known only for the plan itself: the
others keep the face lists empty and say so.
"""

import math

import FreeCAD

from .placement import axis_name, rotation_of

# Directions closer than this (radians) count as the same setup.
_SAME_DIRECTION_RAD = 1e-6


class Alternative:
    """label: one line; directions: unit tool axes (FreeCAD.Vector); rotations: FreeCAD.Rotation
    per setup turning its direction to +Z; axis_labels: per setup, e.g. "-Z 4.4°";
    coverage in [0, 1] or None; served_quality or None; cad_faces: list of face_results.CadFace
    or None when this alternative has no per-face result."""

    def __init__(self, label, directions, rotations, coverage, served_quality, cad_faces, axis_labels=None):
        self.label = label
        self.directions = directions
        self.rotations = rotations
        self.coverage = coverage
        self.served_quality = served_quality
        self.cad_faces = cad_faces
        self.axis_labels = axis_labels or [axis_name(d) for d in directions]


def _vec(v):
    return FreeCAD.Vector(v.x, v.y, v.z)


def to_plus_z(direction):
    """The shortest rotation taking `direction` (FreeCAD.Vector, unit) to +Z."""
    return FreeCAD.Rotation(direction, FreeCAD.Vector(0, 0, 1))


def _axis_label(direction, nearest_axis, axis_angle_rad):
    """"+Z" on an axis, "-Z 4.4°" near one (the server's nearest_axis / axis_angle when given)."""
    if not nearest_axis:
        return axis_name(direction)
    if axis_angle_rad < 1e-9:
        return nearest_axis
    return f"{nearest_axis} {math.degrees(axis_angle_rad):.1f}°"


def _same_directions(a, b):
    return len(a) == len(b) and all(u.getAngle(v) <= _SAME_DIRECTION_RAD for u, v in zip(a, b))


def of_plan(plan, cad_faces):
    """Alternatives of one SetupPlan; the first is the plan itself."""
    directions = [_vec(s.direction) for s in plan.setups]
    labels = [
        _axis_label(d, getattr(s, "nearest_axis", ""), getattr(s, "axis_angle", 0.0))
        for d, s in zip(directions, plan.setups)
    ]
    first = Alternative(
        "the plan",
        directions,
        [rotation_of(s) for s in plan.setups],
        plan.coverage,
        plan.served_quality,
        cad_faces,
        labels,
    )
    result = [first]
    served = list(getattr(plan, "alternatives", []))
    if served:
        for rank, alt in enumerate(served):
            candidate = _of_served_alternative(rank + 1, alt)
            if not any(_same_directions(candidate.directions, r.directions) for r in result):
                result.append(candidate)
        return result
    unrefined = [_vec(d) for d in plan.unrefined_directions]
    if len(unrefined) == len(directions) and not _same_directions(unrefined, directions):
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


def _of_served_alternative(rank, alt):
    """One SetupPlan.alternatives entry (PlanAlternative: directions, nearest_axes, axis_angles,
    coverage, served_quality)."""
    directions = [_vec(d) for d in alt.directions]
    axes = list(getattr(alt, "nearest_axes", []))
    angles = list(getattr(alt, "axis_angles", []))
    labels = [
        _axis_label(d, axes[i] if i < len(axes) else "", angles[i] if i < len(angles) else 0.0)
        for i, d in enumerate(directions)
    ]
    return Alternative(
        f"ranked {rank} by the server",
        directions,
        [to_plus_z(d) for d in directions],
        getattr(alt, "coverage", None),
        getattr(alt, "served_quality", None),
        None,
        labels,
    )


def describe(alt, axes=True):
    """One line: label, setups (with their axes unless axes=False), coverage, Q."""
    setups = f"{len(alt.directions)} setups" + (f" ({', '.join(alt.axis_labels)})" if axes else "")
    parts = [alt.label, setups]
    if alt.coverage is not None:
        parts.append(f"coverage {100.0 * alt.coverage:.1f} %")
    if alt.served_quality is not None:
        parts.append(f"Q {alt.served_quality:.6g}")
    return ", ".join(parts)
