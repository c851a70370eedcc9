# Shell test helpers (source it): counters and the two kinds of check the script tests use.
# The sourcing script prints "$passes passed, $failures failed" and exits on $failures.
passes=0
failures=0

# check NAME STATUS: passes when STATUS (an exit code) is 0.
check() {
  if [[ $2 -eq 0 ]]; then passes=$((passes + 1)); else failures=$((failures + 1)); echo "FAIL: $1"; fi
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
