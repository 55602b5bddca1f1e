# Sourced by tests/web/run.sh and frame_compare.sh: `serve DIR PORT` serves
# DIR on 127.0.0.1:PORT until the calling script exits, and returns once
# the server answers (or after 5 s).
serve() {
  python3 -m http.server --bind 127.0.0.1 "$2" --directory "$1" >/dev/null 2>&1 &
  server=$!
  trap 'kill $server 2>/dev/null || true' EXIT
  for _ in $(seq 50); do
    curl -fs "http://127.0.0.1:$2/" >/dev/null 2>&1 && return 0
    sleep 0.1
  done
}
