#!/usr/bin/env bash
# Benchmark (prints figures): the 3v3 fleet of deploy/fleets/lan-3v3.yaml (red PFSM-DRL with
# its command center on the base station, blue FSM) across a LAN of network namespaces
# (tests/deploy/lan/netns.sh; needs root), each vendor without and with DDS Security, RUNS lockstep
# matches each:
#  - discovery: from starting every host's `swarm launch --host` to the bridge's first tick
#    answered by all six vehicles (every agent found the bridge, its teammates and, for red,
#    the command center; the bridge found every agent's commands; includes process start-up,
#    the model's loading and one decision);
#  - decision round trip: clock of a tick -> that tick's velocity command, at the bridge, per
#    live vehicle and tick, median and p99 over each match (all ticks); then on decision ticks
#    only: red's (sensors and clock out, observation -> center -> P -> agent decision ->
#    command back: the P hop included) and blue's (the same without a command center).
#    The median over the runs is printed; the cases take turns, run by run.
#  - starts that did not get every vehicle's first command within the bridge's 30 s wait
#    (late ticks > 0 on tick 0): "slow starts".
# CASES: VENDOR:SECURITY words; SECURITY is off, on (the default governance of `swarm
# security init`: discovery, liveliness, submessages and payloads encrypted), or one of
#   meta-sign   payloads encrypted, submessages signed (GMAC), discovery encrypted
#   meta-none   payloads encrypted, submessages unprotected, discovery encrypted
#   disc-sign   payloads encrypted, submessages unprotected, discovery signed
#   rtps-sign   payloads encrypted, submessages unprotected, discovery encrypted, every
#               RTPS message signed as a whole
#  - "late": runs with a lockstep tick that waited out its timeout (some vehicle's command or
#    a teammate's report missing: a pair that did not talk); "remade": agents that made their
#    DDS participant again because the bridge's clock writer never matched (with security:
#    AgentNodeOptions::remake_without_clock_s), summed over the runs.
# Usage: bench/lan_fleet.sh [BIN_DIR] [RUNS] [CASES...]   (from the repository root;
#        SWL_KEEP=DIR keeps every run's logs there; SWL_MAX_STEPS=N ends each match after N
#        steps: a loop of starts, e.g. `SWL_MAX_STEPS=40 bench/lan_fleet.sh build/bin 100 fast:on`)
#        default CASES: cyclone:off cyclone:on fast:off fast:on
set -u
LAN_BIN=${1:-build/bin}
runs=${2:-3}
if [[ $# -ge 2 ]]; then shift 2; else shift $#; fi
cases=("$@")
[[ ${#cases[@]} -gt 0 ]] || cases=(cyclone:off cyclone:on fast:off fast:on)
source tests/deploy/lan/netns.sh
run=$(mktemp -d)
trap 'lan_down; rm -rf "$run"' EXIT
fleet=deploy/fleets/lan-3v3.yaml
# Check the cases before anything starts.
for c in "${cases[@]}"; do
  [[ ${c%%:*} == cyclone || ${c%%:*} == fast ]] || { echo "case '$c': vendor must be cyclone or fast"; exit 2; }
  case ${c#*:} in off | on | meta-sign | meta-none | disc-sign | rtps-sign) ;;
    *) echo "case '$c': security must be off, on, meta-sign, meta-none, disc-sign or rtps-sign"; exit 2 ;;
  esac
done
lan_up $fleet || { echo "could not build the namespaced LAN"; exit 1; }
field() { awk -v k="$1" '/^match/ {for (i = 1; i < NF; i++) if ($i == k) print $(i + 1)}' "$2"; }
median() { sort -g | awk '{a[NR] = $1} END {if (NR) print a[int((NR + 1) / 2)]; else print "-"}'; }
# sec_dir SECURITY: the folder of `swarm security init` for that governance (made once).
sec_dir() {
  local d="$run/sec-$1" flags=()
  case $1 in
    meta-sign) flags=(--metadata-protection sign) ;;
    meta-none) flags=(--metadata-protection none) ;;
    disc-sign) flags=(--metadata-protection none --discovery-protection sign) ;;
    rtps-sign) flags=(--metadata-protection none --rtps-protection sign) ;;
  esac
  [[ -d $d ]] || "$LAN_BIN/swarm-security" init $fleet --out "$d" "${flags[@]}" > /dev/null || return 1
  echo "$d"
}

printf "%-8s %-10s %4s  %-20s %-15s %-15s %-15s %-9s %-5s %-5s %-6s %s\n" vendor security runs "discovery s (max)" \
  "rtt p50/p99" "red+P p50/p99" "blue p50/p99" "P served" "slow" "late" "remade" "outcomes"
# The cases take turns (run 1 of every case, then run 2, ...), so that a change in the
# machine's load (2 shared cores) falls on every case alike.
declare -A slow late remade outcomes
steps=()
[[ -n ${SWL_MAX_STEPS:-} ]] && steps=(--max-steps "$SWL_MAX_STEPS")
for c in "${cases[@]}"; do
  vendor=${c%%:*} security=${c#*:}
  f="$run/$vendor-$security.yaml"
  sed "s/^backend: cyclone/backend: $vendor/" $fleet > "$f"
  if [[ $security != off ]]; then
    sd=$(sec_dir "$security") || { echo "swarm security init failed"; exit 1; }
    sed -i "s|^security: none|security: $sd|" "$f"
  fi
  mkdir -p "$run/fig/$c"
  slow[$c]=0 late[$c]=0 remade[$c]=0 outcomes[$c]=""
done
for ((k = 1; k <= runs; k++)); do
  for c in "${cases[@]}"; do
    vendor=${c%%:*} security=${c#*:}
    f="$run/$vendor-$security.yaml" o="$run/fig/$c"
    d="$run/$vendor-$security-$k"
    t0=$(date +%s.%N)
    for h in "${LAN_HOSTS[@]}"; do
      [[ $h == sim ]] && continue
      lan_start "$h" "$f" --run-dir "$d/$h" --log-level info --timeout 120 > /dev/null 2>&1
    done
    lan_start sim "$f" --run-dir "$d/sim" --matches 1 --seed 1 "${steps[@]}" --log-level warn --timeout 100 > /dev/null 2>&1
    wait "${LAN_PID[sim]}"
    LAN_PID[sim]=
    lan_stop red1 red2 red3 blue1 blue2 blue3 base
    b="$d/sim/bridge.log"
    t1=$(field first_tick_unix_s "$b")
    [[ -n $t1 ]] && awk -v a="$t0" -v b="$t1" 'BEGIN {printf "%.3f\n", b - a}' >> "$o/disc"
    field rtt_p50_ms "$b" >> "$o/p50"
    field rtt_p99_ms "$b" >> "$o/p99"
    field red_decision_rtt_p50_ms "$b" >> "$o/rp50"
    field red_decision_rtt_p99_ms "$b" >> "$o/rp99"
    field blue_decision_rtt_p50_ms "$b" >> "$o/bp50"
    field blue_decision_rtt_p99_ms "$b" >> "$o/bp99"
    grep -ho "[0-9]* P served," "$d"/red[123]/agent-0[123].log 2> /dev/null | awk '{s += $1} END {print s + 0}' >> "$o/served"
    grep -q "tick 0 ran without every vehicle's command" "$b" 2> /dev/null && slow[$c]=$((slow[$c] + 1))
    [[ $(field late_ticks "$b") =~ ^[1-9] ]] && late[$c]=$((late[$c] + 1))
    remade[$c]=$((remade[$c] + $(cat "$d"/*/*.log 2> /dev/null | grep -c "making its DDS participant again")))
    outcomes[$c]+="$(field outcome "$b" | sed 's/OUTCOME_//') "
    [[ -n ${SWL_KEEP:-} ]] && mkdir -p "$SWL_KEEP" && cp -r "$d" "$SWL_KEEP/"
    rm -rf "$d"
  done
done
for c in "${cases[@]}"; do
  vendor=${c%%:*} security=${c#*:} o="$run/fig/$c"
  touch "$o"/{disc,p50,p99,rp50,rp99,bp50,bp99,served}
  printf "%-8s %-10s %4s  %-20s %-15s %-15s %-15s %-9s %-5s %-5s %-6s %s\n" "$vendor" "$security" "$runs" \
    "$(median < "$o/disc") ($(sort -g "$o/disc" | tail -1))" "$(median < "$o/p50")/$(median < "$o/p99")" \
    "$(median < "$o/rp50")/$(median < "$o/rp99")" "$(median < "$o/bp50")/$(median < "$o/bp99")" \
    "$(median < "$o/served")" "${slow[$c]}" "${late[$c]}" "${remade[$c]}" \
    "$(tr ' ' '\n' <<< "${outcomes[$c]}" | grep . | sort | uniq -c | awk '{printf "%s%s x%s", (NR > 1 ? ", " : ""), $2, $1}')"
done
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg) on $(nproc) cores"
