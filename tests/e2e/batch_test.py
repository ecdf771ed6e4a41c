"""quadify convert-batch against a real server: report rows, exit codes, outputs equal to single converts.

usage: batch_test.py CASE SERVER_BIN CLIENT_BIN DATA_DIR WORK_DIR
"""
import csv
import json
import os
import pty
import shutil
import subprocess
import sys

from servers import free_port, servers

case, server_bin, client_bin, data, work = sys.argv[1:6]
work = os.path.join(work, "batch_" + case)
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
os.environ.pop("QUADIFY_SERVER", None)

# Three good meshes, one the reader rejects (line 4), one the server rejects (a zero-area triangle).
GOOD = [f"{data}/plate_hole.msh", f"{data}/l_shape.msh", f"{data}/annulus.msh"]
INPUTS = [GOOD[0], f"{data}/e2e/bad_syntax.obj", GOOD[1], f"{data}/e2e/zero_area.obj", GOOD[2]]
OPTIONS = ["--field", "uniform:30", "--pairing", "repair", "--smooth", "2", "--weight", "0.6"]


def run(*args, **kwargs):
    return subprocess.run([client_bin, *args], capture_output=True, text=True, timeout=120, **kwargs)


def stem(path):
    return os.path.splitext(os.path.basename(path))[0]


