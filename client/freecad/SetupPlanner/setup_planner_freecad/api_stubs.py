"""The Python gRPC stubs generated from proto/setupplanner/v1/setup_planner.proto.

Looked for, in order, in $SETUP_PLANNER_STUBS, in the add-on's generated/ folder (written by
client/freecad/install.sh) and on sys.path. The generated modules import each other as
`setupplanner.v1`, so their root folder goes on sys.path.
"""

import os
import sys

_ADDON_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


class StubsMissing(ImportError):
    pass


def load():
    """Returns (setup_planner_pb2, setup_planner_pb2_grpc); raises StubsMissing with the fix."""
    for folder in (os.environ.get("SETUP_PLANNER_STUBS"), os.path.join(_ADDON_DIR, "generated")):
        if folder and os.path.isfile(os.path.join(folder, "setupplanner", "v1", "setup_planner_pb2.py")):
            if folder not in sys.path:
                sys.path.insert(0, folder)
            break
    try:
        from setupplanner.v1 import setup_planner_pb2, setup_planner_pb2_grpc
    except ImportError as e:
        raise StubsMissing(
            "setup-planner: the gRPC stubs are missing (" + str(e) + "); run client/freecad/install.sh "
            "or set SETUP_PLANNER_STUBS to a folder holding setupplanner/v1/setup_planner_pb2.py"
        ) from e
    return setup_planner_pb2, setup_planner_pb2_grpc


def has_enum_value(enum_wrapper, name):
    return name in enum_wrapper.keys()


def has_field(message_class, name):
    return name in message_class.DESCRIPTOR.fields_by_name
