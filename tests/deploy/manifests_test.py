"""deploy/k8s and deploy/compose.yaml against the image and the server they run (no cluster runs here).

usage: manifests_test.py SERVER_BIN CLIENT_BIN SOURCE_DIR WORK_DIR

Checks the structure (replicas, headless Service, selectors, HPA, PDB, non-root and read-only, resources, grace
periods), that the image, its entrypoint and its user are scripts/container-image's and docker/Containerfile's, that
every probe and port is the one --listen names, that quadify-server accepts every flag (each name against its --help,
then the whole command line by starting it on a loopback port), and that each probe passes against that server: the
kubelet's gRPC probe as a raw grpc.health.v1 call, the exec probes and compose's healthcheck by running them.
"""
import copy
import os
import re
import shlex
import shutil
import subprocess
import sys

import grpc
import yaml

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "e2e"))
from servers import Server  # noqa: E402

server_bin, client_bin, source, work = sys.argv[1:5]
work = os.path.join(work, "manifests")
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
k8s = os.path.join(source, "deploy", "k8s")


def load_all(path):
    with open(path) as f:
        return [doc for doc in yaml.safe_load_all(f) if doc is not None]


# ---- what the image provides: scripts/container-image's tag, docker/Containerfile's entrypoint, user and port

def image_facts():
    with open(os.path.join(source, "scripts", "container-image")) as f:
        tag = re.search(r"^tag=\$\{1:-([^}]+)\}", f.read(), re.M).group(1)
    with open(os.path.join(source, "docker", "Containerfile")) as f:
        containerfile = f.read()
    entrypoint = yaml.safe_load(re.search(r"^ENTRYPOINT (\[.*\])$", containerfile, re.M).group(1))
    user = re.search(r"^USER (\d+):(\d+)$", containerfile, re.M)
    expose = int(re.search(r"^EXPOSE (\d+)$", containerfile, re.M).group(1))
    binaries = re.search(r"^COPY --from=build (.*) (/\S+/)$", containerfile, re.M)
    installed = [binaries.group(2) + os.path.basename(b) for b in binaries.group(1).split()]
    return {"tag": tag, "entrypoint": entrypoint, "uid": int(user.group(1)), "gid": int(user.group(2)),
            "port": expose, "installed": installed}


IMAGE = image_facts()


# ---- the server's flags

def help_flags():
    text = subprocess.run([server_bin, "--help"], capture_output=True, text=True, check=True).stdout
    return set(re.findall(r"(--[a-z][a-z0-9-]*)", text))


SERVER_FLAGS = help_flags()


def flag_values(args):
    """{--name: value} of '--name=value' arguments (the manifests' only form, checked here)."""
    values = {}
    for arg in args:
        match = re.fullmatch(r"(--[a-z][a-z0-9-]*)(?:=(.*))?", arg)
        assert match, f"argument {arg!r} is not --name or --name=value"
        name = match.group(1)
        assert name in SERVER_FLAGS, f"quadify-server has no flag {name} (its --help lists {sorted(SERVER_FLAGS)})"
        assert name not in values, f"{name} given twice"
        values[name] = match.group(2)
    return values


def listen_port(args):
    listen = flag_values(args)["--listen"]
    host, port = listen.rsplit(":", 1)
    assert host == "0.0.0.0", f"--listen {listen}: a pod must listen on every interface"
    return int(port)


def on_loopback(args):
    """The same command line, listening on a free loopback port."""
    return [re.sub(r"^--listen=.*", "--listen=127.0.0.1:0", a) for a in args]


def health_status(address, service):
    """grpc.health.v1.Health/Check as the kubelet's gRPC probe sends it: SERVING is status 1."""
    request = b"" if not service else b"\x0a" + bytes([len(service)]) + service.encode()
    with grpc.insecure_channel(address) as channel:
        check = channel.unary_unary("/grpc.health.v1.Health/Check", request_serializer=None,
                                    response_deserializer=None)
        reply = check(request, timeout=10)
    return reply[1] if reply[:1] == b"\x08" else 0  # field 1, varint; absent means UNKNOWN (0)


