# setup-planner FreeCAD add-on: the "Setup Planner" workbench and its command.
# FreeCAD runs this file at start-up with the GUI; the command itself lives in
# setup_planner_freecad/gui_command.py so it can be imported (and tested) like any module.


class SetupPlannerWorkbench(Workbench):  # noqa: F821 (FreeCAD defines Workbench)
    MenuText = "Setup Planner"
    ToolTip = "Plan 3-axis setups on a setup-planner-server and make one CAM Job per setup"

    def Initialize(self):
        from setup_planner_freecad import gui_command

        gui_command.register()
        self.appendToolbar("Setup Planner", gui_command.COMMANDS)
        self.appendMenu("Setup Planner", gui_command.COMMANDS)

    def GetClassName(self):
        return "Gui::PythonWorkbench"


Gui.addWorkbench(SetupPlannerWorkbench())  # noqa: F821 (FreeCAD defines Gui)


def _add_preference_page():
    from setup_planner_freecad import preferences

    Gui.addPreferencePage(preferences.UI_FILE, "Setup Planner")  # noqa: F821


_add_preference_page()
