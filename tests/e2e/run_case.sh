#!/usr/bin/env bash
# One end-to-end case: starts quadify-server on a free loopback port, runs the real quadify client against it,
# checks exit codes and outputs, and always stops the server. Every wait is bounded.
# usage: run_case.sh CASE SERVER_BIN CLIENT_BIN DATA_DIR WORK_DIR
set -uo pipefail
case_name=$1 server_bin=$2 client_bin=$3 data=$4
work=$5/$case_name
here=$(cd "$(dirname "$0")" && pwd)
python=${PYTHON3:-python3}
grpc_python=/usr/bin/python3  # Debian's, which has python3-grpcio
rm -rf "$work" && mkdir -p "$work"
unset QUADIFY_SERVER
server_pid=""

fail() {
  echo "FAIL [$case_name]: $*" >&2
  [ -f "$work/server.err" ] && { echo "--- server log" >&2; tail -n 20 "$work/server.err" >&2; }
  exit 1
}

# Stops the server (SIGTERM; SIGKILL after 10 s) and sets $server_rc to its exit status (also when it had exited).
stop_server() {
  server_rc=0
  [ -n "$server_pid" ] || return 0
  kill -TERM "$server_pid" 2>/dev/null
  for _ in $(seq 1 100); do kill -0 "$server_pid" 2>/dev/null || break; sleep 0.1; done
  kill -KILL "$server_pid" 2>/dev/null
  wait "$server_pid" 2>/dev/null
  server_rc=$?
  server_pid=""
}
trap stop_server EXIT

# Stops the server and fails unless it exits 0: SIGTERM drains it, so anything else is a crash, a sanitizer report
# or a hang during the case.
expect_server_stops() {
  stop_server
  [ "$server_rc" -eq 0 ] || fail "the server exited $server_rc on SIGTERM (expected 0)"
}

# Starts the server on port 0 and sets $address from the port it prints.
start_server() {
  "$server_bin" --listen 127.0.0.1:0 --threads 2 "$@" >"$work/server.out" 2>"$work/server.err" &
  server_pid=$!
  for _ in $(seq 1 1200); do  # a hang bound (60 s): a sanitized warm-up on a loaded machine has taken over 10 s
    port=$(sed -n 's/^quadify-server listening on port \([0-9][0-9]*\)$/\1/p' "$work/server.out")
    [ -n "$port" ] && break
    kill -0 "$server_pid" 2>/dev/null || fail "the server exited before listening"
    sleep 0.05
  done
  [ -n "${port:-}" ] || fail "the server did not print its port within 60 s"
  address=127.0.0.1:$port
}

# Runs the client with a bound on its time; sets $rc, output in $work/out.txt and $work/err.txt.
client() {
  timeout 60 "$client_bin" "$@" >"$work/out.txt" 2>"$work/err.txt"
  rc=$?
}

expect_rc() {
  [ "$rc" -eq "$1" ] || fail "expected exit $1, got $rc; stderr: $(cat "$work/err.txt")"
}

expect_stderr() {
  grep -q -- "$1" "$work/err.txt" || fail "stderr lacks '$1': $(cat "$work/err.txt")"
}

# A port nothing listens on: bound and released by the kernel.
free_port() {
  "$python" -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1]); s.close()'
}

