"""The task panel of the "Plan setups" command: server, tool and number of setups in; after a
plan, the Jobs with their faces (a button selects them in the 3D view), the unreached faces and
the alternatives, with a switch. Every plan goes through plan_jobs, like a macro's."""

import FreeCAD
import FreeCADGui
from PySide import QtGui

from . import PlanError, api_stubs, plan_jobs, preferences
from .alternatives import describe


# Face colours (r, g, b, transparency): one per setup, then grey for "not planned" and red for
# faces no setup reaches.
_SETUP_COLOURS = [(0.20, 0.45, 0.85, 0.0), (0.95, 0.65, 0.15, 0.0), (0.30, 0.70, 0.35, 0.0), (0.60, 0.35, 0.75, 0.0),
                  (0.15, 0.70, 0.75, 0.0), (0.80, 0.80, 0.25, 0.0)]
_UNPLANNED = (0.6, 0.6, 0.6, 0.0)
_UNREACHED = (0.85, 0.10, 0.10, 0.0)


def colour_faces(obj, cad_faces):
    """Colours each face of `obj` by the setup that machines most of it (red: no setup)."""
    if not cad_faces or getattr(obj, "ViewObject", None) is None:
        return
    colours = []
    for f in cad_faces:
        if f.setup >= 0:
            colours.append(_SETUP_COLOURS[f.setup % len(_SETUP_COLOURS)])
        else:
            colours.append(_UNREACHED if f.unreached_area > 0 else _UNPLANNED)
    obj.ViewObject.DiffuseColor = colours


def _api_has_auto_setups():
    try:
        pb2, _ = api_stubs.load()
    except api_stubs.StubsMissing:
        return False
    return api_stubs.has_field(pb2.PlanOptions, "auto_setups")


def _tool_controllers(doc):
    return [o for o in doc.Objects if hasattr(o, "Tool") and hasattr(o, "SpindleSpeed")]


# The panel shown last (scripts and the documentation's screenshot drive it).
LAST_PANEL = None


class PlanPanel:
    def __init__(self, doc, obj):
        global LAST_PANEL
        LAST_PANEL = self
        self.doc = doc
        self.obj = obj
        self.jobs = None
        self.form = QtGui.QWidget()
        self.form.setWindowTitle(f"Plan setups: {obj.Label}")
        layout = QtGui.QFormLayout(self.form)
        self.server = QtGui.QLineEdit(preferences.server())
        layout.addRow("Server (host:port)", self.server)
        self.tool = QtGui.QComboBox()
        self.tool.addItem("typed radius", None)
        for tc in _tool_controllers(doc):
            self.tool.addItem(tc.Label, tc.Name)
        layout.addRow("Tool", self.tool)
        self.radius = QtGui.QDoubleSpinBox()
        self.radius.setRange(0.0, 1000.0)
        self.radius.setDecimals(3)
        self.radius.setValue(3.0)
        self.radius.setSuffix(" mm")
        layout.addRow("Ball radius", self.radius)
        self.setups = QtGui.QSpinBox()
        self.setups.setRange(0, 12)
        self.setups.setValue(2)
        self.setups.setSpecialValueText("server default")
        layout.addRow("Setups", self.setups)
        self.auto_setups = QtGui.QCheckBox("fewest setups that reach everything (server decides)")
        self.auto_setups.setEnabled(_api_has_auto_setups())
        self.auto_setups.toggled.connect(lambda on: self.setups.setEnabled(not on))
        layout.addRow(self.auto_setups)
        self.plan_button = QtGui.QPushButton("Plan")
        self.plan_button.clicked.connect(self.plan)
        layout.addRow(self.plan_button)
        self.status = QtGui.QLabel("")
        self.status.setWordWrap(True)
        layout.addRow(self.status)
        self.results = QtGui.QTreeWidget()
        self.results.setHeaderLabels(["Job (colour)", "machines"])
        self.results.itemDoubleClicked.connect(self.select_faces)
        layout.addRow(self.results)
        self.alternatives = QtGui.QComboBox()
        self.switch_button = QtGui.QPushButton("Switch Jobs to this alternative")
        self.switch_button.clicked.connect(self.switch)
        layout.addRow("Alternative", self.alternatives)
        layout.addRow(self.switch_button)
        self._enable_results(False)

    def _enable_results(self, on):
        self.alternatives.setEnabled(on)
        self.switch_button.setEnabled(on)

    def _tool(self):
        name = self.tool.currentData()
        return self.doc.getObject(name) if name else self.radius.value()

    def plan(self):
        preferences.set_server(self.server.text().strip())
        self.status.setText("planning...")
        QtGui.QApplication.processEvents()
        try:
            self.jobs = plan_jobs(
                self.doc, self.obj, server=self.server.text().strip(), tool_radius=self._tool(),
                setups="auto" if self.auto_setups.isChecked() else self.setups.value(),
            )
        except PlanError as e:  # plan_jobs has printed it to the report view
            self.status.setText(e.message)
            return
        self.status.setText(f"{len(self.jobs)} Jobs made; double-click a Job to select its faces")
        self.alternatives.clear()
        for i, alt in enumerate(self.jobs.alternatives):
            self.alternatives.addItem(f"{i}: {describe(alt, axes=False)}")
            self.alternatives.setItemData(i, describe(alt), 3)  # Qt.ToolTipRole: with the axes
        self._enable_results(len(self.jobs.alternatives) > 1)
        self.show_results()

    def show_results(self):
        self.results.clear()
        alt = self.jobs.alternatives[self.jobs.current]
        if alt.cad_faces:
            colour_faces(self.obj, alt.cad_faces)
        for job in self.jobs:
            faces = ", ".join(job.SetupFaces) or "(no per-face result for this alternative)"
            item = QtGui.QTreeWidgetItem([job.Label, faces])
            item.setData(0, 32, job.Name)  # Qt.UserRole
            r, g, b, _ = _SETUP_COLOURS[job.SetupIndex % len(_SETUP_COLOURS)]
            item.setBackground(0, QtGui.QColor(int(255 * r), int(255 * g), int(255 * b), 90))
            self.results.addTopLevelItem(item)
        if self.jobs and self.jobs[0].UnreachedFaces:
            item = QtGui.QTreeWidgetItem(["no setup reaches", ", ".join(self.jobs[0].UnreachedFaces)])
            item.setBackground(0, QtGui.QColor(217, 26, 26, 90))
            self.results.addTopLevelItem(item)
        self.results.resizeColumnToContents(0)

    def select_faces(self, item, _column):
        job = self.doc.getObject(item.data(0, 32) or "")
        FreeCADGui.Selection.clearSelection()
        names = job.SetupFaces if job else [n.strip() for n in item.text(1).split(",") if n.strip()]
        for name in names:
            FreeCADGui.Selection.addSelection(self.obj, name)

    def switch(self):
        try:
            self.jobs.switch(self.alternatives.currentIndex())
        except (IndexError, ValueError) as e:
            FreeCAD.Console.PrintError(f"setup-planner: {e}\n")
            self.status.setText(str(e))
            return
        self.show_results()

    def getStandardButtons(self):
        return int(QtGui.QDialogButtonBox.Close)

    def reject(self):
        FreeCADGui.Control.closeDialog()
