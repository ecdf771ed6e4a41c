"""Targets with several replicas: shuffled address lists, round robin, and retries when a replica dies."""

import json
import random
import threading
import time
from concurrent.futures import ThreadPoolExecutor

import pytest

import quadify
from conftest import grid_mesh


def test_ipv4_lists_are_shuffled_and_other_targets_kept():
    target = "ipv4:127.0.0.1:1,127.0.0.1:2,127.0.0.1:3"
    firsts = {quadify.shuffled_target(target, random.Random(seed)).split(",")[0] for seed in range(40)}
    assert firsts == {"ipv4:127.0.0.1:1", "ipv4:127.0.0.1:2", "ipv4:127.0.0.1:3"}
    shuffled = quadify.shuffled_target(target, random.Random(1))
    assert sorted(shuffled.removeprefix("ipv4:").split(",")) == sorted(target.removeprefix("ipv4:").split(","))
    six = "ipv6:[::1]:1,[::1]:2"
    assert {quadify.shuffled_target(six, random.Random(s)) for s in range(20)} == {six, "ipv6:[::1]:2,[::1]:1"}
    for kept in ("dns:///quadify.example:50051", "127.0.0.1:50051", "ipv4:127.0.0.1:1", "unix:/tmp/q.sock"):
        assert quadify.shuffled_target(kept, random.Random(0)) == kept


def test_service_config_balances_and_retries_unavailable():
    config = json.loads(quadify.service_config())
    assert config["loadBalancingConfig"] == [{"round_robin": {}}]
    (method,) = config["methodConfig"]
    assert method["name"] == [{"service": "quadify.v1.MeshConverter"}, {"service": "grpc.health.v1.Health"}]
    policy = method["retryPolicy"]
    assert policy["maxAttempts"] == 4 and policy["retryableStatusCodes"] == ["UNAVAILABLE"]
    assert float(policy["initialBackoff"].rstrip("s")) > 0 and policy["backoffMultiplier"] > 1


@pytest.fixture(scope="module")
def replicas(start_server):
    servers = [start_server("--log-level", "debug") for _ in range(3)]
    return servers, "ipv4:" + ",".join(s.address for s in servers)


def _served(servers, before):
    return [s.finished_requests() - b for s, b in zip(servers, before)]


def test_one_client_spreads_its_calls_round_robin(replicas):
    servers, target = replicas
    with quadify.Client(target, timeout=60) as client:
        client.wait_ready()
        # Round robin picks among the connections that are ready: on a loaded machine one may still be connecting
        # when the first calls go, so they are counted from when every replica has answered one.
        warm = [s.finished_requests() for s in servers]
        for _ in range(100):
            if min(_served(servers, warm)) >= 1:
                break
            client.convert(*grid_mesh(4, 4))
        assert min(_served(servers, warm)) >= 1, _served(servers, warm)
        before = [s.finished_requests() for s in servers]
        for _ in range(30):
            client.convert(*grid_mesh(4, 4))
    served = _served(servers, before)
    assert sum(served) == 30 and min(served) >= 5, served  # pick_first would send all 30 to one


def test_fresh_clients_spread_over_the_replicas(replicas):
    servers, target = replicas
    before = [s.finished_requests() for s in servers]
    for _ in range(15):  # one call per client, as a script running one conversion per process
        with quadify.Client(target, timeout=60) as client:
            client.convert(*grid_mesh(4, 4))
    served = _served(servers, before)
    assert sum(served) == 15 and sum(1 for n in served if n) >= 2, served


def test_calls_in_flight_on_a_killed_replica_are_retried(start_server):
    # --max-queue: after the kill, all 4 clients' calls wait on the survivor's one worker instead of being refused.
    victim, survivor = (start_server("--log-level", "debug", "--threads", "1", "--max-queue", "8") for _ in range(2))
    mesh = grid_mesh(150, 150, jitter=0.3)  # 45k triangles, about 1 MB a request: over gRPC's 256 KiB default
    killed_in_flight = threading.Event()

    def kill_when_busy():
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            if victim.started_requests() > victim.finished_requests():
                victim.kill()
                killed_in_flight.set()
                return
            time.sleep(0.001)

    with quadify.Client(f"ipv4:{victim.address},{survivor.address}", timeout=120) as client:
        client.wait_ready()
        killer = threading.Thread(target=kill_when_busy)
        killer.start()
        with ThreadPoolExecutor(4) as pool:
            results = list(pool.map(lambda _: client.convert(*mesh), range(16)))
        killer.join()
    assert killed_in_flight.is_set()
    assert len(results) == 16 and all(len(r.quads) for r in results)
    assert survivor.finished_requests() >= 16 - victim.finished_requests()
