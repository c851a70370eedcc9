// `swarm security init FLEET --out DIR`: the DDS Security material of a fleet, made with
// the OpenSSL command line (Debian's openssl): an identity CA and a permissions CA
// (ECDSA P-256), for every participant a certificate and key signed by the identity CA, the
// governance document and each participant's permissions (access.hpp), signed (S/MIME)
// by the permissions CA. Each participant's folder DIR/NAME holds all it needs, and is
// what `--security DIR/NAME` takes (`swarm launch --host` passes it when the fleet names
// DIR); the CA keys stay in DIR/ca/ and never go to a vehicle.
// `swarm security verify DIR/NAME`: checks the certificate and both signatures.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cctype>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>

#include "swarm/launch/fleet.hpp"
#include "swarm/launch/manifest.hpp"
#include "swarm/security/access.hpp"
#include "swarm/cli/cli.hpp"
#include "swarm/core/error.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;

// Runs openssl with `args`; its output goes to `log`. Throws with the log's tail on failure.
void openssl(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<std::string> all{"openssl"};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0600);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid = 0;
  int rc = posix_spawnp(&pid, "openssl", &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) throw swarm::Error("cannot run openssl (apt-get install openssl)");
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::ifstream in(log);
    std::string text((std::istreambuf_iterator<char>(in)), {});
    if (text.size() > 600) text = text.substr(text.size() - 600);
    std::string line;
    for (const auto& a : args) line += " " + a;
    throw swarm::Error(fmt::format("openssl{} failed:\n{}", line, text));
  }
}

void write(const fs::path& p, const std::string& text) {
  std::ofstream out(p);
  out << text;
  if (!out) throw swarm::Error(fmt::format("cannot write {}", p.string()));
}

std::string iso(std::chrono::system_clock::time_point t) {
  std::time_t tt = std::chrono::system_clock::to_time_t(t);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", std::gmtime(&tt));
  return buf;
}

void sign(const fs::path& in, const fs::path& out, const fs::path& dir, const fs::path& log) {
  openssl({"smime", "-sign", "-in", in.string(), "-text", "-out", out.string(), "-signer",
           (dir / "permissions_ca.pem").string(), "-inkey", (dir / "ca/permissions_ca_key.pem").string()},
          log);
}

int init(const std::string& fleet_path, const std::string& out_dir, int days, bool force,
         const swarm::security::Protection& protect) {
  auto fleet = swarm::launch::load_fleet(fleet_path);
  auto manifest = swarm::launch::load_manifest(fleet.manifest);
  fs::path dir(out_dir);
  if (fs::exists(dir / "ca") && !force)
    throw swarm::Error(fmt::format("--out {}: already holds a fleet's CAs (--force makes new ones)", out_dir));
  swarm::cli::make_output_dir(out_dir, "--out");
  swarm::cli::make_output_dir((dir / "ca").string(), "--out");
  fs::permissions(dir / "ca", fs::perms::owner_all, fs::perm_options::replace);
  const fs::path log = dir / "ca/openssl.log";
  fs::remove(log);
  const std::string d = std::to_string(days);
  auto ca = [&](const char* name, const char* cn) {
    openssl({"req", "-x509", "-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-nodes", "-keyout",
             (dir / "ca" / (std::string(name) + "_key.pem")).string(), "-out", (dir / (std::string(name) + ".pem")).string(),
             "-days", d, "-subj", fmt::format("/O=swarm/CN={}", cn)},
            log);
  };
  ca("identity_ca", "swarm identity CA");
  ca("permissions_ca", "swarm permissions CA");
  write(dir / "governance.xml", swarm::security::governance_xml(fleet.domain_id, protect));
  sign(dir / "governance.xml", dir / "governance.p7s", dir, log);
  auto now = std::chrono::system_clock::now();
  auto until = now + std::chrono::hours(24 * days);
  auto list = swarm::security::participants(fleet, manifest.team_size);
  for (const auto& p : list) {
    fs::path pd = dir / p.name;
    swarm::cli::make_output_dir(pd.string(), "--out");
    openssl({"req", "-new", "-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-nodes", "-keyout",
             (pd / "key.pem").string(), "-out", (dir / "ca" / (p.name + ".csr")).string(), "-subj",
             fmt::format("/O=swarm/CN={}", p.name)},
            log);
    fs::permissions(pd / "key.pem", fs::perms::owner_read | fs::perms::owner_write, fs::perm_options::replace);
    openssl({"x509", "-req", "-in", (dir / "ca" / (p.name + ".csr")).string(), "-CA", (dir / "identity_ca.pem").string(),
             "-CAkey", (dir / "ca/identity_ca_key.pem").string(), "-CAcreateserial", "-CAserial",
             (dir / "ca/serial").string(), "-out", (pd / "cert.pem").string(), "-days", d},
            log);
    write(pd / "permissions.xml", swarm::security::permissions_xml(p, fleet.domain_id, iso(now - std::chrono::hours(1)), iso(until)));
    sign(pd / "permissions.xml", pd / "permissions.p7s", dir, log);
    for (const char* f : {"identity_ca.pem", "permissions_ca.pem", "governance.p7s"})
      fs::copy_file(dir / f, pd / f, fs::copy_options::overwrite_existing);
    std::printf("%-12s %s  %s\n", p.name.c_str(), swarm::security::subject_name(p.name).c_str(), pd.string().c_str());
  }
  std::printf("%zu participants of fleet %s (domain %d), valid %d days; CA keys in %s (keep them off the vehicles)\n",
              list.size(), fleet.name.c_str(), fleet.domain_id, days, (dir / "ca").string().c_str());
  std::printf("governance: payloads ENCRYPT, discovery and liveliness %s, metadata (submessages) %s, whole messages %s\n",
              protect.discovery.c_str(), protect.metadata.c_str(), protect.rtps.c_str());
  return swarm::cli::kExitOk;
}

