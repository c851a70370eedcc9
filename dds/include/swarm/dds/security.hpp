// DDS Security (OMG DDS-Security 1.1 built-in plugins: PKI-DH authentication, signed
// permissions and governance, AES-GCM crypto) for one participant. Off unless asked for:
// `--security DIR` names a participant folder made by `swarm security init`. The same
// files serve both vendors, but a secure fleet uses one vendor: the handshake between
// Fast DDS and Cyclone DDS is known to fail (cyclonedds #701, #1547).
#pragma once

#include <string>

namespace swarm::dds {

struct SecurityFiles {
  std::string identity_ca;     // PEM: the CA that signed every participant's certificate
  std::string certificate;     // PEM: this participant's identity
  std::string private_key;     // PEM: its key (unencrypted; protect the file)
  std::string permissions_ca;  // PEM: the CA that signed governance and permissions
  std::string governance;      // S/MIME-signed governance document (.p7s)
  std::string permissions;     // S/MIME-signed permissions of this participant (.p7s)
  std::string folder;          // where they were found, for messages ("" when off)

  bool enabled() const { return !folder.empty(); }
};

// The files of a participant folder (identity_ca.pem, cert.pem, key.pem,
// permissions_ca.pem, governance.p7s, permissions.p7s); throws swarm::Error naming the
// first one missing. Paths are made absolute.
SecurityFiles load_security(const std::string& folder);

}  // namespace swarm::dds
