#include "swarm/dds/security.hpp"

#include <filesystem>

#include <fmt/format.h>

#include "swarm/core/error.hpp"

namespace swarm::dds {

SecurityFiles load_security(const std::string& folder) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path dir = fs::absolute(folder, ec);
  if (ec || !fs::is_directory(dir))
    throw Error(fmt::format("--security {}: not a folder (make one with `swarm security init`)", folder));
  auto file = [&](const char* name) {
    fs::path p = dir / name;
    if (!fs::is_regular_file(p))
      throw Error(fmt::format("--security {}: {} is missing (a participant folder of `swarm security init` has "
                              "identity_ca.pem, cert.pem, key.pem, permissions_ca.pem, governance.p7s, permissions.p7s)",
                              folder, name));
    return p.lexically_normal().string();
  };
  SecurityFiles s;
  s.identity_ca = file("identity_ca.pem");
  s.certificate = file("cert.pem");
  s.private_key = file("key.pem");
  s.permissions_ca = file("permissions_ca.pem");
  s.governance = file("governance.p7s");
  s.permissions = file("permissions.p7s");
  s.folder = dir.lexically_normal().string();
  return s;
}

}  // namespace swarm::dds
