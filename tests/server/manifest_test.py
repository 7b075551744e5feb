#!/usr/bin/python3
"""The deployment manifests start the server they describe. Run by CTest (tests/server/CMakeLists.txt).

For every manifest that starts setup-planner-server -- the Dockerfile's CMD, docker/compose.yaml's
command, docker/k8s.yaml's args and each setup-planner-server command line in docs/DEPLOY.md --
the server is started with exactly those arguments (only the ports of --listen and --probe-listen
become 0, so parallel tests never collide, and the TLS and token files the manifest names become
files made here: a CA and a certificate for 127.0.0.1 by openssl, a token file), once as written
and once with every `--flag V` rewritten to `--flag=V`. Each run must print the flag values the
manifest asked for, answer health SERVING (over TLS when the manifest turns it on, and in
plaintext on its probe port) and exit 0 within the grace period after SIGTERM. The orchestration settings around the server are
checked against its arguments: ports and probes name the listening port and the service,
terminationGracePeriodSeconds / stop_grace_period exceed --shutdown-grace-seconds, resources are set.
"""
import argparse
import hashlib
import json
import os
import re
import shlex
import signal
import socket
import subprocess
import sys
import tempfile
import unittest

import yaml

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from test_certificates import issue, make_ca  # noqa: E402

ARGS = None
SERVICE = "setupplanner.v1.SetupPlanner"


def repo(*parts):
    return os.path.join(ARGS.source, *parts)


def dockerfile_instruction(name):
    """The JSON-array form of the last `name` instruction of docker/Dockerfile."""
    value = None
    with open(repo("docker", "Dockerfile")) as f:
        for line in f:
            if line.startswith(name + " "):
                value = line[len(name) + 1:].strip()
    return value


def dockerfile_cmd():
    return json.loads(dockerfile_instruction("CMD"))


def compose():
    with open(repo("docker", "compose.yaml")) as f:
        return yaml.safe_load(f)["services"]["setup-planner"]


def k8s_documents():
    with open(repo("docker", "k8s.yaml")) as f:
        return [d for d in yaml.safe_load_all(f) if d]


def k8s_deployment():
    return next(d for d in k8s_documents() if d["kind"] == "Deployment")


def deploy_md_commands():
    """Argument lists of every setup-planner-server command line in the sh blocks of DEPLOY.md."""
    commands = []
    in_block = False
    pending = ""
    with open(repo("docs", "DEPLOY.md")) as f:
        for line in f:
            if line.startswith("```"):
                in_block = line.strip() == "```sh"
                continue
            if not in_block:
                continue
            line = pending + line.split("#")[0].strip()
            if line.endswith("\\"):
                pending = line[:-1] + " "
                continue
            pending = ""
            words = shlex.split(line)
            if words and os.path.basename(words[0]) == "setup-planner-server":
                commands.append(words[1:])
    return commands


def flag_values(args):
    """{name with hyphens: value} of `--name V` / `--name=V` arguments (the last one wins)."""
    values = {}
    i = 0
    while i < len(args):
        arg = args[i]
        if "=" in arg:
            name, value = arg[2:].split("=", 1)
            i += 1
        else:
            name, value = arg[2:], args[i + 1]
            i += 2
        values[name.replace("_", "-")] = value
    return values


def equals_form(args):
    """The same arguments with every `--flag V` written `--flag=V`."""
    out = []
    i = 0
    while i < len(args):
        if "=" in args[i]:
            out.append(args[i])
            i += 1
        else:
            out.append(f"{args[i]}={args[i + 1]}")
            i += 2
    return out


PORT_FLAGS = ("--listen", "--probe-listen")
FILE_FLAGS = ("--tls-cert", "--tls-key", "--tls-client-ca", "--auth-tokens")


class LocalFiles:
    """What the manifests' TLS and token paths hold in a deployment, made here: a CA, a server
    certificate for 127.0.0.1 and a client certificate signed by it, and a token file with one
    hashed token."""

    def __init__(self):
        self.folder = tempfile.TemporaryDirectory(prefix="sp-manifest-")
        d = self.folder.name
        ca = make_ca(d, "ca")
        self.ca = ca[0]
        server = issue(d, ca, "server", True)
        self.client = list(issue(d, ca, "probe", False))
        with open(os.path.join(d, "tokens"), "w") as f:
            f.write(f"manifest {hashlib.sha256(b'manifest-token').hexdigest()} plan\n")
        self.files = {"--tls-cert": server[0], "--tls-key": server[1], "--tls-client-ca": self.ca,
                      "--auth-tokens": os.path.join(d, "tokens")}


LOCAL = None


