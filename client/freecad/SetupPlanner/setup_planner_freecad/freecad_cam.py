"""The CAM workbench modules of whichever FreeCAD runs us.

FreeCAD 0.20 ships them as PathScripts.PathJob / PathScripts.PathStock, FreeCAD 1.0 as
Path.Main.Job / Path.Main.Stock; the functions we call (Job Create, Stock CreateFromBase) keep
their signatures across both.
"""

import FreeCAD

try:  # FreeCAD 1.0 and later
    from Path.Main import Job as PathJob  # noqa: F401
    from Path.Main import Stock as PathStock  # noqa: F401
except ImportError:  # FreeCAD 0.19 / 0.20
    from PathScripts import PathJob  # noqa: F401
    from PathScripts import PathStock  # noqa: F401


def attach_job_view(job):
    """Gives a Job made by PathJob.Create the CAM workbench's view provider when the GUI runs
    (what the Job GUI's Create does, without opening its task panel)."""
    if not FreeCAD.GuiUp or job.ViewObject is None:
        return
    try:
        from Path.Main.Gui import Job as PathJobGui
    except ImportError:
        from PathScripts import PathJobGui
    job.ViewObject.Proxy = PathJobGui.ViewProvider(job.ViewObject)
    job.ViewObject.addExtension("Gui::ViewProviderGroupExtensionPython")
    job.ViewObject.Proxy.deleteOnReject = False
