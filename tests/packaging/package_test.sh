#!/usr/bin/env bash
# The Debian packages as a user gets them (issue #15): cpack builds swarm, swarm-center and
# swarm-dev from the build tree; the runtime package must not depend on libtorch or Python;
# dpkg installs all three; then, with the source and build trees hidden (a private mount
# namespace with an empty tmpfs over the source folder) and a clean environment, from an
# empty working directory: `swarm launch manifests/3v3-pfsm.yaml` finds the installed data,
# both examples/ build against the installed SDK (find_package(swarm)), a 3v3 match runs with
# red on the example plugin decider, and the minimal node drives a vehicle of `swarm bridge`.
# Last, the LAN test's fleet (tests/deploy/lan/) runs once from the installed programs.
# The packages are removed at the end (unless they were installed before the test).
# Usage: package_test.sh BIN_DIR SOURCE_DIR     (exit 77: skipped without root, dpkg or unshare)
set -u
source "$2/tests/support/checks.sh"
test_init "$@"
src=$(pwd)
build=$(dirname "$bin")
if [[ $(id -u) -ne 0 ]] || ! command -v dpkg-deb > /dev/null || ! command -v unshare > /dev/null; then
  echo "skipped: needs root, dpkg and unshare"
  exit 77
fi
preinstalled=$(dpkg-query -W -f='${Status}' swarm 2> /dev/null | grep -c "install ok installed")
at_exit() {
  [[ -n ${bridge_pid:-} ]] && kill "$bridge_pid" 2> /dev/null
  [[ $preinstalled -eq 0 ]] && dpkg --purge swarm-dev swarm-center swarm > /dev/null 2>&1
}

# --- build the packages ---
mkdir -p "$run/pkg"
timeout 600 cpack --config "$build/CPackConfig.cmake" -B "$run/pkg" > "$run/cpack.out" 2>&1
check "cpack builds the packages" $?
runtime=$(ls "$run"/pkg/swarm_*.deb 2> /dev/null)
center=$(ls "$run"/pkg/swarm-center_*.deb 2> /dev/null)
dev=$(ls "$run"/pkg/swarm-dev_*.deb 2> /dev/null)
[[ -f $runtime && -f $center && -f $dev ]]
check "three packages: swarm, swarm-center, swarm-dev ($(cd "$run/pkg" && ls ./*.deb 2> /dev/null | tr '\n' ' '))" $?
[[ -f $runtime && -f $center && -f $dev ]] || { sed 's/^/    /' "$run/cpack.out" | tail -20; exit 1; }
depends=$(dpkg-deb -f "$runtime" Depends)
echo "swarm Depends: $depends"
[[ -n $depends ]] && ! grep -qiE "torch|python" <<< "$depends"
check "the runtime package depends on neither libtorch nor Python" $?
dpkg-deb -f "$center" Depends | grep -q "libtorch"
check "the command center's package depends on libtorch" $?
dpkg-deb -c "$runtime" | grep -q "usr/bin/swarm-agent$" && ! dpkg-deb -c "$runtime" | grep -qE "swarm-(train|center|eval)$"
check "swarm-agent is in the runtime package, train/center/eval are not" $?
dpkg-deb -c "$dev" | grep -q "cmake/swarm/swarmConfig.cmake$"
check "the dev package has the CMake package config" $?
dpkg-deb -c "$runtime" | grep -q "lib/systemd/system/swarm-host@.service$"
check "the runtime package installs the systemd units" $?

# --- install them ---
timeout 300 dpkg -i "$runtime" "$center" "$dev" > "$run/dpkg.out" 2>&1
check "dpkg -i installs the three packages" $?
grep -q "^ExecStart=/usr/bin/swarm launch" /usr/lib/systemd/system/swarm-host@.service 2> /dev/null
check "the installed unit runs the installed program" $?

