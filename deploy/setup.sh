#!/usr/bin/env bash
# Installs every Debian package the project needs (deploy/packages.txt).
# Idempotent: when everything is present it only checks, in well under a second.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
mapfile -t wanted < <(sed -e 's/#.*//' -e 's/[[:space:]]//g' "$here/packages.txt" | grep -v '^$')
missing=()
for p in "${wanted[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# Tooling from npm (deploy/npm/package-lock.json: Foxglove's libraries, playwright-core), used
# only by checks that read our files and the live view independently; never by the build.
npm_tools() {
  local dir="$here/npm"
  if ! command -v npm > /dev/null; then
    echo "setup: no npm on this machine: the checks with Foxglove's libraries and the browser will be skipped"
    return 0
  fi
  if [[ -f "$dir/node_modules/.package-lock.json" && "$dir/node_modules/.package-lock.json" -nt "$dir/package-lock.json" ]]; then
    return 0
  fi
  echo "setup: npm ci in deploy/npm (tooling)"
  npm ci --prefix "$dir" --no-audit --no-fund --loglevel=error --fetch-retries=1 --fetch-retry-mintimeout=2000 \
    --fetch-retry-maxtimeout=5000 ||
    echo "setup: npm ci failed: the checks with Foxglove's libraries and the browser will be skipped"
}
if ((${#missing[@]} == 0)); then
  echo "setup: all ${#wanted[@]} packages present"
  npm_tools
  exit 0
fi
echo "setup: installing ${#missing[@]} packages: ${missing[*]}"
sudo=""
if [[ $(id -u) -ne 0 ]]; then sudo="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
npm_tools
echo "setup: done"
