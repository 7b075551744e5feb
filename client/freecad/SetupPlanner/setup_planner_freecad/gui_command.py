"""The GUI command "Plan setups": a task panel for the selected part that calls plan_jobs and
then lists the Jobs, their faces, the unreached faces and the alternatives (gui_panel.py)."""

import FreeCAD
import FreeCADGui

COMMANDS = ["SetupPlanner_PlanJobs"]


class PlanJobsCommand:
    def GetResources(self):
        return {
            "MenuText": "Plan setups",
            "ToolTip": "Send the selected part to setup-planner-server and make one CAM Job per setup",
        }

    def IsActive(self):
        return FreeCAD.ActiveDocument is not None and len(FreeCADGui.Selection.getSelection()) == 1

    def Activated(self):
        from . import gui_panel

        obj = FreeCADGui.Selection.getSelection()[0]
        FreeCADGui.Control.showDialog(gui_panel.PlanPanel(obj.Document, obj))


def register():
    if "SetupPlanner_PlanJobs" not in FreeCADGui.listCommands():
        FreeCADGui.addCommand("SetupPlanner_PlanJobs", PlanJobsCommand())
