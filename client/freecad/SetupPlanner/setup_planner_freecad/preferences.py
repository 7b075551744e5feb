"""The add-on's preferences (FreeCAD parameter group Mod/SetupPlanner), edited on the page
"Setup Planner" of Edit > Preferences (preferences.ui) or in the Plan setups panel."""

import os

import FreeCAD

# The preference page, registered by InitGui.py.
UI_FILE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "preferences.ui")

_GROUP = "User parameter:BaseApp/Preferences/Mod/SetupPlanner"
DEFAULT_SERVER = "127.0.0.1:50051"
DEFAULT_DEADLINE_S = 300.0


def _params():
    return FreeCAD.ParamGet(_GROUP)


def server():
    """The setup-planner-server address, "HOST:PORT"."""
    return _params().GetString("Server", DEFAULT_SERVER) or DEFAULT_SERVER


def deadline_s():
    return _params().GetFloat("DeadlineSeconds", DEFAULT_DEADLINE_S) or DEFAULT_DEADLINE_S


def set_server(address):
    _params().SetString("Server", address)


def set_deadline_s(seconds):
    _params().SetFloat("DeadlineSeconds", float(seconds))