def run_probe(command, port, path_map=()):
    """An exec probe's or healthcheck's command, run here: the image's binaries are the built ones, its port ours."""
    binaries = {os.path.basename(b): b for b in (server_bin, client_bin)}
    assert command[0] in IMAGE["installed"], f"the probe runs {command[0]}, which the image does not install"
    argv = [binaries[os.path.basename(command[0])]]
    for arg in command[1:]:
        arg = re.sub(r"^(localhost|127\.0\.0\.1):\d+$", rf"\1:{port}", arg)
        for inside, here in path_map:
            arg = arg.replace(inside, here)
        argv.append(arg)
    return subprocess.run(argv, capture_output=True, text=True, timeout=30)


# ---- the Kubernetes manifests

def base_resources():
    kustomization = load_all(os.path.join(k8s, "kustomization.yaml"))[0]
    listed = sorted(kustomization["resources"])
    present = sorted(f for f in os.listdir(k8s) if f.endswith(".yaml") and f != "kustomization.yaml")
    assert listed == present, f"kustomization.yaml lists {listed}, deploy/k8s holds {present}"
    resources = {}
    for name in listed:
        for doc in load_all(os.path.join(k8s, name)):
            resources[doc["kind"]] = doc
    assert sorted(resources) == ["Deployment", "HorizontalPodAutoscaler", "PodDisruptionBudget", "Service"], \
        sorted(resources)
    return resources


def json_patch(document, operations):
    """RFC 6902 add, replace and remove, as kustomize applies an overlay's patch."""
    document = copy.deepcopy(document)
    for op in operations:
        *parents, last = [p.replace("~1", "/").replace("~0", "~") for p in op["path"].split("/")[1:]]
        node = document
        for part in parents:
            node = node[int(part)] if isinstance(node, list) else node[part]
        if isinstance(node, list):
            index = len(node) if last == "-" else int(last)
            if op["op"] == "add":
                node.insert(index, op["value"])
            elif op["op"] == "replace":
                node[index] = op["value"]
            else:
                del node[index]
        else:
            assert op["op"] != "replace" or last in node, f"replace of a missing {op['path']}"
            if op["op"] == "remove":
                del node[last]
            else:
                node[last] = op["value"]
    return document


def check_deployment(deployment):
    """Everything the pod needs from the image and the server; returns the container."""
    assert deployment["spec"]["replicas"] == 3
    pod = deployment["spec"]["template"]["spec"]
    labels = deployment["spec"]["template"]["metadata"]["labels"]
    assert deployment["spec"]["selector"]["matchLabels"].items() <= labels.items()
    (container,) = pod["containers"]
    assert container["image"] == IMAGE["tag"], f"image {container['image']}, scripts/container-image builds {IMAGE['tag']}"
    assert container["command"] == IMAGE["entrypoint"][:1], (container["command"], IMAGE["entrypoint"])

    security = pod["securityContext"]
    assert security["runAsNonRoot"] is True and security["runAsUser"] == IMAGE["uid"] != 0
    assert security["runAsGroup"] == IMAGE["gid"]
    own = container["securityContext"]
    assert own["readOnlyRootFilesystem"] is True and own["allowPrivilegeEscalation"] is False
    assert own["capabilities"]["drop"] == ["ALL"]

    resources = container["resources"]
    for kind in ("cpu", "memory"):
        assert kind in resources["requests"] and kind in resources["limits"], resources
    memory = {k: quantity(resources[k]["memory"]) for k in ("requests", "limits")}
    assert memory["requests"] <= memory["limits"], memory

    values = flag_values(container["args"])
    port = listen_port(container["args"])
    (declared,) = container["ports"]
    assert declared["containerPort"] == port == IMAGE["port"], (declared, port, IMAGE["port"])
    # memory: the admitted triangles at the sizing of deploy/README.md fit in the limit
    admitted = int(values["--max-inflight-triangles"])
    threads = int(values["--threads"])
    largest = int(values["--max-triangles"])
    worst = 240 * min(admitted, threads * largest) + 50 * max(0, admitted - threads * largest) + 64 * 2**20
    assert worst <= memory["limits"], f"the worst admitted load needs about {worst} bytes, the limit is {memory}"
    # the warm-up's pages are resident from the start (conversions reuse them): they fit in the limit too
    prefault = int(values["--prefault-mb"]) * 2**20 + 64 * 2**20
    assert prefault <= memory["limits"], f"--prefault-mb needs about {prefault} bytes resident, the limit is {memory}"
    # drain: the grace period outlasts the calls an aged connection may still run
    grace = pod["terminationGracePeriodSeconds"]
    assert grace > int(values["--max-connection-age-grace"]) >= 120, (grace, values["--max-connection-age-grace"])
    return container, port