def local_args(args):
    """`args` with the port of --listen and --probe-listen replaced by 0 and the TLS and token files
    by LOCAL's."""
    out = []
    for i, arg in enumerate(args):
        name, eq, value = arg.partition("=")
        if not eq:
            # `--flag V`: V is rewritten on its own, the flag's name stays.
            name, value = (args[i - 1], arg) if i > 0 and args[i - 1] in PORT_FLAGS + FILE_FLAGS else ("", arg)
        if name in PORT_FLAGS:
            value = re.sub(r":\d+$", ":0", value)
        elif name in FILE_FLAGS:
            value = LOCAL.files[name]
        else:
            out.append(arg)
            continue
        out.append(f"{name}={value}" if eq else value)
    return out


def probe_port(args):
    """The --probe-listen port, or None."""
    value = flag_values(args).get("probe-listen")
    return int(value.rsplit(":", 1)[1]) if value else None


def listen_port(args):
    return int(flag_values(args).get("listen", "0.0.0.0:50051").rsplit(":", 1)[1])


def grace_seconds(args):
    return float(flag_values(args).get("shutdown-grace-seconds", "10"))


def seconds(duration):
    """Compose durations such as '30s', '1m30s'."""
    total = 0.0
    for amount, unit in re.findall(r"([\d.]+)(ms|s|m|h)", duration):
        total += float(amount) * {"ms": 0.001, "s": 1, "m": 60, "h": 3600}[unit]
    return total


