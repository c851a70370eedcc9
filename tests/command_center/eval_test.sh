#!/usr/bin/env bash
# `swarm eval` and `swarm play` with players on either side (issue #21), in process:
#  1. --sides both plays game g of a cell as red when g is even and as blue when odd, on the
#     seeds of --sides red / --sides blue: each game is the one-sided run's game of its seed.
#  2. --enemy-model: the enemy's network is served (its games differ from P^t's).
#  3. --compare A B prints per size counts that add up (A only + B only + both + neither =
#     games; wins = both + only one), and results.md has the paired comparison.
#  4. swarm play takes a network or a linear policy per side, and its oscillations per agent
#     are eval's (one definition).
#  5. --dds plays the games through swarm launch (lockstep) and reads launch's --results
#     file: the same outcomes, lengths and shots as in process on the same seeds and side.
# Usage: eval_test.sh BIN_DIR SOURCE_DIR
set -u
source "$2/tests/support/checks.sh"
test_init "$@"
eval_() { "$bin/swarm-eval" --no-plots --log-level warn "$@"; }
col() {  # col FILE NAME...: the named columns of games.csv, comma-separated, one line per game
  awk -F, -v want="$(IFS=,; echo "${*:2}")" 'NR == 1 {for (i = 1; i <= NF; i++) c[$i] = i; n = split(want, w, ","); next}
    {s = ""; for (k = 1; k <= n; k++) s = s (k > 1 ? "," : "") $c[w[k]]; print s}' "$1"
}

# 1. Sides.
eval_ --deciders fsm,pfsm-drl --sizes 3 --games 4 --seed 1 -o "$run/both"
check "eval --sides both runs" $?
eval_ --deciders fsm,pfsm-drl --sizes 3 --games 4 --seed 1 --sides red -o "$run/red"
eval_ --deciders fsm,pfsm-drl --sizes 3 --games 4 --seed 1 --sides blue -o "$run/blue"
[[ "$(col "$run/both/games.csv" seed side | head -4 | tr '\n' ' ')" == "1,red 2,blue 3,red 4,blue " ]]
check "both: seeds 1..4, red in even games and blue in odd ones" $?
[[ $(col "$run/both/games.csv" side | grep -c red) -eq 4 && $(col "$run/both/games.csv" side | grep -c blue) -eq 4 ]]
check "both: half the games on each side" $?
fields=(decider seed side outcome result ticks reward shots switches_per_min oscillations)
diff <(col "$run/both/games.csv" "${fields[@]}" | awk -F, '$3 == "red"') \
     <(col "$run/red/games.csv" "${fields[@]}" | awk -F, '$2 % 2 == 1')
check "both: the red games are --sides red's games of those seeds" $?
diff <(col "$run/both/games.csv" "${fields[@]}" | awk -F, '$3 == "blue"') \
     <(col "$run/blue/games.csv" "${fields[@]}" | awk -F, '$2 % 2 == 0')
check "both: the blue games are --sides blue's games of those seeds" $?
bad=$(col "$run/both/games.csv" side outcome result | awk -F, '{r = $2 == "draw" ? "draw" : $2 == $1 ? "win" : "loss"} r != $3' | wc -l)
[[ $bad -eq 0 ]]
check "the result is the outcome for the tested side" $?
# results.md's row: wins = wins as red + wins as blue.
row=$(grep '^| fsm | 3v3' "$run/both/results.md")
echo "$row"
wins=$(col "$run/both/games.csv" decider result | grep -c '^fsm,win')
red=$(awk -F'|' '{split($6, a, "/"); print a[1] + 0}' <<<"$row")
blue=$(awk -F'|' '{split($7, a, "/"); print a[1] + 0}' <<<"$row")
[[ $((red + blue)) -eq $wins ]] && grep -q '| [0-9]/2 (' <<<"$row"
check "results.md: wins as red and as blue (of 2 games each) add up to the wins" $?

# 2. The enemy's network. The shipped model wins the games P^t wins, so a network that
# decides otherwise is made here: template weight 0 (its P is uniform over the allowed
# successors until trained; one short episode leaves it far from P^t).
sed 's/^  template_weight: .*/  template_weight: 0.0/' deploy/train/ppo.yaml > "$run/scratch.yaml"
"$bin/swarm-train" --config "$run/scratch.yaml" --episodes 1 --matches 1 --sizes 3 -o "$run/scratch.pt" \
  --export-model "$run/scratch-model.pt" --log-level warn > "$run/train.out" 2>&1
check "a network from scratch is trained (one episode)" $?
eval_ --deciders fsm --sizes 10 --games 8 --seed 9 --sides red --enemy pfsm-drl -o "$run/pt"
eval_ --deciders fsm --sizes 10 --games 8 --seed 9 --sides red --enemy pfsm-drl --enemy-model "$run/scratch-model.pt" \
  -o "$run/net"
