#!/usr/bin/env bash
# Benchmark (prints figures): what DDS Security costs Cyclone DDS itself, with its own tool
# (`ddsperf ping` / `ddsperf pong`, 12-byte samples, reliable, over loopback), without and with
# the security of `swarm security init` (the default governance: discovery, liveliness,
# submessages and payloads encrypted; Debian's libddsc0debian plugins). The two ddsperf
# participants use the certificates of the fleet's `bridge` and `record` identities, with
# permissions of their own granting every topic and partition (ddsperf's are not the swarm's), signed
# by the fleet's permissions CA. Compare with the swarm's own secure figures
# (bench/lan_fleet.sh): the share of the round trip security costs in the vendor's tool.
# Fast DDS ships no latency tool or example in Debian 12 (libfastrtps-dev has none).
# Usage: bench/security_cost.sh [BIN_DIR] [SECONDS] [ROUNDS]   (from the repository root; loopback only)
set -u
bin=${1:-build/bin}
seconds=${2:-10}
rounds=${3:-3}
command -v ddsperf > /dev/null || { echo "ddsperf is not installed (cyclonedds-tools)"; exit 2; }
command -v openssl > /dev/null || { echo "openssl is not installed"; exit 2; }
plugins=$(dirname "$(find /usr/lib -name libdds_security_auth.so 2> /dev/null | head -1)")
[[ -f $plugins/libdds_security_auth.so ]] || { echo "Cyclone's security plugins are not installed"; exit 2; }
d=$(mktemp -d)
trap 'rm -rf "$d"' EXIT
"$bin/swarm-security" init deploy/fleets/lan-3v3.yaml --out "$d/sec" > "$d/init.log" 2>&1 ||
  { echo "swarm security init failed:"; cat "$d/init.log"; exit 1; }
domain=42  # the fleet's domain: its governance and permissions name it
discovery='<Discovery><ParticipantIndex>auto</ParticipantIndex><Peers><Peer Address="127.0.0.1"/></Peers></Discovery>'
general='<General><Interfaces><NetworkInterface name="lo"/></Interfaces><AllowMulticast>false</AllowMulticast></General>'
echo "<CycloneDDS><Domain Id=\"any\">$general$discovery</Domain></CycloneDDS>" > "$d/plain.xml"
for who in bridge record; do
  subject=$(sed -n 's|.*<subject_name>\(.*\)</subject_name>.*|\1|p' "$d/sec/$who/permissions.xml")
  cat > "$d/perm-$who.xml" << EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$who">
      <subject_name>$subject</subject_name>
      <validity><not_before>2000-01-01T00:00:00</not_before><not_after>2100-01-01T00:00:00</not_after></validity>
      <allow_rule>
        <domains><id>$domain</id></domains>
        <publish><topics><topic>*</topic></topics><partitions><partition>*</partition></partitions></publish>
        <subscribe><topics><topic>*</topic></topics><partitions><partition>*</partition></partitions></subscribe>
        <publish><topics><topic>*</topic></topics></publish>
        <subscribe><topics><topic>*</topic></topics></subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
  openssl smime -sign -in "$d/perm-$who.xml" -text -out "$d/perm-$who.p7s" -signer "$d/sec/permissions_ca.pem" \
    -inkey "$d/sec/ca/permissions_ca_key.pem" 2> "$d/smime.log" || { echo "signing failed:"; cat "$d/smime.log"; exit 1; }
  lib() { echo "<Library path=\"$plugins/libdds_security_$1.so\" initFunction=\"init_$2\" finalizeFunction=\"finalize_$2\"/>"; }
  cat > "$d/$who.xml" << EOF
<CycloneDDS><Domain Id="any">$general$discovery<Security>
<Authentication>$(lib auth authentication)<IdentityCA>file:$d/sec/identity_ca.pem</IdentityCA>
<IdentityCertificate>file:$d/sec/$who/cert.pem</IdentityCertificate><PrivateKey>file:$d/sec/$who/key.pem</PrivateKey></Authentication>
<AccessControl>$(lib ac access_control)<PermissionsCA>file:$d/sec/permissions_ca.pem</PermissionsCA>
<Governance>file:$d/sec/governance.p7s</Governance><Permissions>file:$d/perm-$who.p7s</Permissions></AccessControl>
<Cryptographic>$(lib crypto crypto)</Cryptographic></Security></Domain></CycloneDDS>
EOF
done
# one_run NAME PONG_CONFIG PING_CONFIG: ddsperf's median round-trip latency line of the last second.
one_run() {
  CYCLONEDDS_URI="file://$2" timeout $((seconds + 15)) ddsperf -i $domain -D $((seconds + 4)) pong > "$d/pong.log" 2>&1 &
  local pong=$!
  CYCLONEDDS_URI="file://$3" timeout $((seconds + 10)) ddsperf -i $domain -D "$seconds" ping > "$d/ping-$1.log" 2>&1
  kill -INT $pong 2> /dev/null
  wait $pong 2> /dev/null
  grep -o ' 50% [0-9.]*us' "$d/ping-$1.log" | tail -1 | sed 's/ 50% //; s/us//'
}
printf "%-6s %-14s %-14s %s\n" round "plain 50% us" "secure 50% us" "secure / plain"
for ((k = 1; k <= rounds; k++)); do
  p=$(one_run plain "$d/plain.xml" "$d/plain.xml")
  s=$(one_run secure "$d/bridge.xml" "$d/record.xml")
  [[ -n $p && -n $s ]] || { echo "round $k: ddsperf measured nothing (plain '$p', secure '$s')"; exit 1; }
  printf "%-6s %-14s %-14s %s\n" "$k" "$p" "$s" "$(awk -v a="$p" -v b="$s" 'BEGIN {printf "%.2fx (+%.0f%%)", b / a, 100 * (b - a) / a}')"
done
echo "(ddsperf's latency: half the round trip; the two participants in two processes on loopback)"
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg) on $(nproc) cores"
