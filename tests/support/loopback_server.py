"""Starts a setup-planner-server on a free loopback port for the Python tests and stops it.

The server is started with --listen 127.0.0.1:0 and prints the port it bound; the tests read it
from the first lines of its stderr (the request log follows there, and stop() drains it so the
server never blocks writing it).
"""
import re
import signal
import subprocess


class LoopbackServer:
    def __init__(self, binary, *flags):
        self.proc = subprocess.Popen([binary, "--listen", "127.0.0.1:0", *flags], stderr=subprocess.PIPE, text=True)
        self.port = None
        for line in self.proc.stderr:
            m = re.search(r"listening on port (\d+)", line)
            if m:
                self.port = int(m.group(1))
                break
        if self.port is None:
            self.proc.kill()
            self.proc.wait()
            raise RuntimeError(f"{binary} did not start")
        self.address = f"127.0.0.1:{self.port}"

    def stop(self, timeout=60):
        """SIGTERM, then waits; returns (exit code, the rest of the log)."""
        self.proc.send_signal(signal.SIGTERM)
        log = self.proc.stderr.read()
        self.proc.stderr.close()
        return self.proc.wait(timeout=timeout), log
