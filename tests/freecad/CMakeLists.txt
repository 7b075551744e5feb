# The FreeCAD CAM add-on (client/freecad/) in headless FreeCAD against a real setup-planner-server
# on loopback. Needs FreeCAD (scripts/install-deps.sh --freecad); labelled `freecad` so the
# sanitizer pass of scripts/test.sh leaves it out (it runs no instrumented code of ours but the
# server, which the other tests already cover under ASan).
option(SP_REQUIRE_FREECAD_TEST "Fail to configure when the FreeCAD add-on tests cannot run (CI)" OFF)
find_program(SP_FREECADCMD freecadcmd-python3 PATHS /usr/lib/freecad/bin NO_DEFAULT_PATH)
find_program(SP_FREECADCMD freecadcmd-python3 freecadcmd)
find_program(SP_XVFB_RUN xvfb-run)
if(SP_REQUIRE_FREECAD_TEST AND (NOT SP_FREECADCMD OR NOT SP_XVFB_RUN))
  message(FATAL_ERROR "FreeCAD add-on tests: missing freecadcmd-python3 or xvfb-run "
                      "(scripts/install-deps.sh --freecad installs them)")
endif()
if(NOT SP_FREECADCMD)
  message(STATUS "FreeCAD add-on test: not added (no freecadcmd-python3; scripts/install-deps.sh --freecad)")
  return()
endif()
add_test(NAME freecad_plan_jobs COMMAND ${SP_FREECADCMD} ${CMAKE_CURRENT_SOURCE_DIR}/plan_jobs_test.py)
set_tests_properties(freecad_plan_jobs PROPERTIES
  LABELS freecad
  TIMEOUT 300
  ENVIRONMENT "SP_SERVER=$<TARGET_FILE:setup-planner-server>;SETUP_PLANNER_STUBS=${SP_PROTO_PYTHON_DIR}")

# The add-on as installed by client/freecad/install.sh into a fresh HOME: headless import from
# FreeCAD's user Mod folder, then the GUI command and panel under Xvfb (freecad-python3, xvfb-run).
if(SP_XVFB_RUN)
  add_test(NAME freecad_installed_addon
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/installed_addon_test.sh $<TARGET_FILE:setup-planner-server>)
  set_tests_properties(freecad_installed_addon PROPERTIES LABELS freecad TIMEOUT 300)
else()
  message(STATUS "FreeCAD GUI test: not added (no xvfb-run; scripts/install-deps.sh --freecad)")
endif()
