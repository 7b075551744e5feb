"""One Plan call to a setup-planner-server, and its failures as PlanError.

Every gRPC failure becomes a PlanError whose message says what happened in the user's terms:
the server cannot be reached, the deadline passed, the server rejected the part (its message
names the field), or the server failed.
"""

import grpc

from . import upload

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


def plan(pb2, pb2_grpc, server, request, deadline_s, progress=None):
    """Sends `request` (a PlanRequest) to `server` ("HOST:PORT"); returns the PlanResponse.

    When the API has UploadPlan the mesh is streamed in chunks (no message-size limit, progress
    events passed to progress(stage, fraction)); a server without it (UNIMPLEMENTED) gets Plan.
    """
    options = [
        ("grpc.max_receive_message_length", _MAX_MESSAGE_BYTES),
        ("grpc.max_send_message_length", _MAX_MESSAGE_BYTES),
    ]
    channel = grpc.insecure_channel(server, options=options)
    try:
        stub = pb2_grpc.SetupPlannerStub(channel)
        if upload.has_upload(pb2) and hasattr(stub, "UploadPlan"):
            try:
                return _upload_plan(pb2, stub, request, deadline_s, progress)
            except grpc.RpcError as e:
                if e.code() != grpc.StatusCode.UNIMPLEMENTED:
                    raise
        return stub.Plan(request, timeout=deadline_s)
    except grpc.RpcError as e:
        raise _plan_error(e, server, deadline_s) from None
    finally:
        channel.close()


def _upload_plan(pb2, stub, request, deadline_s, progress):
    result = None
    for event in stub.UploadPlan(upload.messages(pb2, request), timeout=deadline_s):
        kind = event.WhichOneof("event")
        if kind == "progress" and progress is not None:
            progress(event.progress.stage, event.progress.fraction)
        elif kind == "result":
            result = event.result
    if result is None:
        raise PlanError("server", "setup-planner: the server's UploadPlan stream ended without a result")
    return result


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