# --- use them with the source and build trees hidden ---
cp -r "$src/examples" "$run/examples"
mkdir -p "$run/empty" "$run/home"
cat > "$run/installed.sh" <<SCRIPT
set -u
cd "$run/empty"
[[ -e "$src/CMakeLists.txt" ]] && echo "source tree visible" || echo "source tree hidden"
swarm --version
timeout 240 swarm launch manifests/3v3-pfsm.yaml --matches 1 --domain 223 --run-dir "$run/m1" > "$run/m1.out" 2>&1
echo "launch-3v3 \$?"
cmake -S "$run/examples/minimal_node" -B "$run/b1" -G Ninja > "$run/b1.out" 2>&1 && cmake --build "$run/b1" >> "$run/b1.out" 2>&1
echo "build-minimal \$?"
cmake -S "$run/examples/plugin_decider" -B "$run/b2" -G Ninja > "$run/b2.out" 2>&1 && cmake --build "$run/b2" >> "$run/b2.out" 2>&1
echo "build-plugin \$?"
printf 'name: plugin-3v3\nscenario: scenarios/paper-3v3.yaml\nteam_size: 3\nmatches: 1\nseed: 3\nlockstep: true\nbackend: cyclone\nred: {decider: plugin, plugin: b2/libcautious.so}\nblue: {decider: fsm}\n' > "$run/plugin.yaml"
timeout 240 swarm launch "$run/plugin.yaml" --domain 224 --run-dir "$run/m2" > "$run/m2.out" 2>&1
echo "launch-plugin \$?"
swarm bridge --team-size 1 --max-steps 600 --domain 225 > "$run/bridge.out" 2>&1 &
bp=\$!
timeout 60 "$run/b1/minimal_node" --vehicle 1 --ticks 30 --domain 225 > "$run/node.out" 2>&1
echo "minimal-node \$?"
kill \$bp 2> /dev/null; wait \$bp 2> /dev/null
SCRIPT
unshare -m bash -c "mount -t tmpfs none '$src' && env -i PATH=/usr/bin:/bin HOME='$run/home' bash '$run/installed.sh'" \
  > "$run/installed.out" 2>&1
sed 's/^/    /' "$run/installed.out"
step() { awk -v s="$1" '$1 == s {print $2}' "$run/installed.out"; }
grep -q "source tree hidden" "$run/installed.out"
check "the source and build trees are hidden from the installed programs" $?
grep -q "^swarm 0\." "$run/installed.out"
check "swarm --version runs" $?
[[ $(step launch-3v3) == 0 ]] && grep -qE "^1 +OUTCOME_" "$run/m1.out"
check "swarm launch manifests/3v3-pfsm.yaml runs from an empty folder on the installed data" $?
grep -rq "/usr/share/swarm/models/pfsm-drl.pt" "$run/m1" 2> /dev/null
check "the red center served the installed model (/usr/share/swarm/models/pfsm-drl.pt)" $?
[[ $(step build-minimal) == 0 && -x $run/b1/minimal_node ]]
check "examples/minimal_node builds against the installed SDK" $?
[[ $(step build-plugin) == 0 && -f $run/b2/libcautious.so ]]
check "examples/plugin_decider builds against the installed SDK" $?
[[ $(step launch-plugin) == 0 ]] && grep -qE "^1 +OUTCOME_" "$run/m2.out" && grep -q "red plugin vs blue fsm" "$run/m2.out"
check "a 3v3 match runs with red on the plugin decider" $?
grep -q "decider plugin .*libcautious.so" "$run/m2/agent-01.log" 2> /dev/null
check "red's agents loaded the plugin" $?
[[ $(step minimal-node) == 0 ]] && grep -q "answered 30 ticks" "$run/node.out"
check "the minimal node drives vehicle 1 of swarm bridge" $?
for f in m1.out m2.out b1.out b2.out node.out; do
  [[ -f $run/$f ]] && { echo "--- $f"; tail -8 "$run/$f" | sed 's/^/    /'; }
done

# --- the LAN test's fleet from the installed programs ---
LAN_FLEET=/usr/share/swarm/fleets/lan-3v3.yaml SWL_MODES=cyclone-multicast \
  timeout 300 "$src/tests/deploy/lan/lan_test.sh" /usr/bin "$src" > "$run/lan.out" 2>&1
lan=$?
tail -5 "$run/lan.out" | sed 's/^/    /'
[[ $lan -eq 0 || $lan -eq 77 ]]
check "the LAN fleet runs from the installed programs ($([[ $lan -eq 77 ]] && echo skipped: no netns || echo "exit $lan"))" $?

echo "$passes passed, $failures failed"
[[ $failures -eq 0 ]]