case "$case_name" in
  surfaces)
    # Issue 9's figures on every gmsh surface of tests/data/surfaces (repair, the default pairing), unsmoothed,
    # smoothed and split, with a constant direction and with the default (boundary and feature edge) field:
    # check_surface.py measures the outputs against their input on its own.
    start_server
    for mesh in "$data"/surfaces/*.msh; do
      name=$(basename "$mesh" .msh)
      for field in direction default; do
        case $field in
          direction) field_option=(--field direction:1,0.3,0.2) ;;
          default) field_option=() ;;
        esac
        for variant in plain smooth allquad; do
          case $variant in
            plain) extra=() ;;
            smooth) extra=(--smooth 5) ;;
            allquad) extra=(--all-quad --smooth 5) ;;
          esac
          out="$work/$name.$field.$variant"
          client convert "$mesh" -o "$out.vtk" --server "$address" "${field_option[@]}" --metrics-json "$out.json" \
            "${extra[@]}"
          expect_rc 0
          "$grpc_python" "$here/check_surface.py" "$mesh" "$out.vtk" "$out.json" ||
            fail "$name ($field field, $variant) misses a surface figure"
        done
      done
    done
    expect_server_stops
    ;;
  attached_fields)
    # An analysis result on a planar mesh (attach_field.py: tensors whose principal directions are 25° and 115°
    # everywhere, and vectors at 115°) pairs as the uniform field at 25° does, read from the input's point data,
    # its cell data, or another file on the same mesh (--field-file); bad arrays are named.
    "$grpc_python" "$here/attach_field.py" "$data/plate_hole.msh" "$work/plate.vtk" --degrees 25 \
      --plain "$work/plain.vtk" 2>/dev/null || fail "attach_field.py failed"
    start_server
    client convert "$work/plain.vtk" -o "$work/uniform.obj" --server "$address" --field uniform:25 \
      --metrics-json "$work/uniform.json"
    expect_rc 0
    for run in point-data:stress:tensor cell-data:sigma cell-data:flow file; do
      if [ "$run" = file ]; then
        client convert "$work/plain.vtk" -o "$work/$run.obj" --server "$address" --field point-data:stress:tensor \
          --field-file "$work/plate.vtk" --metrics-json "$work/$run.json"
      else
        client convert "$work/plate.vtk" -o "$work/$run.obj" --server "$address" --field "$run" \
          --metrics-json "$work/$run.json"
      fi
      expect_rc 0
      cmp -s "$work/uniform.obj" "$work/$run.obj" || fail "$run: the quads differ from the uniform field's"
      "$python" - "$work/uniform.json" "$work/$run.json" <<'PY' || fail "$run: the figures differ from the uniform field's"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
bad = [(k, a[k], b[k]) for k in ("e_g", "e_d", "e_t", "min_scaled_jacobian") if abs(a[k] - b[k]) > 1e-9]
sys.exit(print("uniform vs attached:", bad) or 1 if bad else 0)
PY
    done
    client convert "$work/plate.vtk" -o "$work/bad.obj" --server "$address" --field cell-data:nope
    expect_rc 3
    expect_stderr "has no cell-data array 'nope'; it has 'sigma', 'flow'"
    client convert "$work/plate.vtk" -o "$work/bad.obj" --server "$address" --field point-data:zero:tensor
    expect_rc 3
    expect_stderr "every vertex's value is zero"
    client convert "$work/plate.vtk" -o "$work/bad.obj" --server "$address" --field cell-data:sigma:vector
    expect_rc 3
    expect_stderr "6 components; a vector field needs 2 or 3"
    expect_server_stops
    ;;
  convert_fixture)
    start_server
    client convert "$data/plate_hole.msh" -o "$work/out.obj" --server "$address" --metrics-json "$work/m.json" \
      --svg "$work/out.svg"
    expect_rc 0
    grep -q "^quads [0-9]*, triangles [0-9]*" "$work/out.txt" || fail "no metrics line: $(cat "$work/out.txt")"
    # plate 4 × 2 with a hole of radius 0.5: 8 − π/4, less the slivers between the circle and its polygon
    "$python" "$here/check_output.py" "$work/out.obj" "$work/m.json" --area 7.2146 --tolerance 0.003 ||
      fail "output does not match its metrics or area"
    grep -q "</svg>" "$work/out.svg" || fail "SVG not written"
    grep -q "convert id=1 peer=.* triangles_in=[0-9]* quads_out=[0-9]* triangles_out=[0-9]* ms=.* status=OK" \
      "$work/server.err" || fail "no structured request log line"
    # msh and vtk outputs too
    client convert "$data/plate_hole.msh" -o "$work/out.msh" --server "$address"
    expect_rc 0
    client convert "$data/plate_hole.msh" -o "$work/out.vtk" --server "$address" --smooth 5
    expect_rc 0
    # --binary: the same mesh in binary .msh and .vtk, whose metrics are those of the ASCII file
    client metrics "$work/out.msh" --field uniform:0 --metrics-json "$work/ascii.json"
    expect_rc 0
    for ext in msh vtk; do
      client convert "$data/plate_hole.msh" -o "$work/binary.$ext" --server "$address" --binary
      expect_rc 0
      head -c 100 "$work/binary.$ext" | grep -a -q -e "^4.1 1 8" -e "^BINARY" || fail "binary.$ext is not binary"
      client metrics "$work/binary.$ext" --field uniform:0 --metrics-json "$work/binary_$ext.json"
      expect_rc 0
      "$python" -c 'import json, sys; a, b = (json.load(open(f)) for f in sys.argv[1:]); [m.pop("timings_ms") for m in (a, b)]; sys.exit(a != b)' \
        "$work/ascii.json" "$work/binary_$ext.json" || fail "binary.$ext measures differently from out.msh"
    done
    ;;
  convert_area_all_quad)
    start_server
    client convert "$data/e2e/square.obj" -o "$work/out.obj" --server "$address" --metrics-json "$work/m.json" --all-quad
    expect_rc 0
    "$python" "$here/check_output.py" "$work/out.obj" "$work/m.json" --input-obj "$data/e2e/square.obj" \
      --no-triangles || fail "all-quad output wrong"
    ;;
  convert_analytic_fields)
    start_server
    for spec in uniform:30 circular:1.4,1 radial:1.4,1 boundary:idw boundary:laplace; do
      client convert "$data/plate_hole.msh" -o "$work/out.obj" --server "$address" --metrics-json "$work/m.json" \
        --field "$spec" --weight 0.7 --averaging paper
      expect_rc 0
      "$python" "$here/check_output.py" "$work/out.obj" "$work/m.json" --area 7.2146 --tolerance 0.003 ||
        fail "output for $spec wrong"
    done
    ;;
  convert_samples)
    start_server
    client convert "$data/e2e/square.obj" -o "$work/out.obj" --server "$address" --metrics-json "$work/m.json" \
      --field "samples:$data/e2e/samples.csv"
    expect_rc 0
    "$python" "$here/check_output.py" "$work/out.obj" "$work/m.json" --input-obj "$data/e2e/square.obj" ||
      fail "samples output wrong"
    ;;
  bad_file)
    start_server
    client convert "$data/e2e/bad_syntax.obj" -o "$work/out.obj" --server "$address"
    expect_rc 3
    expect_stderr "bad_syntax.obj:4"
    client convert "$work/does_not_exist.obj" -o "$work/out.obj" --server "$address"
    expect_rc 3
    [ ! -e "$work/out.obj" ] || fail "an output was written for a bad input"
    ;;
  bad_samples_file)
    start_server
    client convert "$data/e2e/square.obj" -o "$work/out.obj" --server "$address" --field "samples:$data/e2e/bad_samples.csv"
    expect_rc 3
    expect_stderr "bad_samples.csv:3"
    ;;
  bad_field_spec)
    for spec in spiral:1 uniform:abc circular:1 "boundary:2"; do
      client convert "$data/e2e/square.obj" -o "$work/out.obj" --field "$spec"
      expect_rc 2
      expect_stderr "field"
    done
    ;;
  bad_usage)
    client convert "$data/e2e/square.obj"
    expect_rc 2
    client convert "$data/e2e/square.obj" -o "$work/out.obj" --weight 2
    expect_rc 2
    client convert "$data/e2e/square.obj" -o "$work/out.off"
    expect_rc 2
    client convert "$data/e2e/square.obj" -o "$work/out.obj" --binary
    expect_rc 2
    expect_stderr ".obj has no binary form"
    client frobnicate
    expect_rc 2
    client --help
    expect_rc 0
    for sub in convert metrics health; do
      client "$sub" --help
      expect_rc 0
      grep -q -- "--" "$work/out.txt" || fail "$sub --help printed no options"
    done
    "$server_bin" --help >/dev/null || fail "quadify-server --help failed"
    for flags in "--threads -1" "--max-message-mb 0" "--log-level loud" "--listen nonsense:x"; do
      # shellcheck disable=SC2086
      timeout 20 "$server_bin" $flags >/dev/null 2>"$work/err.txt"
      rc=$?
      [ "$rc" -ne 0 ] && [ "$rc" -lt 124 ] || fail "quadify-server $flags exited $rc"
    done
    # a port that is already taken is refused, not shared
    start_server
    timeout 20 "$server_bin" --listen "$address" >/dev/null 2>"$work/err.txt"
    rc=$?
    expect_rc 1
    expect_stderr "cannot listen"
    ;;
  invalid_mesh)
    start_server
    client convert "$data/e2e/zero_area.obj" -o "$work/out.obj" --server "$address"
    expect_rc 3
    expect_stderr "ZERO_AREA at 1"
    grep -q "status=INVALID_ARGUMENT" "$work/server.err" || fail "server did not log the rejection"
    # finite coordinates too far apart to compute with: named as such (not as zero area), per triangle
    printf 'v -1e308 0 0\nv 1e308 0 0\nv 1e308 1 0\nv -1e308 1 0\nf 1 2 3\nf 1 3 4\n' >"$work/wide.obj"
    client convert "$work/wide.obj" -o "$work/out.obj" --server "$address"
    expect_rc 3
    expect_stderr "COORDINATE_RANGE at 0"
    expect_stderr "longer than 1e100"
    # the server keeps serving
    client convert "$data/e2e/square.obj" -o "$work/out.obj" --server "$address"
    expect_rc 0
    ;;
  index_out_of_range)
    client convert "$data/e2e/out_of_range.obj" -o "$work/out.obj" --server 127.0.0.1:1
    expect_rc 3
    expect_stderr "out_of_range.obj:6"
    ;;
  pairing_strategies)
    start_server
    client convert "$data/plate_hole.msh" -o "$work/greedy.obj" --server "$address" --metrics-json "$work/greedy.json" \
      --pairing greedy
    expect_rc 0
    for pairing in repair optimal; do
      client convert "$data/plate_hole.msh" -o "$work/$pairing.obj" --server "$address" \
        --metrics-json "$work/$pairing.json" --pairing "$pairing"
      expect_rc 0
      "$python" "$here/check_output.py" "$work/$pairing.obj" "$work/$pairing.json" --area 7.2146 --tolerance 0.003 ||
        fail "$pairing output wrong"
      "$python" -c 'import json, sys; a, b = (json.load(open(p))["triangles"] for p in sys.argv[1:]); sys.exit(b > a)' \
        "$work/greedy.json" "$work/$pairing.json" || fail "$pairing left more triangles than greedy"
    done
    # no bound on repair's paths: at least as many quads as with the default bound
    client convert "$data/plate_hole.msh" -o "$work/unbounded.obj" --server "$address" --pairing repair \
      --repair-max-cost inf --metrics-json "$work/unbounded.json"
    expect_rc 0
    "$python" -c 'import json, sys; a, b = (json.load(open(p))["triangles"] for p in sys.argv[1:]); sys.exit(b > a)' \
      "$work/repair.json" "$work/unbounded.json" || fail "repair without a bound left more triangles"
    client convert "$data/plate_hole.msh" -o "$work/x.obj" --server "$address" --pairing repair --repair-max-cost -1
    expect_rc 2
    client convert "$data/plate_hole.msh" -o "$work/x.obj" --server "$address" --pairing best
    expect_rc 2
    ;;
  server_down)
    port=$(free_port)
    client convert "$data/e2e/square.obj" -o "$work/out.obj" --server "127.0.0.1:$port"
    expect_rc 4
    expect_stderr "cannot reach"
    QUADIFY_SERVER=127.0.0.1:$port client health
    expect_rc 4
    ;;
  timeout_tiny)
    start_server
    client convert "$data/plate_hole.msh" -o "$work/out.obj" --server "$address" --timeout 0.000001
    expect_rc 4
    expect_stderr "timed out"
    client health --server "$address"
    expect_rc 0
    ;;
  huge_pages_by_default)
    # Started without GLIBC_TUNABLES, the server runs itself again with glibc's huge pages on (same pid)...
    env -u GLIBC_TUNABLES "$server_bin" --listen 127.0.0.1:0 --threads 1 >"$work/server.out" 2>"$work/server.err" &
    server_pid=$!
    for _ in $(seq 1 1200); do grep -q "listening on port" "$work/server.out" && break; sleep 0.05; done
    tr '\0' '\n' <"/proc/$server_pid/environ" | grep -qx "GLIBC_TUNABLES=glibc.malloc.hugetlb=1" ||
      fail "the server's environment lacks the hugetlb tunable"
    kill "$server_pid"; wait "$server_pid" 2>/dev/null
    # ... and one started with GLIBC_TUNABLES set (even empty) keeps it as it is.
    GLIBC_TUNABLES= "$server_bin" --listen 127.0.0.1:0 --threads 1 >"$work/server.out" 2>"$work/server.err" &
    server_pid=$!
    for _ in $(seq 1 1200); do grep -q "listening on port" "$work/server.out" && break; sleep 0.05; done
    tr '\0' '\n' <"/proc/$server_pid/environ" | grep -qx "GLIBC_TUNABLES=" ||
      fail "the server changed an explicit GLIBC_TUNABLES"
    # the client does the same; its help still works after running itself again
    env -u GLIBC_TUNABLES "$client_bin" --help >"$work/out.txt" 2>"$work/err.txt" || fail "client --help failed"
    grep -q "quadify" "$work/out.txt" || fail "client --help printed nothing"
    ;;
  health)
    start_server
    client health --server "$address"
    expect_rc 0
    grep -q "^SERVING$" "$work/out.txt" || fail "health printed $(cat "$work/out.txt")"
    QUADIFY_SERVER=$address client health
    expect_rc 0
    ;;
  sigterm_drains)
    start_server
    client convert "$data/plate_hole.msh" -o "$work/out.obj" --server "$address"
    expect_rc 0
    kill -TERM "$server_pid"
    timeout 30 tail --pid="$server_pid" -f /dev/null
    wait "$server_pid"
    server_rc=$?
    server_pid=""
    [ "$server_rc" -eq 0 ] || fail "server exited $server_rc after SIGTERM"
    grep -q "stopped" "$work/server.err" || fail "server did not log its stop"
    ;;
  sigterm_drains_in_flight)
    # A 300 × 300 grid (180 000 triangles) keeps a worker busy long enough for SIGTERM to find it running.
    "$python" - "$work/grid.obj" <<'PY'
import sys
n = 300
with open(sys.argv[1], "w") as f:
    f.writelines(f"v {i / n} {j / n} 0\n" for j in range(n + 1) for i in range(n + 1))
    for j in range(n):
        for i in range(n):
            a = j * (n + 1) + i + 1
            f.write(f"f {a} {a + 1} {a + n + 2}\nf {a} {a + n + 2} {a + n + 1}\n")
PY
    start_server --log-level debug
    timeout 120 "$client_bin" convert "$work/grid.obj" -o "$work/out.obj" --server "$address" \
      --metrics-json "$work/m.json" --smooth 50 >"$work/out.txt" 2>"$work/err.txt" &
    client_pid=$!
    for _ in $(seq 1 600); do grep -q "convert id=1 started" "$work/server.err" && break; sleep 0.05; done
    grep -q "convert id=1 started" "$work/server.err" || fail "the request never started"
    kill -TERM "$server_pid"
    wait "$client_pid"
    rc=$?
    expect_rc 0  # the in-flight request finished and was answered
    timeout 30 tail --pid="$server_pid" -f /dev/null
    wait "$server_pid"
    server_rc=$?
    server_pid=""
    [ "$server_rc" -eq 0 ] || fail "server exited $server_rc after SIGTERM"
    "$python" "$here/check_output.py" "$work/out.obj" "$work/m.json" --area 1 || fail "drained output wrong"
    # SIGTERM found the request in flight (the server counts the calls it has not answered yet), and the log shows
    # the request finishing after the signal
    grep -q "received SIGTERM: draining [1-9][0-9]* in-flight requests" "$work/server.err" ||
      fail "SIGTERM did not find the request in flight: $(grep 'received SIGTERM' "$work/server.err")"
    awk '/received SIGTERM/ { s = 1 } s && /convert id=1 .*status=OK/ { ok = 1 } END { exit !ok }' \
      "$work/server.err" || fail "the in-flight request did not finish after SIGTERM"
    ;;
  sigterm_idle_connection)
    # A client holds an idle connection; the server still stops at once on SIGTERM, without waiting for it.
    start_server
    "$grpc_python" - "$address" <<'PY' &
import sys, time, grpc
channel = grpc.insecure_channel(sys.argv[1])
grpc.channel_ready_future(channel).result(timeout=30)
time.sleep(60)
PY
    holder_pid=$!
    client health --server "$address"
    expect_rc 0
    started=$(date +%s.%N)
    kill -TERM "$server_pid"
    for _ in $(seq 1 1500); do kill -0 "$server_pid" 2>/dev/null || break; sleep 0.02; done  # at most 30 s
    wait "$server_pid"
    server_rc=$?
    server_pid=""
    took=$("$python" -c "import sys; print(f'{float(sys.argv[2]) - float(sys.argv[1]):.2f}')" "$started" "$(date +%s.%N)")
    kill -0 "$holder_pid" 2>/dev/null || fail "the idle client hung up before the server stopped"
    kill "$holder_pid" 2>/dev/null
    wait "$holder_pid" 2>/dev/null
    [ "$server_rc" -eq 0 ] || fail "server exited $server_rc after SIGTERM"
    grep -q "stopped" "$work/server.err" || fail "server did not log its stop"
    echo "SIGTERM with an idle client connection: stopped in ${took} s"
    ;;
  sigterm_stalled_request)
    # A client opens a Convert call and never sends its request: SIGTERM still stops the server, after the grace
    # (--shutdown-grace 1, twice: once for the request, once for connections to close), and the call ends with an
    # error rather than an answer.
    start_server --shutdown-grace 1
    "$grpc_python" - "$address" >"$work/stalled.txt" 2>&1 <<'PY' &
import sys, threading, grpc
channel = grpc.insecure_channel(sys.argv[1])
grpc.channel_ready_future(channel).result(timeout=30)
convert = channel.stream_unary("/quadify.v1.MeshConverter/Convert", request_serializer=lambda b: b,
                               response_deserializer=lambda b: b)
never = threading.Event()
print("calling", flush=True)
def requests():  # the request never comes
    never.wait(120)
    yield b""
try:
    convert(requests(), timeout=120)
    print("answered")
except grpc.RpcError as error:
    print("ended", error.code().name)
PY
    stalled_pid=$!
    for _ in $(seq 1 600); do grep -q "^calling" "$work/stalled.txt" && break; sleep 0.05; done
    sleep 1  # for the call to reach the server (which logs nothing until a call ends); checked below
    kill -TERM "$server_pid"
    for _ in $(seq 1 1500); do kill -0 "$server_pid" 2>/dev/null || break; sleep 0.02; done  # at most 30 s
    kill -0 "$server_pid" 2>/dev/null && fail "the server still runs 30 s after SIGTERM: the stalled call held it"
    wait "$server_pid"
    server_rc=$?
    server_pid=""
    [ "$server_rc" -eq 0 ] || fail "server exited $server_rc after SIGTERM"
    grep -q "received SIGTERM: draining 1 in-flight requests" "$work/server.err" ||
      fail "SIGTERM did not find the stalled call admitted: $(grep 'received SIGTERM' "$work/server.err")"
    grep -q "1 calls still wait on their peers after the grace" "$work/server.err" ||
      fail "the server did not say it closed the stalled call: $(cat "$work/server.err")"
    timeout 30 tail --pid="$stalled_pid" -f /dev/null
    wait "$stalled_pid"
    grep -q "^ended " "$work/stalled.txt" || fail "the stalled call was not ended with an error: $(cat "$work/stalled.txt")"
    ;;
  tls_and_tokens)
    bash "$here/../support/make_test_certs.sh" "$work/certs" || fail "cannot make test certificates"
    certs=$work/certs
    printf '# tokens for this case\nfirst-token\n  second-token\n' >"$work/tokens.txt"
    printf 'second-token\n' >"$work/client-token.txt"
    start_server --tls-cert "$certs/server.pem" --tls-key "$certs/server.key" --tls-client-ca "$certs/ca.pem" \
      --auth-token-file "$work/tokens.txt"
    mtls=(--tls-ca "$certs/ca.pem" --tls-cert "$certs/client.pem" --tls-key "$certs/client.key")
    client health --server "$address" --timeout 5
    expect_rc 4  # plaintext to a TLS server
    client health --server "$address" --timeout 5 --tls-ca "$certs/ca.pem"
    expect_rc 4  # TLS without a client certificate to an mTLS server
    client health --server "$address" --timeout 5 --tls-ca "$certs/ca.pem" --tls-cert "$certs/other_client.pem" \
      --tls-key "$certs/other_client.key"
    expect_rc 4  # a certificate from another CA
    client health --server "$address" --timeout 5 "${mtls[@]}"
    expect_rc 0  # health needs no token
    client convert "$data/plate_hole.msh" -o "$work/out.obj" --server "$address" "${mtls[@]}"
    expect_rc 1
    expect_stderr "refused the call: no bearer token"
    QUADIFY_TOKEN=third-token client convert "$data/plate_hole.msh" -o "$work/out.obj" --server "$address" \
      "${mtls[@]}"
    expect_rc 1
    expect_stderr "the bearer token is not accepted"
    client convert "$data/plate_hole.msh" -o "$work/out.obj" --server "$address" "${mtls[@]}" \
      --token-file "$work/client-token.txt"
    expect_rc 0
    # the same from the environment alone
    QUADIFY_TLS_CA=$certs/ca.pem QUADIFY_TLS_CERT=$certs/client.pem QUADIFY_TLS_KEY=$certs/client.key \
      QUADIFY_TOKEN=first-token client convert "$data/plate_hole.msh" -o "$work/out.obj" --server "$address"
    expect_rc 0
    grep -q "unauthenticated call method=/quadify.v1.MeshConverter/Convert" "$work/server.err" ||
      fail "no log line for the refused calls"
    ! grep -q "third-token\|first-token\|second-token" "$work/server.err" || fail "a token reached the log"
    ;;
  tls_bad_files)
    bash "$here/../support/make_test_certs.sh" "$work/certs" || fail "cannot make test certificates"
    certs=$work/certs
    refuses() {  # EXPECTED FLAGS...: the server exits 1 at start, its error containing EXPECTED
      local expected=$1
      shift
      timeout 30 "$server_bin" --listen 127.0.0.1:0 "$@" >"$work/refused.out" 2>"$work/refused.err"
      local server_rc=$?
      [ "$server_rc" -eq 1 ] || fail "server started (or crashed, exit $server_rc) with $*"
      grep -q -- "$expected" "$work/refused.err" || fail "error lacks '$expected': $(cat "$work/refused.err")"
      ! grep -q "listening" "$work/refused.out" || fail "server listened with $*"
    }
    refuses "--tls-cert $work/absent.pem: cannot read" --tls-cert "$work/absent.pem" --tls-key "$certs/server.key"
    printf 'not a certificate\n' >"$work/garbage.pem"
    refuses "--tls-cert $work/garbage.pem: not a PEM certificate" --tls-cert "$work/garbage.pem" \
      --tls-key "$certs/server.key"
    refuses "--tls-key $certs/client.key: this key does not belong to the certificate in --tls-cert $certs/server.pem" \
      --tls-cert "$certs/server.pem" --tls-key "$certs/client.key"
    refuses "--tls-client-ca $work/garbage.pem" --tls-cert "$certs/server.pem" --tls-key "$certs/server.key" \
      --tls-client-ca "$work/garbage.pem"
    printf 'a-token\n' >"$work/tokens.txt"
    refuses "--allow-insecure-tokens" --auth-token-file "$work/tokens.txt"
    refuses "--auth-token-file $work/absent.txt: cannot read" --auth-token-file "$work/absent.txt" \
      --tls-cert "$certs/server.pem" --tls-key "$certs/server.key"
    ;;
  many_faults)
    # 10 000 zero-area triangles along a line: far more faults than the trailers can list.
    "$python" - "$work/line.obj" <<'PY'
import sys
n = 10000
with open(sys.argv[1], "w") as f:
    f.writelines(f"v {i} 0 0\n" for i in range(n + 2))
    f.writelines(f"f {t + 1} {t + 2} {t + 3}\n" for t in range(n))
PY
    start_server
    client convert "$work/line.obj" -o "$work/out.obj" --server "$address"
    expect_rc 3
    expect_stderr "the server rejected the input ([0-9]* faults)"
    expect_stderr "ZERO_AREA at 0: triangle 0: zero area"
    expect_stderr "more (--all-faults lists them all)"
    client convert "$work/line.obj" -o "$work/out.obj" --server "$address" --all-faults
    expect_rc 3
    # every one of the 10 000 triangles, each once
    [ "$(grep -o '^  ZERO_AREA at [0-9]*:' "$work/err.txt" | sort -u | wc -l)" -eq 10000 ] ||
      fail "--all-faults did not list the 10000 zero-area triangles"
    expect_stderr "ZERO_AREA at 9999: triangle 9999: zero area"
    # a grpcio client with default settings
    "$grpc_python" "$here/grpcio_faults.py" "$address" 10000 "$work" || fail "the grpcio client did not get the faults"
    ;;
  metrics_command)
    start_server
    client convert "$data/plate_hole.msh" -o "$work/out.obj" --server "$address" --metrics-json "$work/convert.json"
    expect_rc 0
    expect_server_stops
    client metrics "$work/out.obj" --metrics-json "$work/metrics.json"
    expect_rc 0
    # The field-independent figures of the written file equal what the server measured.
    "$python" - "$work/convert.json" "$work/metrics.json" <<'PY' || fail "metrics of the written file differ"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
bad = [k for k in ("quads", "triangles", "vertices") if a[k] != b[k]]
bad += [k for k in ("e_g", "max_e_g", "e_t", "min_scaled_jacobian") if abs(a[k] - b[k]) > 1e-9]
sys.exit(print("differ:", bad, a, b) or 1 if bad else 0)
PY
    client metrics "$data/e2e/bad_syntax.obj"
    expect_rc 3
    client metrics "$work/out.obj" --field nope
    expect_rc 2
    ;;
  metrics_elements_csv)
    # --elements-csv: a row per element of the written file, in its order; centres recomputed from the file's own
    # corners, the quads' means equal to the summary's, and every triangle without e_g and e_d.
    start_server
    client convert "$data/plate_hole.msh" -o "$work/out.obj" --server "$address" --field uniform:30
    expect_rc 0
    client metrics "$work/out.obj" --field uniform:30 --metrics-json "$work/m.json" --elements-csv "$work/e.csv"
    expect_rc 0
    "$python" - "$work/out.obj" "$work/m.json" "$work/e.csv" <<'PY' || fail "the elements' CSV disagrees"
import csv, json, sys
v, faces = [], []
for line in open(sys.argv[1]):
    w = line.split()
    if w and w[0] == "v": v.append([float(x) for x in w[1:4]])
    if w and w[0] == "f": faces.append([int(x.split("/")[0]) - 1 for x in w[1:]])
quads, tris = [f for f in faces if len(f) == 4], [f for f in faces if len(f) == 3]
m = json.load(open(sys.argv[2]))
rows = list(csv.DictReader(open(sys.argv[3])))
assert [r["type"] for r in rows] == ["quad"] * len(quads) + ["triangle"] * len(tris), "rows: types or counts"
bad = []
for r, f in zip(rows, quads + tris):
    centre = [sum(v[i][k] for i in f) / len(f) for k in range(3)]
    if any(abs(float(r[a]) - c) > 1e-9 for a, c in zip("xyz", centre)): bad.append(("centre", r))
    if not 0 < float(r["scaled_jacobian"]) <= 1: bad.append(("scaled_jacobian", r))
    if len(f) == 3 and (r["e_g"] or r["e_d"]): bad.append(("triangle with e_g or e_d", r))
q = rows[:len(quads)]
for key in ("e_g", "e_d"):
    mean = sum(float(r[key]) for r in q) / len(q)
    if abs(mean - m[key]) > 1e-9: bad.append((key, mean, m[key]))
if abs(max(float(r["e_g"]) for r in q) - m["max_e_g"]) > 1e-12: bad.append("max_e_g")
if abs(min(float(r["scaled_jacobian"]) for r in rows) - m["min_scaled_jacobian"]) > 1e-12: bad.append("min sj")
sys.exit(print(bad[:5]) or 1 if bad else 0)
PY
    client metrics "$work/out.obj" --elements-csv "$work/no/such/dir/e.csv"
    expect_rc 1
    expect_stderr "no/such/dir/e.csv: cannot open for writing"
    ;;
  metrics_boundary_matches_convert)
    # Without the all-quad split the output has the input's boundary sides and its quads hold the input's
    # triangles: metrics builds the same boundary field as convert did and reports the same e_d and e_g.
    start_server
    for mesh in plate_hole annulus; do
      client convert "$data/$mesh.msh" -o "$work/$mesh.msh" --server "$address" --field boundary \
        --metrics-json "$work/$mesh.convert.json"
      expect_rc 0
      client metrics "$work/$mesh.msh" --field boundary --metrics-json "$work/$mesh.metrics.json"
      expect_rc 0
      "$python" - "$work/$mesh.convert.json" "$work/$mesh.metrics.json" <<'PY' || fail "$mesh: metrics and convert differ"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
bad = [(k, a[k], b[k]) for k in ("e_d", "e_g") if abs(a[k] - b[k]) > 1e-12 * max(1.0, abs(a[k]))]
sys.exit(print("convert vs metrics:", bad) or 1 if bad else 0)
PY
    done
    ;;
  tensor_vs_samples)
    # Issue 9's figure with Kirsch's stress (bench/tensor_vs_samples.py): the tensor attached gives an e_d against
    # the tensor at most that of its principal directions sent as samples, by quadify metrics and by numpy's eq. 7 on
    # the analytic tensor. Every run of the small plates where docs/QUALITY.md's table has it hold (each held in all
    # 11 runs with both fields turned by up to 0.02°; optimal a = 1 holds by construction). The 5 runs where it does
    # not hold (a = 0.5 or repair, the pairing's scatter) are explained there; a change to a pairing that flips a
    # run here is a change of that figure: remeasure with --table and say so.
    plate_hole=$data/plate_hole.msh delaunay=$data/plate_hole_delaunay.msh example=$here/../../examples/plate_with_hole.msh
    for run in "$plate_hole greedy 0.5" "$plate_hole greedy 1" "$plate_hole repair 1" "$plate_hole optimal 0.5" \
      "$plate_hole optimal 1" "$example greedy 0.5" "$example greedy 1" "$example repair 0.5" "$example optimal 1" \
      "$delaunay greedy 1" "$delaunay repair 0.5" "$delaunay repair 1" "$delaunay optimal 0.5" "$delaunay optimal 1"; do
      read -r mesh pairing weight <<<"$run"
      "$grpc_python" "$here/../../bench/tensor_vs_samples.py" --build "$(dirname "$(dirname "$client_bin")")" \
        --mesh "$mesh" --pairing "$pairing" --weight "$weight" --work "$work" --check >"$work/out.txt" 2>&1 ||
        fail "tensor vs samples, $(basename "$mesh") $pairing a = $weight: $(cat "$work/out.txt")"
      grep -q "PASS" "$work/out.txt" || fail "no verdict: $(cat "$work/out.txt")"
    done
    ;;
  metrics_surface)
    # A curved surface's output measured by `quadify metrics` (its own triangles, each quad cut along q1–q3, carry
    # the field) as the server measured it while converting: a constant direction, the default boundary field, and
    # a tensor attached per vertex (attach_field.py) read from the output or from the input with --field-file.
    "$grpc_python" "$here/attach_field.py" "$data/surfaces/hood.msh" "$work/hood.vtk" 2>/dev/null ||
      fail "attach_field.py failed"
    start_server
    for field in direction:1,0.3,0.2 boundary point-data:stress:tensor; do
      client convert "$work/hood.vtk" -o "$work/out.vtk" --server "$address" --field "$field" \
        --metrics-json "$work/convert.json"
      expect_rc 0
      client metrics "$work/out.vtk" --field "$field" --metrics-json "$work/metrics.json" \
        $([ "${field%%:*}" = point-data ] && echo --field-file "$work/hood.vtk")
      expect_rc 0
      "$python" - "$work/convert.json" "$work/metrics.json" <<'PY' || fail "$field: metrics and convert differ"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
keys = ("e_d", "e_g", "max_e_g", "e_t", "min_scaled_jacobian", "max_warp_deg", "max_aspect_ratio")
bad = [(k, a[k], b[k]) for k in keys if abs(a[k] - b[k]) > 1e-12 * max(1.0, abs(a[k]))]
bad += [(k, a[k], b[k]) for k in ("quads", "triangles", "vertices") if a[k] != b[k]]
sys.exit(print("convert vs metrics:", bad) or 1 if bad else 0)
PY
    done
    expect_server_stops
    client metrics "$work/out.vtk" --field cell-data:sigma --field-file "$work/hood.vtk"
    expect_rc 2
    expect_stderr "cell data is read per triangle"
    client metrics "$work/out.vtk" --field uniform:30
    expect_rc 3
    expect_stderr "is a grid in the plane"
    ;;
  metrics_degenerate_quads)
    # An inverted and a zero-area quad take nothing away from the field: e_d is eq. 7 on every quad, computed
    # here by hand at 30° (edges along an axis give cos 30°, the bow tie's sides (±1, ±1)/√2 give cos 15°).
    client metrics "$data/e2e/degenerate_quads.obj" --field uniform:30 --metrics-json "$work/metrics.json"
    expect_rc 0
    "$python" - "$work/metrics.json" <<'PY' || fail "e_d of the degenerate quads is wrong"
import json, math, sys
m = json.load(open(sys.argv[1]))
k = 2 + math.sqrt(2)
axis, bow_tie = k * (1 - math.cos(math.pi / 6)), k * (1 - (math.cos(math.pi / 6) + math.cos(math.pi / 12)) / 2)
want = (2 * axis + bow_tie) / 3
ok = m["quads"] == 3 and m["inverted_elements"] == 2 and abs(m["e_d"] - want) < 1e-9
sys.exit(0 if ok else print("want e_d", want, "got", m) or 1)
PY
    # The harmonic field needs a valid triangulation: said, not measured as 0.
    client metrics "$data/e2e/degenerate_quads.obj" --field boundary:laplace
    expect_rc 3
    expect_stderr "boundary:laplace"
    # Finite coordinates whose differences overflow cannot be measured: said, not measured as NaN.
    printf 'v -1e308 0 0\nv 1e308 0 0\nv 1e308 1 0\nv -1e308 1 0\nf 1 2 3 4\n' >"$work/wide.obj"
    for spec in uniform:30 boundary circular:0,0; do
      client metrics "$work/wide.obj" --field "$spec"
      expect_rc 3
      expect_stderr "span more than a double"
    done
    ;;
  bench_mix)
    # Two seconds of four clients on three meshes, a fifth of the calls malformed and a fifth deadline-limited or
    # cancelled: the report's counts add up, each class gets its status, nothing unexpected (check_bench.py).
    start_server
    meshes=("$data/plate_hole.msh" "$data/annulus.msh" "$data/l_shape.msh")
    client bench --server "$address" --clients 4 --duration 2 --mesh "${meshes[@]}" --field uniform:30 \
      --malformed-fraction 0.2 --cancel-fraction 0.2 --json "$work/bench.json"
    expect_rc 0
    grep -q "^unexpected statuses: 0$" "$work/out.txt" || fail "no summary: $(cat "$work/out.txt")"
    "$python" "$here/check_bench.py" "$work/bench.json" 9 || fail "bench report does not hold together"
    if grep -q $'\r' "$work/err.txt"; then fail "a progress line went to a stderr that is not a terminal"; fi
    # On a terminal, a progress line rewritten in place.
    timeout 60 script -qec "'$client_bin' bench --server $address --clients 2 --duration 1 --mesh '$data/l_shape.msh'" \
      /dev/null >"$work/tty.txt" || fail "bench on a terminal failed"
    grep -q $'\r *[0-9.]* / 1 s .* requests .*/s' "$work/tty.txt" || fail "no progress line: $(cat -v "$work/tty.txt")"
    # Admission control refusing as busy is expected of any class, counted apart.
    stop_server
    start_server --max-queue 1
    client bench --server "$address" --clients 8 --duration 1 --mesh "$data/l_shape.msh" --cancel-fraction 0.2 \
      --json "$work/busy.json"
    expect_rc 0
    "$python" - "$work/busy.json" <<'PY' || fail "no busy refusal counted as expected: $(cat "$work/out.txt")"
import json, sys
r = json.load(open(sys.argv[1]))
busy = sum(c["expected"].get("RESOURCE_EXHAUSTED:busy", 0) for c in r["classes"].values())
sys.exit(0 if busy > 0 and r["unexpected"] == 0 and r["status_counts"]["RESOURCE_EXHAUSTED"] == busy else 1)
PY
    # Unreadable mesh, unreachable server.
    client bench --server "$address" --duration 1 --mesh "$work/missing.msh"
    expect_rc 3
    expect_server_stops
    client bench --server "$address" --duration 1 --mesh "${meshes[0]}"
    expect_rc 4
    expect_stderr "cannot reach the server"
    ;;
  *)
    fail "unknown case"
    ;;
esac
expect_server_stops
echo "ok [$case_name]"
