"""CAM Jobs from a plan: one Job per setup, its model clone turned so the setup's tool axis is
+Z, its stock the rotated model's bounding box (plus an allowance), and the setup's face lists
stored on the Job.

Either every Job is made or none: on any failure the objects made so far are removed again, so a
document is never left half-made.
"""

import FreeCAD

from . import face_results
from .freecad_cam import PathJob, PathStock, attach_job_view

_GROUP = "SetupPlanner"


def job_label(index, axis_label):
    return f"Setup {index + 1} ({axis_label})"


def _add_properties(job):
    props = (
        ("App::PropertyInteger", "SetupIndex", "zero-based setup index in the plan"),
        ("App::PropertyVector", "SetupDirection", "tool axis of this setup in the part's frame (part -> spindle)"),
        ("App::PropertyStringList", "SetupFaces", "the part's faces this setup machines (some or all of)"),
        ("App::PropertyStringList", "UnreachedFaces", "faces no setup reaches"),
        ("App::PropertyStringList", "PartlyReachedFaces", "faces machined in part, with an unreached rest"),
        ("App::PropertyString", "SetupAlternative", "which of the plan's alternatives this Job follows"),
    )
    for kind, name, doc in props:
        if name not in job.PropertiesList:
            job.addProperty(kind, name, _GROUP, doc)


def _restock(job, allowance):
    """Replaces the Job's stock with one from the (rotated) model's bounding box."""
    doc = job.Document
    old = job.Stock
    job.Stock = None
    if old is not None:
        doc.removeObject(old.Name)
    a = FreeCAD.Vector(allowance, allowance, allowance)
    stock = PathStock.CreateFromBase(job, neg=a, pos=a)
    stock.Label = f"Stock-{job.Label}"
    job.Stock = stock
    if getattr(stock, "ViewObject", None) is not None:
        stock.ViewObject.Visibility = False


def set_setup(job, index, alternative, allowance):
    """Turns the Job's model clone to setup `index` of `alternative` (alternatives.Alternative),
    restocks, relabels, and stores the setup's face lists."""
    direction = alternative.directions[index]
    rotation = alternative.rotations[index]
    cad_faces = alternative.cad_faces
    clone = job.Model.Group[0]
    clone.Placement = FreeCAD.Placement(FreeCAD.Vector(0, 0, 0), rotation)
    job.Document.recompute()
    _restock(job, allowance)
    job.Label = job_label(index, alternative.axis_labels[index])
    job.SetupIndex = index
    job.SetupDirection = direction
    job.SetupAlternative = alternative.label
    if cad_faces is None:
        job.SetupFaces = []
        job.UnreachedFaces = []
        job.PartlyReachedFaces = []
    else:
        job.SetupFaces = face_results.faces_of_setup(cad_faces, index)
        job.UnreachedFaces = face_results.unreached_faces(cad_faces)
        job.PartlyReachedFaces = face_results.partly_reached_faces(cad_faces)


def create(doc, obj, alternative, allowance, make_model=None):
    """One Job per setup of `alternative` (alternatives.Alternative) for the model `obj`, or for
    the object make_model(doc) returns (made inside the all-or-nothing scope)."""
    FreeCAD.setActiveDocument(doc.Name)
    before = {o.Name for o in doc.Objects}
    jobs = []
    # One undo step for all the Jobs in the GUI.
    doc.openTransaction("Setup planner: Jobs")
    try:
        if make_model is not None:
            obj = make_model(doc)
        for i in range(len(alternative.directions)):
            job = PathJob.Create(f"Setup{i + 1}", [obj], None)
            attach_job_view(job)
            jobs.append(job)
            _add_properties(job)
            set_setup(job, i, alternative, allowance)
        doc.recompute()
        doc.commitTransaction()
        return jobs
    except BaseException:
        remove_new_objects(doc, before)
        doc.abortTransaction()
        raise


def remove_new_objects(doc, before):
    """Removes every object of `doc` whose name is not in `before` (children first)."""
    for _ in range(len(doc.Objects) + 1):
        new = [o for o in doc.Objects if o.Name not in before]
        if not new:
            return
        for o in reversed(new):
            try:
                doc.removeObject(o.Name)
            except Exception:  # already removed with its parent
                pass
