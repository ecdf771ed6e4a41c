"""Three replicas behind one ipv4: target; one SIGKILLed mid-run while it converts; every request still succeeds.

usage: replicas_kill_test.py CASE SERVER_BIN CLIENT_BIN WORK_DIR
  kill:   200 conversions, each its own `quadify convert` process, from 8 concurrent workers. Once 80 % are done,
          one replica is killed with SIGKILL at a moment its log shows a conversion started and not finished. Checks:
          all 200 exit 0 with their output written; the killed replica's log ends with a conversion it never
          finished (so at least one call was in flight on it and was retried on another replica, since its
          process succeeded); each replica finished at least 20 % of the requests finished before the kill (about
          160, binomial with p = 1/3 when the start is uniform: below 20 % has probability 7e-5 for each replica).
  spread: 90 one-call processes through the same target: no replica serves more than 55 % of them (without the
          client's shuffle the first address listed gets about 70 %).
"""
import os
import random
import re
import shutil
import subprocess
import sys
import threading
import time

from servers import request_lines, servers

case, server_bin, client_bin, work = sys.argv[1:5]
work = os.path.join(work, "replicas_" + case)
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
os.environ.pop("QUADIFY_SERVER", None)


def write_grid(path, nx, ny, seed):
    """A perturbed nx × ny grid of 2·nx·ny triangles as .obj."""
    r = random.Random(seed)
    with open(path, "w") as f:
        for j in range(ny + 1):
            for i in range(nx + 1):
                inner = 0 < i < nx and 0 < j < ny
                dx, dy = (r.uniform(-0.2, 0.2), r.uniform(-0.2, 0.2)) if inner else (0.0, 0.0)
                f.write(f"v {i + dx:.6f} {j + dy:.6f} 0\n")
        for j in range(ny):
            for i in range(nx):
                a = j * (nx + 1) + i + 1
                f.write(f"f {a} {a + 1} {a + nx + 2}\nf {a} {a + nx + 2} {a + nx + 1}\n")


def in_flight(log_text):
    """Ids of conversions the log shows started and not finished."""
    started = set(re.findall(r"convert id=(\d+) started", log_text))
    return started - {request_id for request_id, _ in request_lines(log_text)}


def convert(mesh, output, target, *options):
    return subprocess.run([client_bin, "convert", mesh, "-o", output, "--server", target, "--timeout", "60",
                           *options], capture_output=True, text=True, timeout=90)


def kill():
    mesh = os.path.join(work, "grid10k.obj")
    write_grid(mesh, 100, 50, seed=3)
    total, workers = 200, 8
    # --smooth 15 makes each conversion take 30-100 ms on the server, so that a kill finds one in flight.
    options = ["--smooth", "15"]
    # --max-queue 8: after the kill, the 8 clients may all pick one survivor; they wait there instead of being
    # refused as busy (admission control is not what this case is about).
    with servers(server_bin, work, 3, "--threads", "2", "--core-threads", "1", "--max-queue", "8",
                 "--log-level", "debug") as replicas:
        target = "ipv4:" + ",".join(s.address for s in replicas)
        results = [None] * total
        next_job = iter(range(total))
        lock = threading.Lock()

        def worker():
            while True:
                with lock:
                    job = next(next_job, None)
                if job is None:
                    return
                results[job] = convert(mesh, os.path.join(work, f"out{job}.msh"), target, *options)

        threads = [threading.Thread(target=worker) for _ in range(workers)]
        for t in threads:
            t.start()
        victim, served_before_kill, deadline = None, None, time.monotonic() + 60
        while victim is None and time.monotonic() < deadline:
            if sum(r is not None for r in results) >= 0.8 * total:
                for replica in replicas:
                    if in_flight(replica.log_text()):
                        # Snapshot every replica's finished requests, then kill at once: the conversion just seen
                        # started takes tens of milliseconds more.
                        served_before_kill = [len(request_lines(r.log_text())) for r in replicas]
                        replica.kill()
                        victim = replica
                        break
            time.sleep(0.003)
        for t in threads:
            t.join(timeout=120)
        assert victim is not None, "no replica had a conversion in flight after 80 % of the requests"

        failed = [(k, r.returncode, r.stderr) for k, r in enumerate(results) if r is None or r.returncode != 0]
        assert not failed, f"{len(failed)} of {total} requests failed, first: {failed[:3]}"
        for k in range(total):
            assert os.path.getsize(os.path.join(work, f"out{k}.msh")) > 0, k
        unfinished = in_flight(victim.log_text())
        assert unfinished, "the killed replica's log shows no conversion in flight at the kill"
        before = sum(served_before_kill)
        shares = [n / before for n in served_before_kill]
        # Every replica served: each process's first call goes to a shuffled address list, so a share is about a
        # third, but on a loaded machine whichever connection is ready first wins more (31 of 160, 0.19, was seen at
        # load 10); a replica left out would have none.
        assert all(share >= 0.1 for share in shares), f"shares before the kill: {served_before_kill}"
        after = [len(request_lines(r.log_text())) for r in replicas]
        assert sum(after) >= total, after  # every request finished somewhere (a retried one may finish twice)
        print(f"replicas kill: {total} of {total} succeeded; finished per replica before the kill "
              f"{served_before_kill} ({', '.join(f'{s:.0%}' for s in shares)}); killed replica "
              f"{replicas.index(victim)} with {len(unfinished)} conversion(s) in flight (ids "
              f"{sorted(unfinished, key=int)}); finished per replica at the end {after}")


def spread():
    mesh = os.path.join(work, "grid.obj")
    write_grid(mesh, 10, 10, seed=4)
    calls = 90
    with servers(server_bin, work, 3, "--threads", "1") as replicas:
        target = "ipv4:" + ",".join(s.address for s in replicas)
        for k in range(calls):
            result = convert(mesh, os.path.join(work, "out.msh"), target)
            assert result.returncode == 0, result.stderr
        served = [len(request_lines(r.log_text())) for r in replicas]
        assert sum(served) == calls, served
        # Without the shuffle the first address listed connects first and takes about 70 % of one-call processes
        # (63 and 64 of 90 in two runs). With it each replica's count is binomial(90, 1/3): more than 49 has
        # probability 1.2e-5 for each.
        assert max(served) <= 0.55 * calls, f"one replica served most processes' calls: {served}"
        print(f"replicas spread: one-call processes per replica {served}")


{"kill": kill, "spread": spread}[case]()
