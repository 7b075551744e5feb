#!/usr/bin/python3
"""Plans the setups of a mesh file on a setup-planner-server from Python (docs/DEPLOY.md).

    /usr/bin/python3 examples/python_client.py PART.stl --server 127.0.0.1:50051 --tool-radius 0.5
    /usr/bin/python3 examples/python_client.py PART.stl --server planner.shop:50051 --tool-radius 0.5 \
        --tls-ca ca.crt --token-file my.token

Streams the file with UploadPlan: a header (format, options, tool, total size, SHA-256), then
1 MiB chunks; prints the server's progress on stderr and the plan on stdout (a summary, or the
whole PlanResponse as JSON with --json). --tls-ca turns TLS on (--tls-cert/--tls-key add a client
certificate for a server that requires one) and --token-file sends the token on its first line as
`authorization: Bearer TOKEN` (docs/DEPLOY.md, "TLS and client authentication"). Needs Debian's python3-grpcio and python3-protobuf; the
stubs are generated from proto/ with protoc and grpc_python_plugin (protobuf-compiler-grpc) into a
temporary folder, or taken from --stubs DIR. Exit status: 0 on success, 1 for a server error
(its code and message on stderr), 2 for a usage error.
"""
import argparse
import hashlib
import os
import shutil
import subprocess
import sys
import tempfile

import grpc

CHUNK_BYTES = 1 << 20  # the largest chunk UploadPlan accepts
FORMATS = {".stl": "MESH_FORMAT_STL", ".obj": "MESH_FORMAT_OBJ", ".ply": "MESH_FORMAT_PLY",
           ".off": "MESH_FORMAT_OFF"}


def generate_stubs(out_dir):
    """protoc + grpc_python_plugin over proto/setupplanner/v1/setup_planner.proto."""
    proto_dir = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "proto")
    plugin = shutil.which("grpc_python_plugin")
    if plugin is None or shutil.which("protoc") is None:
        sys.exit("python_client: protoc and grpc_python_plugin are needed (apt-get install protobuf-compiler-grpc)")
    subprocess.run(["protoc", "-I", proto_dir, f"--python_out={out_dir}", f"--grpc_python_out={out_dir}",
                    f"--plugin=protoc-gen-grpc_python={plugin}",
                    os.path.join(proto_dir, "setupplanner", "v1", "setup_planner.proto")], check=True)


def file_digest(path):
    """(size, SHA-256) from one pass over the file."""
    sha = hashlib.sha256()
    size = 0
    with open(path, "rb") as f:
        while chunk := f.read(CHUNK_BYTES):
            sha.update(chunk)
            size += len(chunk)
    return size, sha.digest()


def read_token(path):
    """The bearer token on the first line of `path`."""
    with open(path, encoding="ascii") as f:
        token = f.readline().strip()
    if not token or any(c <= " " or c > "~" for c in token):
        sys.exit(f"python_client: --token-file: the first line of {path} must be the token")
    return token


def open_channel(args):
    """A plaintext channel, or TLS with --tls-ca (and a client certificate with --tls-cert/--tls-key)."""
    options = [("grpc.max_receive_message_length", -1)]
    if not (args.tls_ca or args.tls_cert):
        return grpc.insecure_channel(args.server, options=options)

    def read(path):
        with open(path, "rb") as f:
            return f.read()

    credentials = grpc.ssl_channel_credentials(
        root_certificates=read(args.tls_ca) if args.tls_ca else None,
        private_key=read(args.tls_key) if args.tls_key else None,
        certificate_chain=read(args.tls_cert) if args.tls_cert else None)
    return grpc.secure_channel(args.server, credentials, options=options)


