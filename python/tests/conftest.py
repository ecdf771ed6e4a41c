"""Fixtures: real quadify-server processes on free loopback ports, the real CLI, the shared test meshes.

ctest sets QUADIFY_SERVER_BIN, QUADIFY_CLI_BIN and QUADIFY_TEST_DATA (python/CMakeLists.txt); run by hand:
    PYTHONPATH=build/python:python QUADIFY_SERVER_BIN=build/server/quadify-server \
    QUADIFY_CLI_BIN=build/client/quadify QUADIFY_TEST_DATA=tests/data /usr/bin/python3 -m pytest python/tests
"""

import os
import re
import signal
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest

import quadify

# The client's defaults from the environment, as the CLI's; the tests say what they mean instead.
for _variable in ("QUADIFY_SERVER", "QUADIFY_TLS_CA", "QUADIFY_TLS_CERT", "QUADIFY_TLS_KEY", "QUADIFY_TOKEN"):
    os.environ.pop(_variable, None)

_PORT_LINE = re.compile(rb"^quadify-server listening on port (\d+)$", re.MULTILINE)


class Server:
    """One quadify-server on 127.0.0.1, port 0 (two workers unless `flags` say otherwise); its stderr (the
    request log) goes to `log_path`."""

    def __init__(self, binary, work_dir, *flags):
        self.log_path = work_dir / f"server-{id(self)}.err"
        self._out_path = work_dir / f"server-{id(self)}.out"
        with open(self._out_path, "wb") as out, open(self.log_path, "wb") as err:
            threads = [] if "--threads" in flags else ["--threads", "2"]
            self.process = subprocess.Popen([binary, "--listen", "127.0.0.1:0", *threads, *flags],
                                            stdout=out, stderr=err)
        # A bound against a hang, not a speed figure: the warm-up (--prefault-mb) of a sanitized build on a loaded
        # machine has taken over 10 s.
        deadline = time.monotonic() + 60
        while True:
            match = _PORT_LINE.search(self._out_path.read_bytes())
            if match:
                self.port = int(match.group(1))
                break
            if self.process.poll() is not None:
                raise RuntimeError(f"quadify-server exited before listening: {self.log()}")
            if time.monotonic() > deadline:
                self.stop()
                raise RuntimeError("quadify-server did not print its port within 60 s")
            time.sleep(0.02)
        self.address = f"127.0.0.1:{self.port}"

    def log(self):
        return self.log_path.read_text(errors="replace")

    def finished_requests(self):
        """How many Convert calls this server has logged as finished (any status)."""
        return len(re.findall(r"^.*\bconvert id=\d+ peer=", self.log(), re.MULTILINE))

    def settled_finished_requests(self, quiet=0.3, timeout=10):
        """finished_requests once the log has not grown for `quiet` seconds: a call's line is written after its reply
        reaches the client, so a count read at once can miss the last call of the test before."""
        deadline = time.monotonic() + timeout
        size = -1
        while time.monotonic() < deadline:
            now = self.log_path.stat().st_size
            if now == size:
                break
            size = now
            time.sleep(quiet)
        return self.finished_requests()

    def started_requests(self):
        """Calls it has begun converting (logged at --log-level debug only)."""
        return len(re.findall(r"\bconvert id=\d+ started\b", self.log()))

    def kill(self):
        self.process.send_signal(signal.SIGKILL)
        self.process.wait(timeout=10)

    def stop(self):
        self.terminate()
        self.wait()

    def terminate(self):
        if self.process.poll() is None:
            self.process.terminate()

    def wait(self, timeout=3.0):
        """Waits for the process to exit after terminate() (SIGTERM drains the calls in flight, then closes idle
        connections), killing it after `timeout` seconds."""
        try:
            self.process.wait(timeout=max(timeout, 0))
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait(timeout=10)


def _required_path(variable):
    value = os.environ.get(variable)
    if not value:
        pytest.exit(f"{variable} is not set (ctest sets it; see python/tests/conftest.py)", returncode=2)
    return Path(value)


@pytest.fixture(scope="session")
def work_dir(tmp_path_factory):
    return tmp_path_factory.mktemp("quadify")


@pytest.fixture(scope="session")
def start_server(work_dir):
    """start_server(*flags) -> Server; every server started is stopped at the end of the session."""
    binary = _required_path("QUADIFY_SERVER_BIN")
    servers = []

    def start(*flags):
        servers.append(Server(binary, work_dir, *flags))
        return servers[-1]

    yield start
    for server in servers:  # all at once, and given 15 s in all to drain (twice the server's shutdown grace, and more)
        server.terminate()
    deadline = time.monotonic() + 15
    for server in servers:
        server.wait(deadline - time.monotonic())


@pytest.fixture(scope="session")
def server(start_server):
    return start_server()


@pytest.fixture(scope="session")
def client(server):
    with quadify.Client(server.address, timeout=60) as c:
        yield c


@pytest.fixture(scope="session")
def cli():
    return _required_path("QUADIFY_CLI_BIN")


@pytest.fixture(scope="session")
def data_dir():
    return _required_path("QUADIFY_TEST_DATA")


def grid_mesh(nx, ny, jitter=0.0, seed=1):
    """An nx × ny grid of unit squares over [0, nx] × [0, ny], each cut along the same diagonal, with interior
    points moved by up to `jitter` (seeded): (points (V, 2), triangles (T, 3))."""
    xs, ys = np.meshgrid(np.arange(nx + 1, dtype=float), np.arange(ny + 1, dtype=float))
    points = np.column_stack([xs.ravel(), ys.ravel()])
    if jitter:
        interior = (points[:, 0] > 0) & (points[:, 0] < nx) & (points[:, 1] > 0) & (points[:, 1] < ny)
        rng = np.random.default_rng(seed)
        points[interior] += rng.uniform(-jitter, jitter, (interior.sum(), 2))
    i, j = np.meshgrid(np.arange(nx), np.arange(ny))
    a = (j * (nx + 1) + i).ravel()
    b, c, d = a + 1, a + nx + 2, a + nx + 1
    triangles = np.concatenate([np.column_stack([a, b, c]), np.column_stack([a, c, d])])
    return points, triangles


def polygon_areas(points, polygons):
    """Signed areas (shoelace) of polygons given as (N, k) vertex indices; counter-clockwise is positive."""
    xy = np.asarray(points)[:, :2][np.asarray(polygons, dtype=np.int64)]
    x, y = xy[..., 0], xy[..., 1]
    return 0.5 * (x * np.roll(y, -1, axis=1) - np.roll(x, -1, axis=1) * y).sum(axis=1)