def quantity(text):
    units = {"Ki": 2**10, "Mi": 2**20, "Gi": 2**30, "k": 10**3, "M": 10**6, "G": 10**9}
    match = re.fullmatch(r"(\d+)([A-Za-z]*)", str(text))
    return int(match.group(1)) * units.get(match.group(2), 1)


def check_probes_are_on(container, port):
    for name in ("readinessProbe", "livenessProbe"):
        probe = container[name]
        if "grpc" in probe:
            assert probe["grpc"]["port"] == port, f"{name} on port {probe['grpc']['port']}, --listen on {port}"
        else:
            command = probe["exec"]["command"]
            server = command[command.index("--server") + 1]
            assert server.rsplit(":", 1)[1] == str(port), f"{name} asks {server}, --listen is on {port}"
            assert probe["timeoutSeconds"] > float(command[command.index("--timeout") + 1]), probe


def check_base():
    resources = base_resources()
    deployment, service = resources["Deployment"], resources["Service"]
    container, port = check_deployment(deployment)
    check_probes_are_on(container, port)
    labels = deployment["spec"]["template"]["metadata"]["labels"]

    assert service["spec"]["clusterIP"] == "None", "the Service must be headless for client-side balancing"
    assert service["spec"]["selector"].items() <= labels.items()
    (service_port,) = service["spec"]["ports"]
    assert service_port["port"] == port and service_port["targetPort"] in (port, container["ports"][0]["name"])

    hpa = resources["HorizontalPodAutoscaler"]["spec"]
    assert hpa["scaleTargetRef"] == {"apiVersion": "apps/v1", "kind": "Deployment",
                                     "name": deployment["metadata"]["name"]}
    assert hpa["minReplicas"] == deployment["spec"]["replicas"] < hpa["maxReplicas"]
    (metric,) = hpa["metrics"]
    assert metric["resource"]["name"] == "cpu" and 0 < metric["resource"]["target"]["averageUtilization"] <= 100

    pdb = resources["PodDisruptionBudget"]["spec"]
    assert pdb["selector"]["matchLabels"].items() <= labels.items()
    assert pdb["maxUnavailable"] == 1

    # the pod's command line, started for real; the kubelet's probes against it
    server = Server(server_bin, os.path.join(work, "base.log"), *on_loopback(container["args"]), listen=None)
    try:
        for name in ("readinessProbe", "livenessProbe"):
            service_name = container[name]["grpc"].get("service", "")
            status = health_status(server.address, service_name)
            assert status == 1, f"{name} (service {service_name!r}) answers status {status}, not SERVING"
        try:  # the service name matters: a name the server does not serve is refused
            health_status(server.address, "no.such.Service")
            raise AssertionError("health answered for a service the server does not have")
        except grpc.RpcError as e:
            assert e.code() == grpc.StatusCode.NOT_FOUND, e
    finally:
        server.stop()
    assert server.process.returncode == 0, f"the server did not stop cleanly: {server.log_text()[-1000:]}"
    return deployment


def make_secrets(folder):
    """The overlay's two Secrets as the kubelet would mount them, made from tests/support/make_test_certs.sh's files
    (a CA and a server certificate for localhost), as `kubectl create secret generic --from-file=KEY=FILE` names them."""
    certificates = os.path.join(work, "certificates")
    subprocess.run(["bash", os.path.join(source, "tests", "support", "make_test_certs.sh"), certificates], check=True)
    os.makedirs(os.path.join(folder, "tls"))
    for key, made in (("tls.crt", "server.pem"), ("tls.key", "server.key"), ("ca.crt", "ca.pem")):
        shutil.copy(os.path.join(certificates, made), os.path.join(folder, "tls", key))
    os.makedirs(os.path.join(folder, "tokens"))
    with open(os.path.join(folder, "tokens", "tokens"), "w") as f:
        f.write("# accepted tokens\ns3cret-token\n")


