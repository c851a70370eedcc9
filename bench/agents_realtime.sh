#!/usr/bin/env bash
# Benchmark (prints figures): one process per agent in real time at a 10 Hz decision rate
# (the bridge at 10 Hz, agents deciding every 0.1 s), for 3v3, 10v10 and 25v25. For each
# size: memory per agent process (PSS from /proc/PID/smaps_rollup), total PSS, CPU per agent
# (share of one core over a 10 s window) and the bridge's missed velocity-command deadlines.
# Usage: bench/agents_realtime.sh [BIN_DIR]   (from the repository root)
set -u
bin=${1:-build/bin}
for n in 3 10 25; do
  run=$(mktemp -d)
  domain=$((190 + n))
  "$bin/swarm-launch" deploy/manifests/3v3.yaml --realtime --team-size $n --decision-period 0.1 --matches 1 --domain $domain \
    --run-dir "$run" --log-level warn --timeout 60 > "$run/launch.out" 2>&1 &
  launch=$!
  sleep 6  # start-up and discovery
  pids=$(awk '$1 ~ /^agent/ {print $2}' "$run/pids.txt")
  ticks() { for p in $pids; do awk '{print $14 + $15}' /proc/$p/stat 2>/dev/null; done | awk '{s += $1} END {print s}'; }
  t0=$(ticks); sleep 10; t1=$(ticks)
  pss=$(for p in $pids; do awk '/^Pss:/ {print $2}' /proc/$p/smaps_rollup 2>/dev/null; done |
        awk '{s += $1; n++; if ($1 > m) m = $1} END {printf "%.1f MB per agent (max %.1f), %.0f MB total", s / n / 1024, m / 1024, s / 1024}')
  hz=$(getconf CLK_TCK)
  cpu=$(awk -v a="$t0" -v b="$t1" -v n=$((2 * n)) -v hz="$hz" 'BEGIN {printf "%.1f%% of a core per agent (%.0f%% total)", 100 * (b - a) / hz / 10 / n, 100 * (b - a) / hz / 10}')
  kill -INT $launch; wait $launch 2>/dev/null
  missed=$(grep -o "requested-deadline-missed (total [0-9]*)" "$run/bridge.log" | grep -o "[0-9]*" | sort -n | tail -1)
  echo "${n}v${n}: $pss; $cpu; bridge: ${missed:-0} missed velocity-command deadlines (0.5 s); load $(cut -d' ' -f1 /proc/loadavg)"
  rm -rf "$run"
done
