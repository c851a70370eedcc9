#!/usr/bin/env bash
# Benchmark (prints figures): one process per agent in real time at a 10 Hz decision rate
# (the bridge at 10 Hz, agents deciding every 0.1 s), for 3v3, 10v10 and 25v25 (or the
# sizes given). Nobody is destroyed (tests/agent/no-hits.yaml: missiles always miss), so
# every agent works through every tick: the worst case. For each size:
#   - memory per agent process (PSS from /proc/PID/smaps_rollup) and in total;
#   - CPU per agent, of all agents, of the bridge (share of one core over a 10 s window
#     that starts 2 s after the match's first tick);
#   - the bridge's exact counts over the whole match (ticks 1..end): commands due (one per
#     vehicle per tick), commands late (not there when their tick ran: the agent missed its
#     100 ms), and velocity-command deadlines missed (DDS, 0.5 s);
#   - the load average when the size started.
# The match starts when every agent has answered the first tick (bridge --start-together)
# and ends by itself at --max-steps, before the processes are stopped: nothing of the start
# or of the stop is counted.
# With VIEW=N: `swarm view` runs beside the match with N clients (view_probe, every channel):
# its CPU over the same window, and the latency from publication to the socket it reports.
# With TEAM_RELAY=1: the team relay (`swarm launch --team-relay`) carries the agents' states,
# and its CPU is shown beside the bridge's.
# Usage: [VIEW=N] [TEAM_RELAY=1] bench/agents_realtime.sh [BIN_DIR] [SIZES...]   (from the repository root; DDS on
# loopback: run it in a network namespace of your own when others use the machine)
set -u
bin=${1:-build/bin}
shift || true
sizes=${*:-3 10 25}
hz=$(getconf CLK_TCK)
steps=200  # 20 s of match at 10 Hz
ticks() { for p in "$@"; do awk '{print $14 + $15}' "/proc/$p/stat" 2>/dev/null; done | awk '{s += $1} END {print s + 0}'; }
for n in $sizes; do
  run=$(mktemp -d)
  domain=$((n <= 40 ? 190 + n : 100 + n))  # (domain ids stop at 230)
  load=$(cut -d' ' -f1-3 /proc/loadavg)
  "$bin/swarm-launch" deploy/manifests/3v3.yaml --realtime --team-size "$n" --decision-period 0.1 --matches 1 \
    --scenario tests/agent/no-hits.yaml --max-steps $steps --domain $domain --run-dir "$run" --log-level info \
    --timeout 120 $([[ ${TEAM_RELAY:-0} == 1 ]] && echo --team-relay) > "$run/launch.out" 2>&1 &
  launch=$!
  view_pid=""
  if [[ -n ${VIEW:-} ]]; then
    port=$((21000 + n))
    "$bin/swarm-view" --domain $domain --port $port --duration 90 > "$run/view.out" 2>&1 &
    view_pid=$!
    for _ in $(seq 100); do grep -q "channels on ws" "$run/view.out" 2>/dev/null && break; sleep 0.1; done
    for _ in $(seq "$VIEW"); do "$bin/view_probe" $port 30 1 '*' > /dev/null 2>&1 & done
  fi
  for _ in $(seq 600); do  # the first tick (up to 60 s: agents start and discover each other)
    grep -q "real time from now\|starting anyway" "$run/bridge.log" 2>/dev/null && break
    sleep 0.1
  done
  started=$(grep -o "real time from now\|starting anyway" "$run/bridge.log" 2>/dev/null | head -1)
  sleep 2
  agents=$(awk '$1 ~ /^agent/ {print $2}' "$run/pids.txt")
  bridge=$(awk '$1 == "bridge" {print $2}' "$run/pids.txt")
  relay=$(awk '$1 == "relay" {print $2}' "$run/pids.txt")
  a0=$(ticks $agents); b0=$(ticks $bridge); v0=$(ticks $view_pid); r0=$(ticks $relay); sleep 10
  a1=$(ticks $agents); b1=$(ticks $bridge); v1=$(ticks $view_pid); r1=$(ticks $relay)
  gone=0
  for p in $agents $bridge $relay; do [ -e "/proc/$p" ] || gone=$((gone + 1)); done
  pss=$(for p in $agents; do awk '/^Pss:/ {print $2}' "/proc/$p/smaps_rollup" 2>/dev/null; done |
        awk '{s += $1; n++; if ($1 > m) m = $1} END {printf "%.1f MB per agent (max %.1f), %.0f MB total", s / n / 1024, m / 1024, s / 1024}')
  cpu=$(awk -v a="$a0" -v b="$a1" -v c="$b0" -v d="$b1" -v n=$((2 * n)) -v hz="$hz" 'BEGIN {
        printf "CPU %.1f%% of a core per agent (%.0f%% all agents), bridge %.1f%%", 100 * (b - a) / hz / 10 / n,
               100 * (b - a) / hz / 10, 100 * (d - c) / hz / 10}')
  [[ -n $relay ]] && cpu="$cpu, relay $(awk -v a="$r0" -v b="$r1" -v hz="$hz" 'BEGIN {printf "%.1f%%", 100 * (b - a) / hz / 10}')"
  wait $launch
  rc=$?
  match=$(grep "^match " "$run/bridge.log" | head -1)
  field() { echo "$match" | awk -v k="$1" '{for (i = 1; i < NF; i++) if ($i == k) print $(i + 1)}'; }
  echo "${n}v${n}: $pss; $cpu; match: $(field ticks) ticks, $(field late_commands) of $(field commands_due) commands late," \
       "$(field deadline_missed) velocity deadlines missed; first tick: ${started:-never}; launch exit $rc; load $load"
  [ $gone -gt 0 ] && echo "  (CPU and PSS figures invalid: $gone processes had ended before the window closed)"
  if [[ -n $view_pid ]]; then
    kill -INT "$view_pid"
    wait "$view_pid"
    echo "  swarm view with $VIEW clients: CPU $(awk -v a="$v0" -v b="$v1" -v hz="$hz" 'BEGIN {printf "%.1f%%", 100 * (b - a) / hz / 10}') of a core;" \
         "$(grep -h "^latency" "$run/view.out"); $(grep -h "clients (" "$run/view.out")"
  fi
  rm -rf "$run"
done
