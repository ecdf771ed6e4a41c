# Sourced by the bench scripts. start_server ARG… starts $build/server/quadify-server on 127.0.0.1:0 with those
# arguments, its log in $server_log (default /dev/null), and sets $server (its pid) and $port; exits 1 if it does not
# listen within 10 s. cpu_seconds PID prints the user plus system CPU seconds the process has used so far.
start_server() {
  local listening
  listening=$(mktemp)
  "$build/server/quadify-server" --listen 127.0.0.1:0 "$@" >"$listening" 2>"${server_log:-/dev/null}" &
  server=$!
  port=""
  for _ in $(seq 1 200); do
    port=$(sed -n 's/^quadify-server listening on port \([0-9][0-9]*\)$/\1/p' "$listening")
    [ -n "$port" ] && break
    kill -0 "$server" 2>/dev/null || break
    sleep 0.05
  done
  rm -f "$listening"
  [ -n "$port" ] || { echo "$(basename "$0"): the server did not start" >&2; exit 1; }
}

cpu_seconds() { awk -v hz="$(getconf CLK_TCK)" '{print ($14 + $15) / hz}' "/proc/$1/stat"; }
