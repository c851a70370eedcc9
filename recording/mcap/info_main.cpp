// `swarm info FILE`: what an MCAP file holds (like `mcap info`); works on a cut-off file.
// `--verify` reads every chunk and checks its CRC: exit 1 when one is corrupt.
#include <cstdio>

#include "swarm/cli/cli.hpp"
#include "swarm/mcap/file_summary.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Describe an MCAP file: time span, size, compression, and per channel its topic, partition, type, "
               "QoS, message count and rate. A file cut off while recording is read up to its last complete "
               "chunk, with a warning.",
               "swarm info"};
  std::string path;
  bool verify = false;
  app.add_option("file", path, "the .mcap file")->required();
  app.add_flag("--verify", verify,
               "read every chunk and check its CRC (a closed file's counts are otherwise its summary's); exit 1 when "
               "a chunk is corrupt, and say which");
  return swarm::cli::run(app, argc, argv, [&] {
    swarm::mcap::Reader reader(path);
    auto s = swarm::mcap::summarize(reader, verify);
    std::fputs(swarm::mcap::format_summary(s).c_str(), stdout);
    return verify && !s.bad_chunks.empty() ? swarm::cli::kExitFailed : swarm::cli::kExitOk;
  });
}
