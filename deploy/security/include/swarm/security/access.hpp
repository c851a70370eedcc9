// Who may publish and subscribe what in a fleet, and the DDS Security documents that say
// it: the governance (one per fleet) and one permissions document per participant. Pure
// text generation, no files, no OpenSSL (security_main.cpp signs what this writes).
#pragma once

#include <string>
#include <vector>

#include "swarm/launch/fleet.hpp"

namespace swarm::security {

struct Rule {
  std::vector<std::string> topics;      // names or fnmatch patterns ("*")
  std::vector<std::string> partitions;  // "" is the default partition
};

struct Participant {
  std::string name;     // folder and certificate CN: bridge, record, monitor, perception[-N], agent-N, center-red
  std::string team;     // "red"/"blue" for agents and command centers
  std::vector<Rule> publish, subscribe;
};

// Every participant of the fleet (its bridge, recorder, agents by id) plus one command
// center per team (#5 will run them), with the fleet's partitions:
//  - the bridge alone publishes poses, detections, camera frames, match status, combat
//    events and the clock (default partition), and reads both teams' commands;
//  - a team's agent writes commands, state, observation and signals only in its team's
//    partition and reads its team's states and P there, plus the bridge's topics;
//  - a team's command center writes that team's P and reads its observations and states;
//  - the recorder reads every topic in every partition and writes nothing;
//  - the monitor (`swarm alive`) reads both teams' agent states and writes nothing;
//  - perception (where a host runs it) writes the camera poses, in every vehicle's partition,
//    and reads the camera frames: nothing else; perception-N (vehicle N's onboard camera) the
//    same, but only in vehicle N's partition.
std::vector<Participant> participants(const launch::Fleet& f, int team_size);

std::string subject_name(const std::string& participant);  // "CN=agent-1,O=swarm"
// What the governance protects beyond the payloads, which are always encrypted (AES-GCM):
// each of these is "ENCRYPT", "SIGN" (AES-GMAC: authenticated, readable) or "NONE".
//  - discovery: the secure builtin discovery endpoints (participant/endpoint announcements)
//    and liveliness messages (discovery_ and liveliness_protection_kind, and the topics'
//    enable_discovery_/enable_liveliness_protection);
//  - metadata: each user submessage (DATA, HEARTBEAT, ACKNACK, GAP) as a whole, on top of
//    its payload (metadata_protection_kind);
//  - rtps: every RTPS message as a whole (rtps_protection_kind).
struct Protection {
  std::string discovery = "ENCRYPT", metadata = "ENCRYPT", rtps = "NONE";
};
std::string governance_xml(int domain_id, const Protection& protect = {});
std::string permissions_xml(const Participant& p, int domain_id, const std::string& not_before,
                            const std::string& not_after);

}  // namespace swarm::security