def upload_messages(pb2, path, header):
    """The header, then the file in chunks: what UploadPlan reads."""
    yield pb2.UploadRequest(header=header)
    with open(path, "rb") as f:
        while chunk := f.read(CHUNK_BYTES):
            yield pb2.UploadRequest(chunk=chunk)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("mesh", help="STL, OBJ, PLY or OFF file")
    parser.add_argument("--server", required=True, help="host:port of setup-planner-server")
    parser.add_argument("--tool-radius", type=float, required=True, help="ball radius (mesh units)")
    parser.add_argument("--weld-tolerance", type=float, default=0.0, help="relative weld tolerance")
    parser.add_argument("--setups", type=int, default=0, help="setup directions (0 = 2)")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--timeout", type=float, default=600.0, help="deadline of the whole call, seconds")
    parser.add_argument("--json", action="store_true", help="print the whole PlanResponse as JSON")
    parser.add_argument("--stubs", help="folder with generated setupplanner/v1 stubs (default: generate them)")
    parser.add_argument("--tls-ca", help="PEM CA that signed the server's certificate: TLS on")
    parser.add_argument("--tls-cert", help="PEM certificate of this client (mutual TLS), with --tls-key")
    parser.add_argument("--tls-key", help="PEM private key of this client, with --tls-cert")
    parser.add_argument("--token-file", help="file whose first line is the bearer token")
    args = parser.parse_args()
    if bool(args.tls_cert) != bool(args.tls_key):
        parser.error("--tls-cert and --tls-key go together")
    for path in (args.tls_ca, args.tls_cert, args.tls_key, args.token_file):
        if path and not os.path.isfile(path):
            parser.error(f"{path}: no such file")
    metadata = [("authorization", f"Bearer {read_token(args.token_file)}")] if args.token_file else []

    extension = os.path.splitext(args.mesh)[1].lower()
    if extension not in FORMATS:
        parser.error(f"{args.mesh}: unknown extension (expected {', '.join(FORMATS)})")
    if not os.path.isfile(args.mesh):
        parser.error(f"{args.mesh}: no such file")

    stubs = args.stubs or tempfile.mkdtemp(prefix="sp-stubs-")
    try:
        if not args.stubs:
            generate_stubs(stubs)
        sys.path.insert(0, stubs)
        from setupplanner.v1 import setup_planner_pb2 as pb2  # noqa: E402
        from setupplanner.v1 import setup_planner_pb2_grpc as pb2_grpc  # noqa: E402
        from google.protobuf import json_format  # noqa: E402

        size, sha = file_digest(args.mesh)
        header = pb2.UploadHeader(total_size=size, sha256=sha)
        header.file.format = pb2.MeshFormat.Value(FORMATS[extension])
        header.file.name = os.path.basename(args.mesh)
        header.request.load.weld_relative_tolerance = args.weld_tolerance
        header.request.tool.radius = args.tool_radius
        header.request.options.setups = args.setups
        header.request.options.seed = args.seed

        with open_channel(args) as channel:
            stub = pb2_grpc.SetupPlannerStub(channel)
            result = None
            try:
                for event in stub.UploadPlan(upload_messages(pb2, args.mesh, header), timeout=args.timeout,
                                             metadata=metadata):
                    if event.HasField("progress"):
                        print(f"{event.progress.stage} {event.progress.fraction:.2f}", file=sys.stderr)
                    else:
                        result = event.result
            except grpc.RpcError as e:
                print(f"python_client: {e.code().name}: {e.details()}", file=sys.stderr)
                return 1
        if result is None:
            print("python_client: the stream ended without a result", file=sys.stderr)
            return 1
        if args.json:
            print(json_format.MessageToJson(result, preserving_proto_field_name=True))
        else:
            plan = result.plan
            print(f"{args.mesh}: {result.mesh.faces} faces, coverage {plan.coverage:.4f}")
            for k, setup in enumerate(plan.setups):
                d = setup.direction
                print(f"setup {k}: direction ({d.x:.6f}, {d.y:.6f}, {d.z:.6f}), {setup.face_count} faces, "
                      f"area {setup.area:.6g}")
            print(f"unreachable area {plan.unreachable_area:.6g} ({len(plan.unreachable_faces)} faces)")
        return 0
    finally:
        if not args.stubs:
            shutil.rmtree(stubs, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
