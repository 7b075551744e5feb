"""One Plan call to a setup-planner-server, and its failures as PlanError.

Every gRPC failure becomes a PlanError whose message says what happened in the user's terms:
the server cannot be reached, the deadline passed, the server rejected the part (its message
names the field), or the server failed.
"""

import grpc

# The server accepts requests up to --max-message-mb (default 512 MiB); a plan's reply carries one
# entry per triangle, so the client's 4 MiB default receive limit is too small for large parts.
_MAX_MESSAGE_BYTES = 512 * 1024 * 1024


class PlanError(Exception):
    """A plan could not be made. kind: 'unreachable', 'deadline', 'invalid_input', 'busy',
    'server' or 'client'; message: one line for FreeCAD's report view."""

    def __init__(self, kind, message):
        super().__init__(message)
        self.kind = kind
        self.message = message


def plan(pb2_grpc, server, request, deadline_s):
    """Sends `request` (a PlanRequest) to `server` ("HOST:PORT"); returns the PlanResponse."""
    options = [
        ("grpc.max_receive_message_length", _MAX_MESSAGE_BYTES),
        ("grpc.max_send_message_length", _MAX_MESSAGE_BYTES),
    ]
    channel = grpc.insecure_channel(server, options=options)
    try:
        stub = pb2_grpc.SetupPlannerStub(channel)
        return stub.Plan(request, timeout=deadline_s)
    except grpc.RpcError as e:
        raise _plan_error(e, server, deadline_s) from None
    finally:
        channel.close()


def _plan_error(e, server, deadline_s):
    code = e.code()
    detail = e.details() or ""
    if code == grpc.StatusCode.UNAVAILABLE:
        return PlanError(
            "unreachable",
            f"setup-planner: cannot reach setup-planner-server at {server} ({detail}); "
            "start it, or set its address in Edit > Preferences > Setup Planner "
            "(parameter BaseApp/Preferences/Mod/SetupPlanner/Server)",
        )
    if code == grpc.StatusCode.DEADLINE_EXCEEDED:
        return PlanError(
            "deadline",
            f"setup-planner: the server at {server} did not finish within the deadline of {deadline_s:g} s; "
            "raise the deadline or plan a coarser tessellation",
        )
    if code == grpc.StatusCode.INVALID_ARGUMENT:
        return PlanError("invalid_input", f"setup-planner: the server rejected the part: {detail}")
    if code == grpc.StatusCode.RESOURCE_EXHAUSTED:
        return PlanError("busy", f"setup-planner: the server at {server} is busy or the part is too large: {detail}")
    return PlanError("server", f"setup-planner: the server at {server} failed ({code.name}): {detail}")
