"""Run by installed_addon_test.sh in headless FreeCAD with HOME set to a fresh folder in which
client/freecad/install.sh installed the add-on: the add-on and its stubs come from FreeCAD's user
Mod folder alone (no sys.path changes, no SETUP_PLANNER_STUBS) and plan a part."""

import os
import sys
import traceback


def main():
    import FreeCAD
    import Part

    import setup_planner_freecad as spf
    from setup_planner_freecad import api_stubs

    mod = os.path.join(FreeCAD.getUserAppDataDir(), "Mod", "SetupPlanner")
    assert os.path.realpath(spf.__file__).startswith(os.path.realpath(mod)), (spf.__file__, mod)
    assert "SETUP_PLANNER_STUBS" not in os.environ
    pb2, _ = api_stubs.load()
    assert os.path.realpath(pb2.__file__).startswith(os.path.realpath(mod)), pb2.__file__
    assert os.path.isfile(os.path.join(FreeCAD.getUserMacroDir(True), "PlanSetups.FCMacro"))

    doc = FreeCAD.newDocument("Installed")
    obj = doc.addObject("Part::Feature", "PocketBlock")
    obj.Shape = Part.read(os.environ["SP_STEP_PART"])
    doc.recompute()
    jobs = spf.plan_jobs(doc, obj, server=os.environ["SP_SERVER_ADDRESS"], tool_radius=3.0, setups=2)
    assert len(jobs) == 2, len(jobs)
    print("installed add-on: OK,", ", ".join(j.Label for j in jobs))


try:
    main()
    code = 0
except Exception:
    traceback.print_exc()
    code = 1
sys.stdout.flush()
sys.stderr.flush()
os._exit(code)
