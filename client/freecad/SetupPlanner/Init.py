# setup-planner FreeCAD add-on: nothing to do without the GUI; headless use imports
# setup_planner_freecad (this folder is on FreeCAD's module path once installed into Mod/).
