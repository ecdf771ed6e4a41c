"""Checks a `quadify bench --json` report: its counts add up every way they are tallied, every request class that was
asked for appears with the status it should provoke, and no status was unexpected.
usage: check_bench.py REPORT.json MALFORMED_VARIANTS"""
import json
import sys

report = json.load(open(sys.argv[1]))
variants = int(sys.argv[2])
problems = []


def check(ok, what):
    if not ok:
        problems.append(what)


requests = report["requests"]
classes = report["classes"]
check(requests > 0, "no requests")
check(sum(report["status_counts"].values()) == requests, "status counts do not add up to the requests")
check(sum(c["requests"] for c in classes.values()) == requests, "class counts do not add up to the requests")
for name, c in classes.items():
    tallied = sum(c["expected"].values()) + sum(c["unexpected"].values())
    check(tallied == c["requests"], f"{name}: expected + unexpected != its requests")
check(report["expected"] + report["unexpected"] == requests, "expected + unexpected != requests")
check(report["unexpected"] == 0, f"unexpected statuses: {report['unexpected_examples']}")
check(sum(report["malformed_sent"].values()) == classes["malformed"]["requests"], "malformed variants do not add up")
# The variants take turns (quadify bench), so n malformed requests cover min(n, variants) of them.
check(len(report["malformed_sent"]) == min(variants, classes["malformed"]["requests"]),
      f"the malformed variants did not take turns: {report['malformed_sent']}")
# Each class drew the status it is there to provoke.
check(classes["valid"]["expected"].get("OK", 0) > 0, "no valid request converted")
check(classes["malformed"]["expected"].get("INVALID_ARGUMENT", 0) > 0, "no malformed request refused")
check(classes["deadline"]["expected"].get("DEADLINE_EXCEEDED", 0) > 0, "no deadline exceeded")
check(classes["cancel"]["expected"].get("CANCELLED", 0) > 0, "no call cancelled")
# Conversions are the valid requests answered OK, and the latency figures are over them.
check(report["conversions"] == classes["valid"]["expected"].get("OK", 0), "conversions != valid OK")
check(report["latency_ms"]["count"] == report["conversions"], "latency count != conversions")
check(sum(m["latency_ms"]["count"] for m in report["meshes"]) == report["conversions"], "per-mesh counts")
lat = report["latency_ms"]
check(0 < lat["p50"] <= lat["p95"] <= lat["p99"] <= lat["max"], f"percentiles out of order: {lat}")

for problem in problems:
    print("check_bench:", problem, file=sys.stderr)
sys.exit(1 if problems else 0)