def check_overlay(base):
    overlay = os.path.join(k8s, "overlays", "tls-tokens")
    kustomization = load_all(os.path.join(overlay, "kustomization.yaml"))[0]
    assert kustomization["resources"] == ["../.."]
    (patch,) = kustomization["patches"]
    assert patch["target"]["kind"] == "Deployment" and patch["target"]["name"] == base["metadata"]["name"]
    deployment = json_patch(base, load_all(os.path.join(overlay, patch["path"]))[0])
    container, port = check_deployment(deployment)
    check_probes_are_on(container, port)

    # every file flag names a file under a mounted Secret
    pod = deployment["spec"]["template"]["spec"]
    secrets = {v["name"]: v["secret"]["secretName"] for v in pod["volumes"]}
    mounts = {m["mountPath"]: m["name"] for m in container["volumeMounts"]}
    assert all(m["readOnly"] for m in container["volumeMounts"])
    values = flag_values(container["args"])
    files = {flag: values[flag] for flag in ("--tls-cert", "--tls-key", "--auth-token-file")}
    for flag, path in files.items():
        assert mounts.get(os.path.dirname(path)) in secrets, f"{flag} {path} is in no mounted Secret"

    # started for real with such files, and its exec probes run against it
    secrets_here = os.path.join(work, "secrets")
    make_secrets(secrets_here)
    path_map = [("/etc/quadify/", secrets_here + "/")]
    args = on_loopback(container["args"])
    for inside, here in path_map:
        args = [a.replace(inside, here) for a in args]
    server = Server(server_bin, os.path.join(work, "overlay.log"), *args, listen=None)
    try:
        for name in ("readinessProbe", "livenessProbe"):
            probe = run_probe(container[name]["exec"]["command"], server.port, path_map)
            assert probe.returncode == 0, f"{name} fails against the TLS server: {probe.stderr}"
        # plaintext is refused on the TLS port: the probes are exec probes for a reason
        plain = run_probe(["/usr/local/bin/quadify", "health", "--server", "localhost:50051", "--timeout", "4"],
                          server.port)
        assert plain.returncode != 0, "the TLS server answered a plaintext health check"
    finally:
        server.stop()
    assert server.process.returncode == 0, server.log_text()[-1000:]


# ---- compose

def check_compose(base):
    compose = load_all(os.path.join(source, "deploy", "compose.yaml"))[0]
    services = compose["services"]
    assert len(services) == 3, sorted(services)
    (container,) = base["spec"]["template"]["spec"]["containers"]
    host_ports = set()
    for name, service in services.items():
        assert service["image"] == IMAGE["tag"], (name, service["image"])
        assert service["entrypoint"] == container["command"], name
        assert service["command"] == container["args"], f"{name}: its flags differ from the Deployment's"
        assert service["user"] == f"{IMAGE['uid']}:{IMAGE['gid']}" and service["read_only"] is True, name
        assert service["cap_drop"] == ["ALL"], name
        assert quantity(service["mem_limit"].replace("g", "Gi")) == \
            quantity(container["resources"]["limits"]["memory"]), name
        grace = int(service["stop_grace_period"].rstrip("s"))
        assert grace == base["spec"]["template"]["spec"]["terminationGracePeriodSeconds"], name
        port = listen_port(service["command"])
        (mapping,) = service["ports"]
        host, host_port, inside = mapping.split(":")
        assert host == "127.0.0.1" and int(inside) == port, (name, mapping)
        host_ports.add(int(host_port))
        test = service["healthcheck"]["test"]
        assert test[0] == "CMD"
        assert test[test.index("--server") + 1] == f"127.0.0.1:{port}", (name, test)
    assert len(host_ports) == 3, host_ports

    # one replica's command line, started for real, and its healthcheck run against it
    service = next(iter(services.values()))
    server = Server(server_bin, os.path.join(work, "compose.log"), *on_loopback(service["command"]), listen=None)
    try:
        check = run_probe(service["healthcheck"]["test"][1:], server.port)
        assert check.returncode == 0, f"compose's healthcheck fails: {check.stderr}"
    finally:
        server.stop()


def check_flag_check_bites():
    """A misspelt flag is caught by name, and a bad value by starting the server."""
    try:
        flag_values(["--max-triangle=5"])
    except AssertionError:
        pass
    else:
        raise AssertionError("a misspelt flag passed")
    bad = subprocess.run([server_bin, "--listen=127.0.0.1:0", "--threads=-3"], capture_output=True, timeout=20)
    assert bad.returncode != 0


check_flag_check_bites()
deployment = check_base()
check_overlay(deployment)
check_compose(deployment)
print("manifests: deploy/k8s (base and tls-tokens overlay) and deploy/compose.yaml check out")
