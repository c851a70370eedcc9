// What every `swarm-*` command shares: the DDS options (backend, domain, network profile),
// logging, signal handling, and the one seam where set-up errors become exit codes.
#pragma once

#include <CLI/CLI.hpp>

#include <atomic>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "swarm/core/limits.hpp"
#include "swarm/dds/participant.hpp"

namespace swarm::cli {

// Exit codes every command uses.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailed = 1;     // ran, but did not get what it needed (e.g. timeout)
inline constexpr int kExitUsage = 2;      // bad flag, bad file, bad profile: nothing ran

struct DdsFlags {
  std::string backend = "cyclone";
  int domain = 0;
  std::string network = "loopback";
  std::string security;  // a participant folder of `swarm security init`; "" is off
  // The participant options these flags describe; throws swarm::Error on bad values.
  dds::ParticipantOptions options(const std::string& participant_name) const;
};

// Adds --backend, --domain, --network, --security to `app`.
void add_dds_flags(CLI::App& app, DdsFlags& flags);

// Adds --log-level; call before parsing. SWARM_LOG_LEVEL is the default.
void add_log_flag(CLI::App& app, std::string& level);
void setup_logging(const std::string& level);

// Folders searched for named network profiles (`--network lan-peers`): profiles/ in each of
// data::search_dirs() ($SWARM_DATA_DIR, <prefix>/share/swarm).
std::vector<std::string> profile_dirs();

// A flag's file looked for as data::find() does (the working directory, $SWARM_DATA_DIR, the
// installation's data folder): `->transform(data_file())` on every flag that names a file.
CLI::Validator data_file();

// The machine-readable lines a command prints for scripts and for `swarm launch` ("match 1
// seed 1 outcome ...", "figures 1 id 3 ..."): each line of `file` that starts with `tag`, as
// a map (tag -> its value, then each key -> value). A file that cannot be read gives none.
std::vector<std::map<std::string, std::string>> read_tagged_lines(const std::string& file, const std::string& tag);

// SIGINT/SIGTERM set this; long-running commands poll it.
extern std::atomic<bool> g_stop;
void install_signal_handlers();

// Parses and runs `body`, turning CLI11 errors and swarm::Error into a message on stderr
// and exit code 2. `name` is the command as the user typed it ("swarm echo"). Anything else
// thrown becomes a one-line "internal error" and exit code 1 (a bug to report: input is
// meant to be refused before, with the field or flag named).
int run(CLI::App& app, int argc, char** argv, const std::function<int()>& body);

// A flag's check against a shared Range (swarm/core/limits.hpp), the file loaders' words:
// `app.add_option("--team-size", n, "...")->check(in_range(limits::kTeamSize))` refuses
// "--team-size 0" with "--team-size: 0 is out of range [1, 500]" (exit 2), and NaN, inf or
// trailing text with the flag named too.
CLI::Validator in_range(Range<int> r);
CLI::Validator in_range(Range<std::int64_t> r);
CLI::Validator in_range(Range<double> r);

// An output file a command will write (`--results FILE`, `--timeline PNG`): refused (a
// swarm::Error naming `flag`) when its folder does not exist or the path is a folder.
void check_output_file(const std::string& path, const std::string& flag);

// An output folder a command writes into (`-o DIR`): made if missing. Under the working
// directory (a relative path that stays inside it, as runs/train) missing parents are made
// too; anywhere else only the folder itself, inside an existing parent (`-o /nonexistent/x`
// creates nothing). `flag` names it in the swarm::Error.
void make_output_dir(const std::string& path, const std::string& flag);

}  // namespace swarm::cli
