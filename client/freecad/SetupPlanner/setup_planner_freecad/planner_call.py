"""One Plan call to a setup-planner-server, and its failures as PlanError.

Every gRPC failure becomes a PlanError whose message says what happened in the user's terms:
the server cannot be reached, the deadline passed, the server wants a (different) token, the
server rejected the part (its message names the field), or the server failed.

The channel is plaintext, or TLS when the preferences name a CA file or a client certificate
(preferences.Security); a token file's token travels as `authorization: Bearer TOKEN`.
"""

import grpc

from . import upload

# The server accepts requests up to --max-message-mb (default 512 MiB); a plan's reply carries one
# entry per triangle, so the client's 4 MiB default receive limit is too small for large parts.
_MAX_MESSAGE_BYTES = 512 * 1024 * 1024


class PlanError(Exception):
    """A plan could not be made. kind: 'unreachable', 'deadline', 'auth', 'invalid_input', 'busy',
    'server' or 'client'; message: one line for FreeCAD's report view."""

    def __init__(self, kind, message):
        super().__init__(message)
        self.kind = kind
        self.message = message


_WHERE = "Edit > Preferences > Setup Planner"


def _read(path, what):
    try:
        with open(path, "rb") as f:
            return f.read()
    except OSError as e:
        raise PlanError("client", f"setup-planner: cannot read the {what} {path} set in {_WHERE}: {e.strerror}") from None


def _channel(server, security, options):
    if security is None or not (security.ca_file or security.cert_file):
        return grpc.insecure_channel(server, options=options)
    if bool(security.cert_file) != bool(security.key_file):
        raise PlanError("client", f"setup-planner: the client certificate and its key go together ({_WHERE})")
    credentials = grpc.ssl_channel_credentials(
        root_certificates=_read(security.ca_file, "CA file") if security.ca_file else None,
        private_key=_read(security.key_file, "client key") if security.key_file else None,
        certificate_chain=_read(security.cert_file, "client certificate") if security.cert_file else None,
    )
    return grpc.secure_channel(server, credentials, options=options)


def _metadata(security):
    if security is None or not security.token_file:
        return ()
    token = _read(security.token_file, "token file").decode("ascii", "replace").split("\n", 1)[0].strip()
    if not token or any(c <= " " or c > "~" for c in token):
        raise PlanError("client", f"setup-planner: the first line of {security.token_file} must be the token")
    return (("authorization", f"Bearer {token}"),)


def plan(pb2, pb2_grpc, server, request, deadline_s, progress=None, security=None):
    """Sends `request` (a PlanRequest) to `server` ("HOST:PORT"); returns the PlanResponse.

    When the API has UploadPlan the mesh is streamed in chunks (no message-size limit, progress
    events passed to progress(stage, fraction)); a server without it (UNIMPLEMENTED) gets Plan.
    security: a preferences.Security, or None for plaintext without a token.
    """
    options = [
        ("grpc.max_receive_message_length", _MAX_MESSAGE_BYTES),
        ("grpc.max_send_message_length", _MAX_MESSAGE_BYTES),
    ]
    metadata = _metadata(security)
    channel = _channel(server, security, options)
    try:
        stub = pb2_grpc.SetupPlannerStub(channel)
        if upload.has_upload(pb2) and hasattr(stub, "UploadPlan"):
            try:
                return _upload_plan(pb2, stub, request, deadline_s, progress, metadata)
            except grpc.RpcError as e:
                if e.code() != grpc.StatusCode.UNIMPLEMENTED:
                    raise
        return stub.Plan(request, timeout=deadline_s, metadata=metadata)
    except grpc.RpcError as e:
        raise _plan_error(e, server, deadline_s) from None
    finally:
        channel.close()


def _upload_plan(pb2, stub, request, deadline_s, progress, metadata):
    result = None
    for event in stub.UploadPlan(upload.messages(pb2, request), timeout=deadline_s, metadata=metadata):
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
            "(parameter BaseApp/Preferences/Mod/SetupPlanner/Server); a server with TLS also needs "
            "its CA file there",
        )
    if code == grpc.StatusCode.UNAUTHENTICATED:
        return PlanError(
            "auth", f"setup-planner: the server at {server} wants a valid token ({detail}); set the token file in {_WHERE}"
        )
    if code == grpc.StatusCode.PERMISSION_DENIED:
        return PlanError("auth", f"setup-planner: the server at {server} refuses this token: {detail}")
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
