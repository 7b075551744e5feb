#!/usr/bin/python3
"""The real binaries and examples/python_client.py against a TLS server that needs tokens. Run by CTest.

Certificates are made at test time with the openssl command line. On 127.0.0.1: the CLI's
`plan --server --tls-ca --token-file` and `health`, the Python example with --tls-ca / --token-file
and with a client certificate under mutual TLS, the refusals (plaintext, no token), the request
log (names the token, never prints it), and the server's one warning for a plaintext address
outside loopback (checked on an address the server cannot bind, so nothing ever listens beyond
loopback).
"""
import argparse
import hashlib
import os
import re
import subprocess
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from loopback_server import LoopbackServer  # noqa: E402
from test_certificates import issue, make_ca  # noqa: E402

ARGS = None
PART = "block_featuretype.stl"
TOKEN = "shop-floor-token-7d1c0e"
# TEST-NET-1 (RFC 5737): never an address of this machine, so binding it fails.
UNBINDABLE = "192.0.2.1:0"


class SecureServerTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.folder = tempfile.TemporaryDirectory(prefix="sp-tls-")
        d = cls.folder.name
        cls.ca = make_ca(d, "ca")
        cls.server_cert = issue(d, cls.ca, "server", True)
        cls.tokens = os.path.join(d, "tokens")
        with open(cls.tokens, "w") as f:
            f.write(f"cam-office {hashlib.sha256(TOKEN.encode()).hexdigest()} plan\n")
        cls.token_file = os.path.join(d, "my.token")
        with open(cls.token_file, "w") as f:
            f.write(TOKEN + "\n")
        cls.server = LoopbackServer(ARGS.server, "--tls-cert", cls.server_cert[0], "--tls-key", cls.server_cert[1],
                                    "--auth-tokens", cls.tokens)
        cls.address = cls.server.address
        cls.part = os.path.join(ARGS.source, "examples", PART)

    @classmethod
    def tearDownClass(cls):
        if cls.server.proc.poll() is None:
            cls.server.stop()
        cls.folder.cleanup()

    def example(self, *extra, address=None):
        return subprocess.run(
            ["/usr/bin/python3", os.path.join(ARGS.source, "examples", "python_client.py"), self.part,
             "--server", address or self.address, "--tool-radius", "0.5", "--weld-tolerance", "1e-6", *extra],
            capture_output=True, text=True, timeout=600)

    def cli(self, *args):
        return subprocess.run([ARGS.client, *args], capture_output=True, text=True, timeout=600)

    def test_cli_plans_with_ca_and_token_and_health_needs_no_token(self):
        run = self.cli("plan", self.part, "--tool-radius", "0.5", "--weld-tolerance", "1e-6", "--json", "-",
                       "--server", self.address, "--tls-ca", self.ca[0], "--token-file", self.token_file)
        self.assertEqual(run.returncode, 0, run.stderr)
        self.assertIn("face_setup", run.stdout)
        health = self.cli("health", "--server", self.address, "--tls-ca", self.ca[0])
        self.assertEqual((health.returncode, health.stdout.strip()), (0, "SERVING"), health.stderr)

    def test_cli_without_token_or_tls_is_refused_with_the_reason(self):
        run = self.cli("plan", self.part, "--tool-radius", "0.5", "--server", self.address, "--tls-ca", self.ca[0])
        self.assertEqual(run.returncode, 1)
        self.assertIn("needs a token", run.stderr)
        plaintext = self.cli("plan", self.part, "--tool-radius", "0.5", "--server", self.address,
                             "--token-file", self.token_file, "--timeout", "30")
        self.assertEqual(plaintext.returncode, 1)
        self.assertIn(self.address, plaintext.stderr)
        usage = self.cli("plan", self.part, "--tool-radius", "0.5", "--tls-ca", self.ca[0])
        self.assertEqual(usage.returncode, 2)
        self.assertIn("--tls-ca needs --server", usage.stderr)

    def test_python_example_with_ca_and_token(self):
        run = self.example("--tls-ca", self.ca[0], "--token-file", self.token_file)
        self.assertEqual(run.returncode, 0, run.stderr)
        self.assertIn(f"{PART}: 3476 faces", run.stdout)
        no_token = self.example("--tls-ca", self.ca[0])
        self.assertEqual(no_token.returncode, 1)
        self.assertIn("UNAUTHENTICATED", no_token.stderr)
        plaintext = self.example("--token-file", self.token_file, "--timeout", "30")
        self.assertEqual(plaintext.returncode, 1)
        self.assertIn("UNAVAILABLE", plaintext.stderr)

    def test_python_example_with_a_client_certificate_under_mutual_tls(self):
        d = self.folder.name
        client_ca = make_ca(d, "client-ca")
        client = issue(d, client_ca, "cell-7", False)
        server = LoopbackServer(ARGS.server, "--tls-cert", self.server_cert[0], "--tls-key", self.server_cert[1],
                                "--tls-client-ca", client_ca[0])
        try:
            run = self.example("--tls-ca", self.ca[0], "--tls-cert", client[0], "--tls-key", client[1],
                               address=server.address)
            self.assertEqual(run.returncode, 0, run.stderr)
            refused = self.example("--tls-ca", self.ca[0], "--timeout", "30", address=server.address)
            self.assertEqual(refused.returncode, 1)
            self.assertIn("UNAVAILABLE", refused.stderr)
        finally:
            _, log = server.stop()
        self.assertRegex(log, r"UploadPlan peer=\S+ bytes=\d+ faces=3476 status=OK ms=\S+ client=cert:\S*cell-7")

    def test_zz_log_names_the_token_and_never_prints_it(self):
        # Runs last (unittest sorts by name): stopping the server reads its whole log.
        self.assertEqual(self.example("--tls-ca", self.ca[0], "--token-file", self.token_file).returncode, 0)
        code, log = self.server.stop()
        self.assertEqual(code, 0)
        self.assertRegex(log, r"UploadPlan peer=\S+ bytes=\d+ faces=3476 status=OK ms=\S+ client=token:cam-office")
        self.assertIn("status=UNAUTHENTICATED", log)
        self.assertNotIn(TOKEN, log)


