// `swarm topics`: the topic table, and the IDL of each type.
#include <cstdio>

#include "swarm/cli/cli.hpp"
#include "swarm/dds/topics.hpp"
#include "swarm/core/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"List the topics the system uses, with their types and QoS.", "swarm topics"};
  bool show_idl = false;
  std::string only;
  app.add_flag("--idl", show_idl, "also print each type's flattened IDL definition");
  app.add_option("topic", only, "show only this topic");
  return swarm::cli::run(app, argc, argv, [&] {
    bool found = false;
    for (const auto& t : swarm::dds::topics()) {
      if (!only.empty() && t.name != only) continue;
      found = true;
      std::string scope = t.per_team ? ", per team" : t.also_in_team_partitions ? ", default and team partitions" : "";
      if (!t.instance_partition.empty()) scope += ", per instance (partition " + std::string(t.instance_partition) + "<key>)";
      std::printf("%-26s %-28s %s%s\n", std::string(t.name).c_str(), std::string(t.type->name).c_str(),
                  swarm::dds::describe(t.qos).c_str(), scope.c_str());
      if (show_idl) std::printf("%s\n", t.type->idl().c_str());
    }
    if (!found) throw swarm::Error("unknown topic '" + only + "' (swarm topics lists them)");
    return 0;
  });
}
