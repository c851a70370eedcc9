// `swarm info FILE`: what an MCAP file holds (like `mcap info`); works on a cut-off file.
#include <cstdio>

#include "swarm/cli/cli.hpp"
#include "swarm/mcap/file_summary.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Describe an MCAP file: time span, size, compression, and per channel its topic, partition, type, "
               "QoS, message count and rate. A file cut off while recording is read up to its last complete "
               "chunk, with a warning.",
               "swarm info"};
  std::string path;
  app.add_option("file", path, "the .mcap file")->required();
  return swarm::cli::run(app, argc, argv, [&] {
    swarm::mcap::Reader reader(path);
    auto s = swarm::mcap::summarize(reader);
    std::fputs(swarm::mcap::format_summary(s).c_str(), stdout);
    return swarm::cli::kExitOk;
  });
}