class ListenWarningTest(unittest.TestCase):
    def start(self, *flags):
        return subprocess.run([ARGS.server, *flags], capture_output=True, text=True, timeout=60)

    def test_plaintext_beyond_loopback_warns_once_and_tls_does_not(self):
        plaintext = self.start("--listen", UNBINDABLE)
        self.assertNotEqual(plaintext.returncode, 0)  # nothing listens there
        self.assertEqual(len(re.findall("WARNING", plaintext.stderr)), 1, plaintext.stderr)
        self.assertIn(f"listening on {UNBINDABLE} without TLS", plaintext.stderr)
        with tempfile.TemporaryDirectory(prefix="sp-tls-") as d:
            cert = issue(d, make_ca(d, "ca"), "server", True)
            secure = self.start("--listen", UNBINDABLE, "--tls-cert", cert[0], "--tls-key", cert[1])
        self.assertNotEqual(secure.returncode, 0)
        self.assertNotIn("WARNING", secure.stderr)

    def test_the_default_listen_address_is_loopback(self):
        usage = subprocess.run([ARGS.server, "--helpfull"], capture_output=True, text=True, timeout=60)
        text = usage.stdout + usage.stderr
        listen = text[text.index("--listen ("):]
        self.assertEqual(re.search(r'default: "([^"]*)"', listen).group(1), "127.0.0.1:50051")

    def test_a_bad_tls_file_is_a_usage_error_naming_the_flag(self):
        with tempfile.NamedTemporaryFile("w", suffix=".pem") as empty:
            run = self.start("--listen", "127.0.0.1:0", "--tls-cert", empty.name, "--tls-key", empty.name)
        self.assertEqual(run.returncode, 2)
        self.assertIn("--tls-cert:", run.stderr)


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--server", required=True)
    parser.add_argument("--client", required=True)
    parser.add_argument("--source", required=True)
    ARGS, rest = parser.parse_known_args()
    unittest.main(argv=[sys.argv[0]] + rest)
