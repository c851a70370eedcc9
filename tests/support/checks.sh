# Shell test helpers (source it): the preamble, counters, the two kinds of check the script
# tests use, and waiting for a condition with a deadline (never a sleep, then a look).
# The sourcing script prints "$passes passed, $failures failed" and exits on $failures.
passes=0
failures=0

# test_init BIN_DIR SOURCE_DIR: what every script test does first: $bin is BIN_DIR, the
# working directory SOURCE_DIR, $run a fresh folder removed at exit (kept and named with
# SWL_KEEP=1). At exit, the script's own `at_exit` function (if it defines one) runs first:
# it stops what the script started.
test_init() {
  bin=$1
  cd "$2" || exit 1
  run=$(mktemp -d)
  trap test_exit EXIT
}
test_exit() {
  declare -F at_exit > /dev/null && at_exit
  if [[ -n ${SWL_KEEP:-} ]]; then echo "kept $run"; else rm -rf "$run"; fi
}

# check NAME STATUS: passes when STATUS (an exit code) is 0. CHECK_VERBOSE=1: says each pass too.
check() {
  if [[ $2 -eq 0 ]]; then
    passes=$((passes + 1))
    [[ -n ${CHECK_VERBOSE:-} ]] && echo "ok: $1"
  else
    failures=$((failures + 1))
    echo "FAIL: $1"
  fi
  return 0
}

# expect CODE TEXT -- COMMAND...: COMMAND exits with CODE and prints TEXT (stdout or stderr).
expect() {
  local code=$1 text=$2
  shift 3
  local out rc
  out=$(timeout 60 "$@" 2>&1)
  rc=$?
  if [[ $rc -ne $code ]] || ! grep -qF -- "$text" <<<"$out"; then
    echo "FAIL: $* -> exit $rc (want $code), output:"
    sed 's/^/    /' <<<"$out" | head -20
    echo "    (wanted: $text)"
    failures=$((failures + 1))
  else
    passes=$((passes + 1))
  fi
}

# leftovers DOMAIN: passes (0) when no process started with `--domain DOMAIN` is left.
leftovers() { pgrep -f -- "--domain $1( |$)" > /dev/null && return 1 || return 0; }

# wait_for SECONDS WHAT -- COMMAND...: runs COMMAND (in this shell: a function may set
# variables) every 0.1 s until it succeeds; 0 then, or after SECONDS (whole seconds) 1 and
# "timed out after SECONDS s waiting for WHAT" on stdout.
wait_for() {
  local seconds=$1 what=$2
  shift 3
  local deadline=$((SECONDS + seconds))
  until "$@"; do
    if [[ $SECONDS -ge $deadline ]]; then
      echo "timed out after $seconds s waiting for $what"
      return 1
    fi
    sleep 0.1
  done
}

# log_has FILE PATTERN: FILE exists and has a line matching PATTERN (grep -E).
log_has() { grep -qE -- "$2" "$1" 2> /dev/null; }

# pid_of RUN_DIR NAME: the pid `swarm launch` wrote for NAME in RUN_DIR/pids.txt, once it is
# there (up to 30 s); empty and 1 if it never comes.
pid_of() {
  wait_for 30 "$2 in $1/pids.txt" -- log_has "$1/pids.txt" "^$2 " >&2 || return 1
  awk -v n="$2" '$1 == n {print $2; exit}' "$1/pids.txt"
}