int verify(const std::string& folder) {
  auto files = swarm::dds::load_security(folder);
  fs::path log = fs::temp_directory_path() / fmt::format("swarm-security-{}.log", getpid());
  auto run = [&](const std::vector<std::string>& args, const char* what) {
    try {
      openssl(args, log);
      std::printf("ok    %s\n", what);
      return true;
    } catch (const swarm::Error& e) {
      std::printf("FAIL  %s: %s\n", what, e.what());
      return false;
    }
  };
  bool ok = run({"verify", "-CAfile", files.identity_ca, files.certificate}, "certificate signed by the identity CA");
  ok &= run({"smime", "-verify", "-in", files.governance, "-CAfile", files.permissions_ca, "-out", "/dev/null"},
            "governance signed by the permissions CA");
  ok &= run({"smime", "-verify", "-in", files.permissions, "-CAfile", files.permissions_ca, "-out", "/dev/null"},
            "permissions signed by the permissions CA");
  fs::remove(log);
  return ok ? swarm::cli::kExitOk : swarm::cli::kExitFailed;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"DDS Security for a fleet: CAs, certificates, governance and permissions (OpenSSL).", "swarm security"};
  app.require_subcommand(1);
  std::string fleet_path, out_dir, folder;
  int days = 365;
  bool force = false;
  auto* init_cmd = app.add_subcommand("init", "make the CAs, every participant's certificate, key and signed permissions, "
                                              "and the signed governance of a fleet file");
  init_cmd->add_option("fleet", fleet_path, "fleet file (deploy/fleets/*.yaml)")->required();
  init_cmd->add_option("--out", out_dir, "folder to write (one sub-folder per participant, CA keys in ca/)")->required();
  init_cmd->add_option("--days", days, "validity of certificates and permissions")->capture_default_str()->check(CLI::Range(1, 3650));
  init_cmd->add_flag("--force", force, "replace the CAs of an existing folder");
  // Payloads are always encrypted; what else the governance protects (docs/lan.md).
  std::string discovery = "encrypt", metadata = "encrypt", rtps = "none";
  init_cmd->add_option("--discovery-protection", discovery, "discovery and liveliness: encrypt or sign (authenticated, readable)")
      ->capture_default_str()->check(CLI::IsMember({"encrypt", "sign"}));
  init_cmd->add_option("--metadata-protection", metadata,
                       "each user submessage on top of its encrypted payload: encrypt, sign or none")
      ->capture_default_str()->check(CLI::IsMember({"encrypt", "sign", "none"}));
  init_cmd->add_option("--rtps-protection", rtps, "every RTPS message as a whole: encrypt, sign or none")
      ->capture_default_str()->check(CLI::IsMember({"encrypt", "sign", "none"}));
  auto* verify_cmd = app.add_subcommand("verify", "check a participant folder: certificate and signatures");
  verify_cmd->add_option("folder", folder, "a participant's folder (DIR/NAME)")->required();
  return swarm::cli::run(app, argc, argv, [&] {
    auto upper = [](std::string v) {
      for (auto& c : v) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
      return v;
    };
    if (*init_cmd) return init(fleet_path, out_dir, days, force, {upper(discovery), upper(metadata), upper(rtps)});
    return verify(folder);
  });
}
