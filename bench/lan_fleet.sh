#!/usr/bin/env bash
# Benchmark (prints figures): the 3v3 fleet of deploy/fleets/lan-3v3.yaml across a LAN of
# network namespaces (tests/lan/netns.sh; needs root), each vendor with and without DDS
# Security, RUNS lockstep matches each:
#  - discovery: from starting every host's `swarm launch --host` to the bridge's first tick
#    answered by all six vehicles (every agent found the bridge and its teammates, the
#    bridge found every agent's commands; includes process start-up and one decision);
#  - decision round trip: clock of a tick -> that tick's velocity command, at the bridge,
#    per live vehicle and tick (sensors and clock out, the agent decides, command back),
#    median and p99 over each match; the median of the runs is printed.
# There is no command center yet (#5): P comes from the agents' rule template, so the
# round trip is observation -> decision -> command without the network's hop.
# Usage: bench/lan_fleet.sh [BIN_DIR] [RUNS]   (from the repository root)
set -u
LAN_BIN=${1:-build/bin}
runs=${2:-3}
source tests/lan/netns.sh
run=$(mktemp -d)
trap 'lan_down; rm -rf "$run"' EXIT
fleet=deploy/fleets/lan-3v3.yaml
lan_up $fleet || { echo "could not build the namespaced LAN"; exit 1; }
"$LAN_BIN/swarm-security" init $fleet --out "$run/sec" > /dev/null || exit 1
field() { awk -v k="$1" '/^match/ {for (i = 1; i < NF; i++) if ($i == k) print $(i + 1)}' "$2"; }
median() { sort -g | awk '{a[NR] = $1} END {if (NR) print a[int((NR + 1) / 2)]; else print "-"}'; }

printf "%-8s %-9s %5s  %-28s %-16s %-16s %s\n" vendor security runs "discovery s (median, max)" "rtt p50 ms" "rtt p99 ms" "outcome"
for vendor in cyclone fast; do
  for security in off on; do
    f="$run/$vendor-$security.yaml"
    sed "s/^backend: cyclone/backend: $vendor/" $fleet > "$f"
    [[ $security == on ]] && sed -i "s|^security: none|security: $run/sec|" "$f"
    : > "$run/disc" ; : > "$run/p50" ; : > "$run/p99"; outcomes=""
    for ((k = 1; k <= runs; k++)); do
      d="$run/$vendor-$security-$k"
      t0=$(date +%s.%N)
      for h in "${LAN_HOSTS[@]}"; do
        [[ $h == sim ]] && continue
        lan_start "$h" "$f" --run-dir "$d/$h" --log-level warn --timeout 120 > /dev/null 2>&1
      done
      lan_start sim "$f" --run-dir "$d/sim" --matches 1 --seed 1 --log-level warn --timeout 100 > /dev/null 2>&1
      wait "${LAN_PID[sim]}"
      LAN_PID[sim]=
      lan_stop red1 red2 red3 blue1 blue2 blue3 base
      b="$d/sim/bridge.log"
      t1=$(field first_tick_unix_s "$b")
      [[ -n $t1 ]] && awk -v a="$t0" -v b="$t1" 'BEGIN {printf "%.3f\n", b - a}' >> "$run/disc"
      field rtt_p50_ms "$b" >> "$run/p50"
      field rtt_p99_ms "$b" >> "$run/p99"
      outcomes+="$(field outcome "$b" | sed 's/OUTCOME_//') "
    done
    printf "%-8s %-9s %5s  %-28s %-16s %-16s %s\n" "$vendor" "$security" "$runs" \
      "$(median < "$run/disc"), $(sort -g "$run/disc" | tail -1)" "$(median < "$run/p50")" "$(median < "$run/p99")" "$outcomes"
  done
done
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg) on $(nproc) cores"
