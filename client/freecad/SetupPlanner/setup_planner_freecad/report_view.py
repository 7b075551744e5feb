"""What plan_jobs tells the user: the Jobs, their faces and the alternatives in FreeCAD's report
view, and the server's progress in its log."""

import FreeCAD

from . import alternatives as alternatives_mod


def progress_printer():
    """Prints each stage's start and end to the report view (FreeCAD's log shows the rest)."""
    last = {"stage": None}

    def progress(stage, fraction):
        if stage != last["stage"]:
            last["stage"] = stage
            FreeCAD.Console.PrintLog(f"setup-planner: {stage}\n")
        if FreeCAD.GuiUp:
            from PySide import QtGui

            QtGui.QApplication.processEvents()

    return progress


def report(result):
    """Prints the Jobs, their face lists and the alternatives to FreeCAD's report view."""
    out = FreeCAD.Console.PrintMessage
    plan = result.response.plan
    alt = result.alternatives[result.current]
    out(f"setup-planner: {alternatives_mod.describe(alt, axes=False)}\n")
    for job in result:
        faces = ", ".join(job.SetupFaces) if job.SetupFaces else "(no per-face result for this alternative)"
        out(f"  {job.Label}: Job {job.Name}, machines {faces}\n")
    if result:
        job = result[0]
        if job.UnreachedFaces:
            out(f"  no setup reaches: {', '.join(job.UnreachedFaces)}\n")
        if job.PartlyReachedFaces:
            out(f"  partly reached: {', '.join(job.PartlyReachedFaces)}\n")
    if getattr(plan, "selection_note", ""):
        out(f"  why these directions: {plan.selection_note}\n")
    if not plan.mhp_feasible and plan.mhp_note:
        out(f"  note: {plan.mhp_note}\n")
    for i, a in enumerate(result.alternatives):
        mark = "*" if i == result.current else " "
        out(f"  {mark} alternative {i}: {alternatives_mod.describe(a)}\n")