check "eval --enemy-model runs" $?
differ=$(diff <(col "$run/pt/games.csv" seed ticks shots switches_per_min) <(col "$run/net/games.csv" seed ticks shots switches_per_min) | grep -c '^<')
echo "games that differ between the enemy's network and P^t: $differ of 8"
[[ $differ -gt 0 ]]
check "the enemy's network is served (other games than P^t's)" $?
grep -q "against pfsm-drl:$run/scratch-model.pt (network $run/scratch-model.pt (version" "$run/net/results.md"
check "results.md names the enemy's network" $?

# 3. The paired comparison.
out=$(eval_ --compare pfsm-drl:deploy/models/pfsm-drl.pt pfsm-drl --sizes 3,5 --games 6 --seed 1 -o "$run/cmp")
check "eval --compare runs" $?
echo "$out"
[[ $(grep -c '^compare ' <<<"$out") -eq 2 ]]
check "one comparison per size" $?
sums=$(grep '^compare ' <<<"$out" | sed -E 's/.*, ([0-9]+) games \(same seeds and sides\): A [^ ]+ wins ([0-9]+) \(.*; B [^ ]+ wins ([0-9]+) \(.* won by A only ([0-9]+), by B only ([0-9]+), by both ([0-9]+), by neither ([0-9]+); McNemar exact p = ([0-9.e-]+)$/\1 \2 \3 \4 \5 \6 \7 \8/' |
  awk '{ok = ($4 + $5 + $6 + $7 == $1) && ($6 + $4 == $2) && ($6 + $5 == $3) && ($8 >= 0) && ($8 <= 1) && NF == 8; print ok}')
[[ "$sums" == $'1\n1' ]]
check "the printed counts add up (A only + B only + both + neither = games; wins = both + only one)" $?
grep -q '^## Paired comparison' "$run/cmp/results.md" && [[ $(grep -cE '^\| (3v3|5v5) \| 6 \|' "$run/cmp/results.md") -eq 2 ]]
check "results.md has the paired comparison, a row per size" $?
[[ $(col "$run/cmp/games.csv" decider | sort -u | wc -l) -eq 2 ]]
check "games.csv has both players' games" $?

# 4. swarm play with players on either side; one definition of oscillations per agent.
out=$("$bin/swarm-play" --red fsm --blue pfsm-drl --blue-model deploy/models/pfsm-drl.pt --matches 2 --quiet)
check "play --blue-model runs" $?
grep -q "fsm (red) vs pfsm-drl:deploy/models/pfsm-drl.pt (blue), 2 matches" <<<"$out"
check "play names blue's network" $?
"$bin/swarm-play" --red pfsm-rl --red-policy deploy/models/pfsm-rl.txt --matches 1 --quiet > /dev/null
check "play --red-policy runs" $?
play_osc=$("$bin/swarm-play" --red fsm --blue fsm --matches 4 --seed 1 --quiet | sed -nE 's/.*oscillations per agent red ([0-9.]+) .*/\1/p')
eval_ --deciders fsm --sizes 3 --games 4 --seed 1 --sides red -o "$run/osc"
eval_osc=$(awk -F'|' '/^\| fsm \| 3v3/ {gsub(/ /, "", $13); print $13}' "$run/osc/results.md")
echo "oscillations per agent, FSM as red, seeds 1-4: play $play_osc, eval $eval_osc"
[[ -n "$play_osc" && "$play_osc" == "$eval_osc" ]]
check "play and eval report the same oscillations per agent" $?

# 5. Through the DDS processes (issue #18): launch's results file, not its logs.
eval_ --dds --deciders pfsm-drl --sizes 3 --games 3 --seed 1 --domain 151 -o "$run/dds" > "$run/dds.out" 2>&1
check "eval --dds runs" $?
json=$(ls "$run"/dds/dds/*/results.json 2>/dev/null | head -1)
[[ -n "$json" ]] && grep -q '"format": "swarm-launch-results"' "$json"
check "eval --dds had launch write its results file" $?
eval_ --deciders pfsm-drl --sizes 3 --games 3 --seed 1 --sides red -o "$run/local"
dds_games=$(col "$run/dds/games.csv" seed side outcome ticks shots)
echo "over DDS: $(tr '\n' ' ' <<<"$dds_games")"
[[ $(wc -l <<<"$dds_games") -eq 3 && "$dds_games" == "$(col "$run/local/games.csv" seed side outcome ticks shots)" ]]
check "eval --dds: the in-process outcomes, lengths and shots of the same seeds" $?

echo "eval_test: $passes passed, $failures failed"
[[ $failures -eq 0 ]]
