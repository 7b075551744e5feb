"""Takes the screenshot of docs/FREECAD.md: FreeCAD's GUI with the "Plan setups" panel after a
plan of tests/freecad/data/pocket_block.step, under Xvfb.

    build/server/setup-planner-server --listen 127.0.0.1:50051 &
    SP_SCREENSHOT=docs/images/freecad_plan_jobs.png \
        xvfb-run -a -s "-screen 0 1600x1000x24" /usr/lib/freecad/bin/freecad-python3 \
        client/freecad/tools/screenshot.py

The add-on must be installed (client/freecad/install.sh). FreeCAD runs this file as a macro after
its window is up; the picture is the main window grabbed by Qt, the 3D view included. It checks
what the panel shows on the way and exits non-zero on any failure, so
tests/freecad/installed_addon_test.sh runs it as the GUI test.
"""

import os
import traceback

import FreeCAD
import FreeCADGui
import Part
from PySide import QtCore, QtGui

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(HERE)))
OUT = os.environ.get("SP_SCREENSHOT", os.path.join(ROOT, "docs", "images", "freecad_plan_jobs.png"))
SERVER = os.environ.get("SP_SERVER_ADDRESS", "127.0.0.1:50051")


def checked(step):
    """Runs one step of the script; any exception ends FreeCAD with exit code 1."""

    def run():
        try:
            step()
        except Exception:
            traceback.print_exc()
            FreeCAD.Console.PrintError("screenshot: FAILED\n")
            os._exit(1)

    return run


def show_plan():
    mw = FreeCADGui.getMainWindow()
    mw.resize(1600, 1000)
    combo = mw.findChild(QtGui.QDockWidget, "Combo View")
    if combo is not None:
        mw.resizeDocks([combo], [620], QtCore.Qt.Horizontal)
    FreeCADGui.activateWorkbench("SetupPlannerWorkbench")
    # The preference page loads with FreeCAD's preference widgets bound to the add-on's group.
    from setup_planner_freecad import preferences

    page = FreeCADGui.UiLoader().load(preferences.UI_FILE)
    server_edit = [w for w in page.findChildren(QtGui.QLineEdit) if w.objectName() == "server"]
    assert server_edit and server_edit[0].metaObject().className() == "Gui::PrefLineEdit", server_edit
    assert bytes(server_edit[0].property("prefPath")).decode() == "Mod/SetupPlanner"
    # The TLS and token files (preferences.security()) are file choosers bound to the same group.
    choosers = {w.objectName(): w for w in page.findChildren(QtGui.QWidget)
                if w.metaObject().className() == "Gui::PrefFileChooser"}
    for name, entry in (("caFile", "TlsCaFile"), ("certFile", "TlsCertFile"), ("keyFile", "TlsKeyFile"),
                        ("tokenFile", "TokenFile")):
        assert name in choosers, sorted(choosers)
        assert bytes(choosers[name].property("prefEntry")).decode() == entry
    doc = FreeCAD.newDocument("PocketBlock")
    obj = doc.addObject("Part::Feature", "PocketBlock")
    obj.Shape = Part.read(os.path.join(ROOT, "tests", "freecad", "data", "pocket_block.step"))
    doc.recompute()
    FreeCADGui.Selection.addSelection(obj)
    FreeCADGui.runCommand("SetupPlanner_PlanJobs")
    panel = FreeCADGui.Control.activeDialog() and _panel()
    panel.server.setText(SERVER)
    panel.radius.setValue(3.0)
    panel.setups.setValue(3)
    panel.plan()
    assert panel.jobs is not None and len(panel.jobs) == 3, panel.status.text()
    assert all(job.ViewObject.Proxy is not None for job in panel.jobs)
    assert len(obj.ViewObject.DiffuseColor) == len(obj.Shape.Faces)
    assert panel.results.topLevelItemCount() == 3 + (1 if panel.jobs[0].UnreachedFaces else 0)
    assert panel.alternatives.count() == len(panel.jobs.alternatives)
    # The panel's switch, there and back (the picture shows the plan itself).
    if panel.alternatives.count() > 1:
        panel.alternatives.setCurrentIndex(1)
        panel.switch()
        assert panel.jobs.current == 1
        panel.alternatives.setCurrentIndex(0)
        panel.switch()
        assert panel.jobs.current == 0 and panel.jobs[0].SetupFaces
    # The part with the faces of the setup seen from above (Setup 3 here) selected.
    jobs = panel.jobs
    for job in jobs:
        job.Model.Group[0].ViewObject.Visibility = False
    panel.select_faces(panel.results.topLevelItem(len(jobs) - 1), 0)
    FreeCADGui.ActiveDocument.ActiveView.viewIsometric()
    FreeCADGui.SendMsgToActiveView("ViewFit")
    QtCore.QTimer.singleShot(1500, checked(grab))


def _panel():
    import setup_planner_freecad.gui_panel as gp

    return gp.LAST_PANEL


def _view_widget(mw):
    """The OpenGL widget of the active 3D view (Qt's grab() leaves it blank under Xvfb)."""
    best = None
    for w in mw.findChildren(QtGui.QWidget):
        name = w.metaObject().className()
        if "QuarterWidget" in name or "View3DInventorViewer" in name:
            if w.isVisible() and (best is None or w.width() * w.height() > best.width() * best.height()):
                best = w
    return best


def grab():
    QtGui.QApplication.processEvents()
    os.makedirs(os.path.dirname(OUT), exist_ok=True)
    mw = FreeCADGui.getMainWindow()
    picture = mw.grab()
    view = _view_widget(mw)
    if view is not None:
        # Render the 3D view offscreen at its on-screen size and paint it where it sits.
        render = OUT + ".view.png"
        FreeCADGui.ActiveDocument.ActiveView.saveImage(render, view.width(), view.height(), "Current")
        painter = QtGui.QPainter(picture)
        painter.drawImage(view.mapTo(mw, QtCore.QPoint(0, 0)), QtGui.QImage(render))
        painter.end()
        os.unlink(render)
    picture.save(OUT)
    assert not QtGui.QImage(OUT).isNull()
    FreeCAD.Console.PrintMessage(f"screenshot: {OUT}\n")
    # Leave without the "save changes?" question the closing window would ask.
    os._exit(0)


QtCore.QTimer.singleShot(2000, checked(show_plan))
# A GUI that waits on a dialog nobody answers must not hang the test.
QtCore.QTimer.singleShot(120000, lambda: os._exit(1))
