# A LAN in network namespaces, for the tests in tests/deploy/lan/ (source this file).
#
# lan_up FLEET: one namespace per host of the fleet file (named PREFIX<host>), each with
#   `lo` and one veth `eth0` holding the host's address (/24), the other end of every veth
#   on a Linux bridge `br0` in a switch namespace (PREFIX-sw). Nothing is added to the
#   machine's own namespace: the veths are created inside the namespaces.
# lan_down: stops what lan_start started (by pid) and deletes every namespace (idempotent;
#   the tests call it from their EXIT trap).
# lan_attach NAME ADDRESS: one more namespace on the same switch that is not a host of the fleet
#   (an intruder, a laptop), with `lo` and `eth0` as the hosts have; lan_ns NAME names it.
# lan_start HOST ARGS...: `swarm launch --host HOST ARGS...` inside HOST's namespace, in the
#   background; its pid is in LAN_PID[HOST].
# lan_loss PERCENT: every host drops that share of the packets it receives on eth0
#   (iptables' statistic match; netem is not in every kernel).
# Needs root (CAP_NET_ADMIN), `ip` (iproute2); lan_loss needs iptables.
# Exit code 77 (ctest's SKIP_RETURN_CODE) when namespaces cannot be made here.

LAN_PREFIX="swl-$$-"
LAN_HOSTS=()
LAN_EXTRA=()
declare -A LAN_ADDR LAN_PID

lan_skip() {
  echo "SKIP: $*"
  exit 77
}

lan_check_tools() {
  [[ $(id -u) -eq 0 ]] || lan_skip "network namespaces need root (CAP_NET_ADMIN); run the LAN tests as root"
  command -v ip > /dev/null || lan_skip "'ip' (iproute2) is not installed"
  ip netns add "${LAN_PREFIX}probe" 2> /dev/null || lan_skip "'ip netns add' is not permitted here"
  ip netns del "${LAN_PREFIX}probe"
}

# The hosts and addresses of a fleet file ("  - {name: N, address: A, ...}" lines).
lan_read_fleet() {
  local name addr
  while read -r name addr; do
    LAN_HOSTS+=("$name")
    LAN_ADDR[$name]=$addr
  done < <(sed -n 's/^ *- *{ *name: *\([A-Za-z0-9_-]*\), *address: *\([0-9.]*\).*/\1 \2/p' "$1")
  [[ ${#LAN_HOSTS[@]} -gt 0 ]] || { echo "FAIL: no hosts read from $1"; exit 1; }
}

# lan_plug NAME ADDRESS PORT: NAME's namespace with `lo` and an `eth0` holding ADDRESS/24, the
# veth's other end PORT on the switch's bridge.
lan_plug() {
  local ns="${LAN_PREFIX}$1" sw="${LAN_PREFIX}sw"
  ip netns add "$ns" || return 1
  ip -n "$ns" link set lo up
  ip link add eth0 netns "$ns" type veth peer name "$3" netns "$sw" || return 1
  ip -n "$sw" link set "$3" master br0 up
  ip -n "$ns" addr add "$2/24" dev eth0
  ip -n "$ns" link set eth0 up
}

lan_up() {
  lan_check_tools
  lan_read_fleet "$1"
  local sw="${LAN_PREFIX}sw" h i=0
  ip netns add "$sw" || return 1
  ip -n "$sw" link set lo up
  ip -n "$sw" link add br0 type bridge mcast_snooping 0 || return 1
  ip -n "$sw" link set br0 up
  for h in "${LAN_HOSTS[@]}"; do
    lan_plug "$h" "${LAN_ADDR[$h]}" "p$i" || return 1
    i=$((i + 1))
  done
}

lan_ns() { echo "${LAN_PREFIX}$1"; }

lan_attach() {
  lan_plug "$1" "$2" "x${#LAN_EXTRA[@]}" || return 1
  LAN_EXTRA+=("$1")  # (lan_down removes it with the hosts)
  LAN_ADDR[$1]=$2
}

lan_start() {
  local h=$1
  shift
  ip netns exec "$(lan_ns "$h")" "$LAN_BIN/swarm-launch" --host "$h" "$@" &
  LAN_PID[$h]=$!
}

# lan_stop HOST...: SIGINT to those hosts' launches (they stop their children), then wait.
lan_stop() {
  local h
  for h in "$@"; do [[ -n ${LAN_PID[$h]:-} ]] && kill -INT "${LAN_PID[$h]}" 2> /dev/null; done
  for h in "$@"; do
    [[ -n ${LAN_PID[$h]:-} ]] && wait "${LAN_PID[$h]}" 2> /dev/null
    LAN_PID[$h]=
  done
  return 0
}

lan_loss() {
  command -v iptables > /dev/null || { echo "FAIL: iptables is not installed (deploy/packages.txt)"; return 1; }
  local p h
  p=$(awk -v x="$1" 'BEGIN {printf "%.4f", x / 100}')
  for h in "${LAN_HOSTS[@]}"; do
    ip netns exec "$(lan_ns "$h")" iptables -A INPUT -i eth0 -m statistic --mode random --probability "$p" -j DROP ||
      return 1
  done
}

# Packets dropped by lan_loss, summed over the hosts.
lan_dropped() {
  local h
  for h in "${LAN_HOSTS[@]}"; do
    ip netns exec "$(lan_ns "$h")" iptables -L INPUT -v -n -x 2> /dev/null | awk '/statistic/ {print $1}'
  done | awk '{s += $1} END {print s + 0}'
}

# lan_in_process DIR: "1 OUTCOME ticks" of the fleet's match (manifests/3v3-pfsm.yaml,
# seed 1: red PFSM-DRL with the shipped model vs blue FSM) played in process (swarm eval).
lan_in_process() {
  timeout 120 "$LAN_BIN/swarm-eval" --deciders pfsm-drl --sizes 3 --games 1 --seed 1 --sides red \
    --model models/pfsm-drl.pt -o "$1" --no-plots --log-level warn > /dev/null 2>&1
  awk -F, 'NR == 1 {for (i = 1; i <= NF; i++) c[$i] = i; next}
    NR == 2 {x = $c["outcome"]; o = (x == "red") ? "OUTCOME_RED_WIN" : (x == "blue") ? "OUTCOME_BLUE_WIN" : "OUTCOME_DRAW"
    print 1, o, $c["ticks"]}' "$1/games.csv" 2> /dev/null
}

lan_down() {
  local h pid
  for h in "${!LAN_PID[@]}"; do
    pid=${LAN_PID[$h]:-}
    [[ -n $pid ]] && kill -TERM "$pid" 2> /dev/null && wait "$pid" 2> /dev/null
  done
  for h in "${LAN_HOSTS[@]}" "${LAN_EXTRA[@]}"; do
    # Anything still inside a namespace (a child that outlived its launch) dies with it.
    for pid in $(ip netns pids "$(lan_ns "$h")" 2> /dev/null); do kill -KILL "$pid" 2> /dev/null; done
    ip netns del "$(lan_ns "$h")" 2> /dev/null
  done
  ip netns del "${LAN_PREFIX}sw" 2> /dev/null
  return 0
}
