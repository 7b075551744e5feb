"""The add-on's preferences (FreeCAD parameter group Mod/SetupPlanner), edited on the page
"Setup Planner" of Edit > Preferences (preferences.ui) or in the Plan setups panel."""

import os
from collections import namedtuple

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


# How the add-on secures its calls (docs/FREECAD.md, "A server with TLS or tokens"): file paths,
# "" for none. ca_file (PEM CA of the server's certificate) turns TLS on; cert_file and key_file
# are this computer's client certificate for a server that requires one; token_file holds the
# bearer token on its first line.
Security = namedtuple("Security", "ca_file cert_file key_file token_file")
_SECURITY_ENTRIES = Security("TlsCaFile", "TlsCertFile", "TlsKeyFile", "TokenFile")


def security():
    """The Security the preferences name."""
    params = _params()
    return Security(*(params.GetString(entry, "") for entry in _SECURITY_ENTRIES))


def set_security(ca_file="", cert_file="", key_file="", token_file=""):
    params = _params()
    for entry, value in zip(_SECURITY_ENTRIES, (ca_file, cert_file, key_file, token_file)):
        params.SetString(entry, value)


def set_server(address):
    _params().SetString("Server", address)


def set_deadline_s(seconds):
    _params().SetFloat("DeadlineSeconds", float(seconds))
