#!/usr/bin/env bash
# The shm network profile (same host): on Fast DDS the talker and the listener exchange poses
# through shared memory (its segments appear in /dev/shm, owned by our processes); every UDP
# socket of ours is on 127.0.0.1 (discovery starts there); a talker killed with kill -9 in the
# middle of writing leaves nothing that stops the next run, started right after, from talking
# at once (and `fastdds shm clean` removes the segment it left); a Cyclone DDS listener on the shm profile hears a Fast DDS talker over loopback UDP
# and says why.
# Usage: shm_test.sh BIN_DIR SOURCE_DIR
set -u
source "$2/tests/support/checks.sh"
test_init "$@"
at_exit() { for p in ${talker:-} ${talker2:-}; do kill -9 "$p" 2> /dev/null; done; }
d=230

segments_of() {  # /dev/shm files that process $1 has mapped (Fast DDS's SHM segments and ports)
  grep -c "/dev/shm/fastrtps_" "/proc/$1/maps" 2> /dev/null || echo 0
}
"$bin/swarm-demo" talk --backend fast --network shm --domain $d --rate 200 > "$run/talker.out" 2>&1 &
talker=$!
expect 0 "vehicle_id" -- "$bin/swarm-echo" swarm/mocap/pose --backend fast --network shm --domain $d --count 20 --timeout 20
n=$(segments_of "$talker")
[[ $n -gt 0 ]]
check "the Fast DDS talker maps shared-memory segments ($n mappings of /dev/shm/fastrtps_*)" $?
off=$(ss -uanp 2> /dev/null | grep "pid=$talker," | grep -vc "127.0.0.1:")
[[ $off -eq 0 ]]
check "every UDP socket of the talker is on 127.0.0.1 ($off elsewhere)" $?
# kill -9 while it writes at 200 Hz, then a new pair at once.
dead_segments=$(grep -o "/dev/shm/fastrtps_[0-9a-f]*$" "/proc/$talker/maps" | sort -u)
kill -9 "$talker"
wait "$talker" 2> /dev/null
talker=
"$bin/swarm-demo" talk --backend fast --network shm --domain $d --rate 200 > "$run/talker2.out" 2>&1 &
talker2=$!
expect 0 "vehicle_id" -- "$bin/swarm-echo" swarm/mocap/pose --backend fast --network shm --domain $d --count 20 --timeout 20
[[ $(segments_of "$talker2") -gt 0 ]]
check "the run after the kill -9 talks through shared memory again" $?
# Mixed vendors on shm: a Cyclone listener hears the Fast DDS talker over loopback UDP (Fast DDS
# offers it UDP beside SHM; Cyclone stays on UDP) and its log says why.
expect 0 "Cyclone DDS 0.10 stays on loopback UDP" -- "$bin/swarm-echo" swarm/mocap/pose --backend cyclone --network shm \
  --domain $d --count 5 --timeout 20 --log-level info
kill "$talker2" 2> /dev/null
wait "$talker2" 2> /dev/null
talker2=

# What the killed talker left in /dev/shm: Fast DDS's own tool removes it (fastdds-tools).
if command -v fastdds > /dev/null; then
  timeout 30 fastdds shm clean > "$run/clean.out" 2>&1
  left=0
  for f in $dead_segments; do [[ -e $f ]] && left=$((left + 1)); done
  [[ -n $dead_segments && $left -eq 0 ]]
  check "fastdds shm clean removes the killed talker's segment ($(wc -w <<< "$dead_segments") mapped, $left left)" $?
fi

echo "$passes passed, $failures failed"
[[ $failures -eq 0 ]]
