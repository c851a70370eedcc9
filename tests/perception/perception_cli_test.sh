#!/usr/bin/env bash
# `swarm perception` as a user runs it: help; bad input (a camera that does not open, a
# missing or malformed calibration, a bad config) is exit 2 with the name of what is wrong;
# a folder of synthetic frames with one of the wrong size is localised, the bad frame
# reported and skipped; no frame within --timeout is exit 1.
# Usage: perception_cli_test.sh BIN_DIR SOURCE_DIR
set -u
source "$2/tests/support/checks.sh"
test_init "$@"
d=146

expect 0 "--camera" -- "$bin/swarm" perception --help
expect 2 "camera /dev/video-none: no such device or file" -- "$bin/swarm-perception" --camera /dev/video-none --domain $d
expect 2 "calibration $run/none.yaml: cannot open the file" -- "$bin/swarm-perception" --calibration "$run/none.yaml" --domain $d
printf '%%YAML:1.0\n---\nimage_width: 1280\nimage_height: 720\n' > "$run/nok.yaml"
expect 2 "field 'camera_matrix': missing" -- "$bin/swarm-perception" --calibration "$run/nok.yaml" --domain $d
printf 'calibration: nope.yaml\ncamera_to_arena: {position_m: [0, 0, 5], rpy_deg: [180, 0, 0]}\n' > "$run/cfg.yaml"
expect 2 "cfg.yaml:1:14: field 'calibration'" -- "$bin/swarm-perception" --config "$run/cfg.yaml" --domain $d
expect 2 "--method: expected plane or pnp" -- "$bin/swarm-perception" --method magic --domain $d
expect 2 "--threads" -- "$bin/swarm-perception" --threads 0 --domain $d
expect 1 "no frame from topic" -- "$bin/swarm-perception" --camera topic --timeout 1 --domain $d
# The onboard camera (--vehicle N): the scenario must carry one on that vehicle, the config must be onboard.
onboard=deploy/scenarios/onboard-3v3.yaml
expect 2 "--vehicle 1: scenario paper-3v3 has no onboard_camera section" -- "$bin/swarm-perception" --vehicle 1 --domain $d
expect 2 "--vehicle 7: scenario onboard-3v3 has vehicles 1 to 6" -- "$bin/swarm-perception" --vehicle 7 --scenario $onboard --domain $d
expect 2 "sim-onboard.yaml is an onboard camera's (camera_to_vehicle): name the vehicle carrying it with --vehicle" -- \
  "$bin/swarm-perception" --config deploy/perception/sim-onboard.yaml --scenario $onboard --domain $d
expect 2 "--vehicle 2: deploy/perception/sim-overhead.yaml is a fixed camera's" -- \
  "$bin/swarm-perception" --vehicle 2 --config deploy/perception/sim-overhead.yaml --scenario $onboard --domain $d
expect 2 "--method plane: " -- "$bin/swarm-perception" --vehicle 2 --method plane --scenario $onboard --domain $d
expect 2 "scenario paper-3v3 has no wall_tags" -- \
  "$bin/swarm-perception" --vehicle 2 --config deploy/perception/sim-onboard.yaml --domain $d
sed 's/vehicles: \[1, 2, 3, 4, 5, 6\]/vehicles: [1]/' $onboard > "$run/one-camera.yaml"
expect 2 "--vehicle 2: it carries no onboard camera in scenario onboard-3v3 (onboard_camera.vehicles: 1)" -- \
  "$bin/swarm-perception" --vehicle 2 --scenario "$run/one-camera.yaml" --domain $d
expect 1 "no frame from topic swarm/camera/image camera 103" -- \
  "$bin/swarm-perception" --vehicle 3 --scenario $onboard --timeout 1 --domain $d

# A folder: 5 synthetic frames (the accuracy test's renderer) and one 640x480 image.
mkdir -p "$run/frames"
SWARM_FRAME_DIR="$run/frames" "$bin/accuracy_test" --gtest_filter=*WritesAFolderOfFrames* > "$run/gen.txt" 2>&1
ls "$run/frames" | grep -q png
check "the frames are written" $?
out=$(timeout 60 "$bin/swarm-perception" --camera "folder:$run/frames" --domain $d 2>&1)
rc=$?
echo "$out" | grep -E "skipped|^perception frames"
[[ $rc -eq 0 ]] && grep -q "frame 2 skipped: frame is 640x480" <<<"$out" && grep -qE "^perception frames 6 bad 1 poses 50 " <<<"$out"
check "the folder run: 6 frames, the 640x480 one skipped, 50 poses (exit $rc)" $?

# The benchmark's end-to-end part (issue #18): frames on the camera topic reach swarm perception
# in its own process and its poses come back (they travel in per-vehicle partitions, whose
# writers exist only once the first poses are written: the benchmark must not wait for them).
out=$(timeout 90 "$bin/swarm-bench" perception --frames 5 --domain 148 2>&1)
rc=$?
echo "$out" | tail -3
answered=$(sed -nE 's/.*: ([0-9]+) of 5 frames answered.*/\1/p' <<<"$out")
[[ $rc -eq 0 && -n "$answered" && $answered -ge 1 ]]
check "bench perception: the end-to-end part matches and frames are answered (exit $rc, ${answered:-0} of 5)" $?

echo "$passes passed, $failures failed"
[[ $failures -eq 0 ]]
