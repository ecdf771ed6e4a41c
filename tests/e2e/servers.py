"""Real quadify-server processes on free loopback ports for the Python end-to-end tests; always stopped."""
import contextlib
import os
import re
import signal
import socket
import subprocess
import time


class Server:
    """One quadify-server on 127.0.0.1:0; its stderr (the request log) goes to LOG."""

    def __init__(self, binary, log, *flags, listen="127.0.0.1:0"):
        """LISTEN None: FLAGS give --listen themselves (with port 0)."""
        self.log = log
        self._out = open(log + ".out", "w+")
        self._err = open(log, "w")
        listen_flags = ["--listen", listen] if listen is not None else []
        self.process = subprocess.Popen([binary, *listen_flags, *flags], stdout=self._out, stderr=self._err)
        self.port = None
        deadline = time.monotonic() + 60  # a hang bound: a sanitized warm-up on a loaded machine is slow
        while self.port is None:
            self._out.seek(0)
            found = re.search(r"^quadify-server listening on port (\d+)$", self._out.read(), re.M)
            if found:
                self.port = int(found.group(1))
            elif self.process.poll() is not None or time.monotonic() > deadline:
                self.stop()
                raise RuntimeError(f"quadify-server did not start; its log: {open(log).read()[-2000:]}")
            else:
                time.sleep(0.02)
        self.address = f"127.0.0.1:{self.port}"

    def log_text(self):
        with open(self.log) as log:
            return log.read()

    def kill(self):
        """SIGKILL: no draining, connections reset."""
        self.process.send_signal(signal.SIGKILL)
        self.process.wait(timeout=10)

    def stop(self):
        if self.process.poll() is None:
            self.process.send_signal(signal.SIGTERM)
            try:
                self.process.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait(timeout=10)
        self._out.close()
        self._err.close()


@contextlib.contextmanager
def servers(binary, work, count, *flags):
    """COUNT servers, logs in WORK/server-K.log; all stopped on leaving."""
    started = []
    try:
        for k in range(count):
            started.append(Server(binary, os.path.join(work, f"server-{k}.log"), *flags))
        yield started
    finally:
        for server in started:
            server.stop()


def free_port():
    """A loopback port nothing listens on (bound and released)."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def request_lines(log_text):
    """The server's one line per finished Convert request."""
    return re.findall(r"convert id=(\d+) peer=\S+ triangles_in=.* status=(\w+)", log_text)