def read_report(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    assert rows[0] == ["file", "status", "quads", "triangles", "e_g", "e_d", "milliseconds", "error"], rows[0]
    return [dict(zip(rows[0], row)) for row in rows[1:]]


def report_and_outputs():
    with servers(server_bin, work, 1, "--threads", "2") as (server,):
        out = os.path.join(work, "out")
        batch = run("convert-batch", *INPUTS, "-o", out, "--jobs", "3", "--format", "obj", "--report",
                    f"{work}/report.csv", "--server", server.address, *OPTIONS)
        assert batch.returncode == 3, (batch.returncode, batch.stderr)
        rows = read_report(f"{work}/report.csv")
        assert [r["file"] for r in rows] == INPUTS, rows
        assert [r["status"] for r in rows] == ["ok", "bad_input", "ok", "bad_input", "ok"], rows
        assert "bad_syntax.obj:4" in rows[1]["error"], rows[1]
        assert "ZERO_AREA" in rows[3]["error"], rows[3]
        for row in rows:
            assert float(row["milliseconds"]) > 0, row
            assert (row["error"] == "") == (row["status"] == "ok"), row
        # one line per file when stderr is not a terminal: converted files on stdout, failures on stderr
        ok_lines = [line for line in batch.stdout.splitlines() if line.startswith("ok ")]
        assert len(ok_lines) == 3 and all(any(g in line for g in GOOD) for line in ok_lines), batch.stdout
        assert "bad_syntax.obj:4" in batch.stderr and "zero_area.obj" in batch.stderr, batch.stderr
        assert not os.path.exists(f"{out}/bad_syntax.obj") and not os.path.exists(f"{out}/zero_area.obj")

        # each good file as a single `quadify convert` with the same options: the same bytes, the same metrics
        for row in rows:
            if row["status"] != "ok":
                continue
            single = f"{work}/single_{stem(row['file'])}.obj"
            one = run("convert", row["file"], "-o", single, "--server", server.address, "--metrics-json",
                      f"{single}.json", *OPTIONS)
            assert one.returncode == 0, one.stderr
            with open(single, "rb") as a, open(f"{out}/{stem(row['file'])}.obj", "rb") as b:
                assert a.read() == b.read(), f"convert-batch's output of {row['file']} differs from convert's"
            with open(f"{single}.json") as f:
                metrics = json.load(f)
            assert int(row["quads"]) == metrics["quads"] and int(row["triangles"]) == metrics["triangles"], row
            assert abs(float(row["e_g"]) - metrics["e_g"]) <= 1e-5 * metrics["e_g"], (row, metrics["e_g"])
            assert abs(float(row["e_d"]) - metrics["e_d"]) <= 1e-5 * metrics["e_d"], (row, metrics["e_d"])


def progress_on_terminal():
    with servers(server_bin, work, 1, "--threads", "2") as (server,):
        leader, follower = pty.openpty()
        batch = subprocess.run([client_bin, "convert-batch", *INPUTS, "-o", f"{work}/out", "--server",
                                server.address], stdout=subprocess.PIPE, stderr=follower, timeout=120)
        os.close(follower)
        shown = b""
        while True:
            try:
                chunk = os.read(leader, 65536)
            except OSError:  # the pty's other end is closed
                break
            if not chunk:
                break
            shown += chunk
        os.close(leader)
        assert batch.returncode == 3, batch.returncode
        text = shown.decode()
        assert "\r" in text and "[" + "#" * 30 + "] 5/5 files, 2 failed" in text, repr(text)
        assert "bad_syntax.obj:4" in text, repr(text)
        assert b"ok " not in batch.stdout, batch.stdout  # the bar replaces the per-file lines


def usage_and_unreachable():
    square = f"{data}/e2e/square.obj"
    # two inputs that would write the same output file
    os.makedirs(f"{work}/other")
    shutil.copy(square, f"{work}/other/square.obj")
    same = run("convert-batch", square, f"{work}/other/square.obj", "-o", f"{work}/out")
    assert same.returncode == 2 and "would both be written" in same.stderr, same.stderr
    for bad in (["--format", "off"], ["--field", "spiral:1"], ["--jobs", "0"], ["--weight", "2"]):
        result = run("convert-batch", square, "-o", f"{work}/out", *bad)
        assert result.returncode == 2, (bad, result.returncode, result.stderr)
    report = run("convert-batch", square, "-o", f"{work}/out", "--report", f"{work}/no/such/dir/r.csv")
    assert report.returncode == 1 and "--report" in report.stderr, report.stderr
    # nothing listens: every file fails as unreachable, and the batch still reports each
    down = run("convert-batch", square, f"{data}/l_shape.msh", "-o", f"{work}/out", "--report", f"{work}/r.csv",
               "--server", f"127.0.0.1:{free_port()}")
    assert down.returncode == 3, (down.returncode, down.stderr)
    assert [r["status"] for r in read_report(f"{work}/r.csv")] == ["unreachable", "unreachable"]


def tls_and_token():
    """Every file's call carries the connection's TLS and token: accepted with them, refused without the token."""
    certificates = os.path.join(work, "certificates")
    subprocess.run(["bash", os.path.join(data, "..", "support", "make_test_certs.sh"), certificates], check=True)
    with open(f"{work}/tokens", "w") as f:
        f.write("batch-token\n")
    with servers(server_bin, work, 1, "--tls-cert", f"{certificates}/server.pem", "--tls-key",
                 f"{certificates}/server.key", "--auth-token-file", f"{work}/tokens") as (server,):
        address = f"localhost:{server.port}"
        tls = ["--server", address, "--tls-ca", f"{certificates}/ca.pem"]
        good = run("convert-batch", *GOOD, "-o", f"{work}/out", "--jobs", "2", "--token-file", f"{work}/tokens", *tls)
        assert good.returncode == 0, good.stderr
        assert all(os.path.getsize(f"{work}/out/{stem(g)}.msh") > 0 for g in GOOD)
        refused = run("convert-batch", *GOOD, "-o", f"{work}/out2", "--report", f"{work}/r.csv", *tls)
        assert refused.returncode == 3 and "bearer token" in refused.stderr, refused.stderr
        assert [r["status"] for r in read_report(f"{work}/r.csv")] == ["failed"] * len(GOOD)


{"report_and_outputs": report_and_outputs, "tls_and_token": tls_and_token, "progress_on_terminal": progress_on_terminal,
 "usage_and_unreachable": usage_and_unreachable}[case]()
print(f"batch_test {case}: ok")