class ManifestTest(unittest.TestCase):
    def start(self, args):
        """Runs the server with `args`; returns (process, startup line and, with TLS or tokens,
        the line after it)."""
        proc = subprocess.Popen([ARGS.server] + args, stderr=subprocess.PIPE, text=True)
        line = ""
        for line in proc.stderr:
            if "listening on port" in line or "ERROR" in line:
                break
        if "listening on port" in line and any(a.startswith(("--tls-cert", "--auth-tokens")) for a in args):
            line += proc.stderr.readline()
        if "listening on port" not in line:
            proc.kill()
            rest = proc.stderr.read()
            proc.stderr.close()
            proc.wait()
            self.fail(f"setup-planner-server {' '.join(args)} did not start: {line}{rest}")
        return proc, line

    def check_runs(self, manifest, args):
        expected = flag_values(args)
        for form in (args, equals_form(args)):
            with self.subTest(manifest=manifest, args=" ".join(form)):
                proc, line = self.start(local_args(form))
                try:
                    port = int(re.search(r"listening on port (\d+)", line).group(1))
                    # The startup line reports what the flags set: a flag parsed but ignored fails here.
                    reported = {
                        "max-message-mb": r"max message (\d+) MiB",
                        "max-upload-mb": r"max upload (\d+) MiB",
                        "max-concurrent": r"max concurrent (\d+)",
                        "max-concurrent-per-client": r"\((\d+) per client\)",
                        "max-faces": r"max faces (\d+)",
                        "shutdown-grace-seconds": r"shutdown grace ([\d.]+) s",
                        "step-timeout": r"step timeout ([\d.]+) s",
                        "step-memory-mb": r"step memory (\d+) MiB",
                    }
                    for flag, pattern in reported.items():
                        if flag in expected:
                            value = re.search(pattern, line).group(1)
                            wanted = float(expected[flag])
                            if flag == "max-concurrent-per-client" and wanted == 0:
                                wanted = (int(expected.get("max-concurrent", "8")) + 1) // 2  # 0: half, rounded up
                            self.assertEqual(float(value), wanted, f"{flag} in: {line}")
                    tls = ["--tls-ca", LOCAL.ca] if "tls-cert" in expected else []
                    if "tls-client-ca" in expected:
                        tls += ["--tls-cert", LOCAL.client[0], "--tls-key", LOCAL.client[1]]
                    servers = [[f"127.0.0.1:{port}", *tls]]
                    if "probe-listen" in expected:
                        probe = int(re.search(r"probe port (\d+)", line).group(1))
                        servers.append([f"127.0.0.1:{probe}"])  # plaintext
                    for server in servers:
                        for service in ("", SERVICE):
                            command = [ARGS.client, "health", "--server", *server, "--timeout", "10"]
                            if service:
                                command += ["--service", service]
                            health = subprocess.run(command, capture_output=True, text=True, timeout=60)
                            self.assertEqual(health.returncode, 0, health.stdout + health.stderr)
                            self.assertIn("SERVING", health.stdout)
                finally:
                    proc.send_signal(signal.SIGTERM)
                    # The drain ends by itself: stderr closes and the process exits 0. The
                    # timeout only keeps a server that never exits from hanging the test.
                    rest = proc.stderr.read()
                    proc.stderr.close()
                    code = proc.wait(timeout=grace_seconds(args) + 30)
                self.assertEqual(code, 0, rest)
                self.assertRegex(rest, r"SIGTERM received, shutting down\n(.*\n)*setup-planner-server: stopped\n")
                # Nothing is left listening on the port it served.
                with self.assertRaises(OSError):
                    socket.create_connection(("127.0.0.1", port), timeout=5).close()

    def test_dockerfile_cmd_starts_the_server(self):
        self.assertEqual(json.loads(dockerfile_instruction("ENTRYPOINT")), ["setup-planner-server"])
        self.assertEqual(dockerfile_instruction("USER"), "10001")
        args = dockerfile_cmd()
        self.assertEqual(int(dockerfile_instruction("EXPOSE")), listen_port(args))
        with open(repo("docker", "Dockerfile")) as f:
            healthcheck = f.read().split("HEALTHCHECK", 1)[1].split("\n\n", 1)[0]
        self.assertIn(f"127.0.0.1:{listen_port(args)}", healthcheck)
        self.check_runs("Dockerfile CMD", args)

    def test_compose_command_starts_the_server(self):
        service = compose()
        args = service["command"]
        port = listen_port(args)
        self.assertTrue(any(str(p).endswith(f":{port}") for p in service["ports"]), service["ports"])
        self.assertGreater(seconds(service["stop_grace_period"]), grace_seconds(args))
        # Health in plaintext on the probe port when TLS is on (the image's own check speaks none).
        if "tls-cert" in flag_values(args):
            self.assertIn(f"127.0.0.1:{probe_port(args)}", service["healthcheck"]["test"])
            for name in ("server.crt", "server.key", "tokens"):
                self.assertIn(f"/run/secrets/{name}", args)
        limits = service["deploy"]["resources"]["limits"]
        self.assertTrue(limits.get("cpus") and limits.get("memory"), limits)
        self.check_runs("docker/compose.yaml", args)

    def test_k8s_args_start_the_server(self):
        pod = k8s_deployment()["spec"]["template"]["spec"]
        self.assertEqual(pod["securityContext"]["runAsUser"], 10001)
        container = pod["containers"][0]
        args = container["args"]
        port = listen_port(args)
        ports = {p["name"]: p["containerPort"] for p in container["ports"]}
        self.assertEqual(ports["grpc"], port)
        # The kubelet's gRPC probe speaks no TLS: with TLS on it calls the plaintext probe port.
        probed = probe_port(args) if "tls-cert" in flag_values(args) else port
        if probed != port:
            self.assertEqual(ports["probe"], probed)
        self.assertEqual(container["readinessProbe"]["grpc"]["port"], probed)
        self.assertEqual(container["readinessProbe"]["grpc"]["service"], SERVICE)
        self.assertEqual(container["livenessProbe"]["grpc"]["port"], probed)
        mounts = {m["mountPath"] for m in container.get("volumeMounts", [])}
        for flag in FILE_FLAGS:
            if flag[2:] in flag_values(args):
                self.assertIn(os.path.dirname(flag_values(args)[flag[2:]]), mounts, flag)
        self.assertGreater(pod["terminationGracePeriodSeconds"], grace_seconds(args))
        for kind in ("requests", "limits"):
            self.assertTrue(container["resources"][kind].get("cpu") and container["resources"][kind].get("memory"))
        services = [d for d in k8s_documents() if d["kind"] == "Service"]
        self.assertGreaterEqual(len(services), 1)
        for s in services:
            self.assertEqual(s["spec"]["selector"], k8s_deployment()["spec"]["selector"]["matchLabels"])
            for p in s["spec"]["ports"]:
                self.assertIn(p["targetPort"], (port, "grpc"))  # never the plaintext probe port
        self.check_runs("docker/k8s.yaml", args)

    def test_deploy_md_command_lines_start_the_server(self):
        commands = deploy_md_commands()
        self.assertGreaterEqual(len(commands), 2, "DEPLOY.md shows the plain and the full command line")
        for i, args in enumerate(commands):
            self.check_runs(f"docs/DEPLOY.md command {i + 1}", args)

    def test_unknown_flag_still_fails(self):
        proc = subprocess.run([ARGS.server, "--listen", "127.0.0.1:0", "--no-such-flag", "1"], capture_output=True,
                              text=True, timeout=60)
        self.assertNotEqual(proc.returncode, 0)
        self.assertIn("no_such_flag", proc.stderr)


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--server", required=True)
    parser.add_argument("--client", required=True)
    parser.add_argument("--source", required=True)
    ARGS, rest = parser.parse_known_args()
    LOCAL = LocalFiles()
    unittest.main(argv=[sys.argv[0]] + rest)
