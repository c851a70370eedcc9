#!/usr/bin/env bash
# `swarm view` beside a real-time 3v3 match on Cyclone: a WebSocket client (view_probe)
# subscribes to poses, a team's agent states, combat events, the scene and the metrics; every
# cdr message decodes with our codec under the advertised omgidl schema, the scene shows the
# six vehicles; the page answers on the same port; bad flags are refused with the flag named.
# With deploy/setup.sh's tooling (deploy/npm) also: Foxglove's own client (@foxglove/ws-protocol)
# and CDR reader decode every channel, and the page draws the match in Debian's Chromium.
# Usage: view_match_test.sh BIN_DIR SOURCE_DIR
set -u
source "$2/tests/support/checks.sh"
test_init "$@"
at_exit() {
  [[ -n ${view:-} ]] && kill -INT "$view" 2>/dev/null
  [[ -n ${launch:-} ]] && kill -INT "$launch" 2>/dev/null
  wait 2>/dev/null
}

d=154
port=$((20000 + RANDOM % 20000))
"$bin/swarm-view" --domain $d --port $port --duration 120 > "$run/view.out" 2>&1 &
view=$!
wait_for 20 "the view to listen" -- log_has "$run/view.out" "channels on ws://127.0.0.1:$port/"
check "swarm view listens on 127.0.0.1" $?
"$bin/swarm-launch" tests/agent/pfsm-template.yaml --realtime --matches 3 --seed 3 --run-dir "$run/m" \
  --domain $d --log-level warn > "$run/launch.out" 2>&1 &
launch=$!

timeout 90 "$bin/view_probe" $port 60 5 swarm/mocap/pose red/swarm/agent/state swarm/world/status \
  swarm/view/scene swarm/view/metrics > "$run/probe.out" 2>&1
check "the probe got and decoded every channel it asked for" $?
cat "$run/probe.out"
grep -q "^scene: 6 vehicles" "$run/probe.out"
check "the scene shows the six vehicles" $?

if command -v node > /dev/null && [[ -d deploy/npm/node_modules/@foxglove/ws-protocol ]]; then
  timeout 60 node tests/view/view_check.mjs ws://127.0.0.1:$port 12 100 > "$run/foxglove.out" 2>&1
  check "Foxglove's client and CDR reader decode 100 messages of every active channel" $?
  grep -E "^ws:|messages, " "$run/foxglove.out"
  if [[ -x /usr/bin/chromium ]]; then
    timeout 120 node tests/view/view_browser.mjs "http://127.0.0.1:$port/" "$run/view.png" 40 reconnect \
      > "$run/browser.out" 2>&1 &
    browser=$!
    wait_for 60 "the page to draw" -- log_has "$run/browser.out" "^drawn"
    check "the page draws the match in Chromium" $?
    # The server goes and comes back on the same port: the open page reconnects by itself.
    kill -INT "$view"
    wait "$view"
    "$bin/swarm-view" --domain $d --port $port --duration 120 > "$run/view2.out" 2>&1 &
    view=$!
    wait "$browser"
    check "the page reconnects to a restarted server" $?
    cat "$run/browser.out"
  else
    echo "skipped: the browser check (no /usr/bin/chromium; deploy/setup.sh installs it)"
  fi
else
  echo "skipped: Foxglove's client and the browser (no node, or no deploy/npm/node_modules: deploy/setup.sh)"
fi

page=$(timeout 10 curl -s "http://127.0.0.1:$port/" 2>/dev/null || python3 -c "
import urllib.request; print(urllib.request.urlopen('http://127.0.0.1:$port/', timeout=5).read().decode())")
grep -q "foxglove.websocket.v1" <<<"$page"
check "the page is served on the same port" $?

kill -INT "$view"
wait_for 20 "the view to stop" -- bash -c "! kill -0 $view 2>/dev/null"
check "Ctrl-C stops the view" $?
wait "$view"
check "and it exits 0" $?
view=
grep -q "^swarm/view/scene" "$run/view.out" || grep -q "^swarm/view/scene" "$run/view2.out"
check "its summary lists the channels it sent" $?

expect 2 "--max-rate swarm/nothing=3: no topic swarm/nothing" -- "$bin/swarm-view" --max-rate swarm/nothing=3
expect 2 "--max-rate swarm/camera/image=0: 0 is out of range" -- "$bin/swarm-view" --max-rate swarm/camera/image=0
expect 2 "--max-rate swarm/camera/image=fast: fast is not a number" -- "$bin/swarm-view" --max-rate swarm/camera/image=fast
expect 2 "--address no-such-if0: not an IP address" -- "$bin/swarm-view" --address no-such-if0
expect 2 "--port" -- "$bin/swarm-view" --port 70000

kill -INT "$launch" 2>/dev/null
wait "$launch" 2>/dev/null
launch=
leftovers $d
check "no process left" $?
echo "$passes passed, $failures failed"
exit $failures
