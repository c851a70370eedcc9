// view_probe PORT SECONDS MIN TOPIC...: a Foxglove WebSocket client of `swarm view` for the
// integration test and the benchmark (TOPIC "*": every advertised channel). Subscribes to the named channels, decodes
// every cdr message with our codec by the advertised schema name (and checks the advertised omgidl schema is the
// type's) and every json one as JSON, until each channel has MIN messages or SECONDS pass. Prints a line per channel
// and the vehicles of the last scene; exit 0 when every channel got MIN messages and all decoded, 1 otherwise.
#include <chrono>
#include <cstdio>
#include <map>
#include <string>

#include "swarm/dds/topics.hpp"
#include "ws_test_client.hpp"

int main(int argc, char** argv) {
  if (argc < 5) {
    std::fprintf(stderr, "usage: view_probe PORT SECONDS MIN TOPIC...\n");
    return 2;
  }
  const auto port = static_cast<std::uint16_t>(std::stoi(argv[1]));
  const double seconds = std::stod(argv[2]);
  const int min = std::stoi(argv[3]);
  struct Seen {
    std::uint32_t channel = 0;
    std::string encoding, schema_name;
    const swarm::msg::TypeSupport* type = nullptr;
    int messages = 0, bad = 0;
    std::string first_error;
  };
  std::map<std::string, Seen> want;
  bool every = false;
  for (int i = 4; i < argc; ++i)
    if (std::string(argv[i]) == "*")
      every = true;
    else
      want[argv[i]] = {};
  try {
    swarm::view::testing::Client c(port);
    auto adv = c.next_op("advertise");
    if (!adv) throw std::runtime_error("no advertise");
    nlohmann::json subs = nlohmann::json::array();
    std::map<std::uint32_t, std::string> by_sub;
    std::uint32_t next = 1;
    int bad_schema = 0;
    for (const auto& ch : (*adv)["channels"]) {
      auto it =
          every ? want.try_emplace(ch["topic"].get<std::string>()).first : want.find(ch["topic"].get<std::string>());
      if (it == want.end()) continue;
      auto& s = it->second;
      s.channel = ch["id"];
      s.encoding = ch["encoding"];
      s.schema_name = ch["schemaName"];
      if (s.encoding == "cdr") {
        const auto slash = it->first.find("/swarm/");
        const std::string base = slash == std::string::npos ? it->first : it->first.substr(slash + 1);
        const auto* t = swarm::dds::find_topic(base);
        if (t && t->type->name == s.schema_name && ch["schema"] == t->type->idl() && ch["schemaEncoding"] == "omgidl")
          s.type = t->type;
        else
          ++bad_schema, std::printf("%s: the advertised schema is not %s's\n", it->first.c_str(), base.c_str());
      }
      by_sub[next] = it->first;
      subs.push_back({{"id", next++}, {"channelId", s.channel}});
    }
    c.send({{"op", "subscribe"}, {"subscriptions", subs}});
    nlohmann::json last_scene;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    auto done = [&] {
      if (every) return false;  // until SECONDS
      for (const auto& [t, s] : want)
        if (s.messages < min) return false;
      return true;
    };
    while (!done() && std::chrono::steady_clock::now() < deadline) {
      auto m = c.next_message(std::chrono::milliseconds(500));
      if (!m) continue;
      auto it = by_sub.find(m->subscription());
      if (it == by_sub.end()) continue;
      auto& s = want[it->second];
      ++s.messages;
      std::string error;
      const auto p = m->payload();
      if (s.type) {
        void* msg = s.type->create();
        error = s.type->decode({reinterpret_cast<const std::uint8_t*>(p.data()), p.size()}, msg);
        s.type->destroy(msg);
      } else if (s.encoding == "json") {
        auto j = nlohmann::json::parse(p, nullptr, false);
        if (j.is_discarded()) error = "not JSON";
        if (it->second == "swarm/view/scene") last_scene = j;
      }
      if (!error.empty() && s.bad++ == 0) s.first_error = error;
    }
    bool ok = bad_schema == 0;
    for (const auto& [t, s] : want) {
      std::printf("%-40s channel %3u %-5s %-28s %6d messages %d undecodable%s%s\n", t.c_str(), s.channel,
                  s.encoding.c_str(), s.schema_name.c_str(), s.messages, s.bad, s.bad ? ": " : "",
                  s.first_error.c_str());
      ok = ok && s.channel != 0 && (every || s.messages >= min) && s.bad == 0;
    }
    if (last_scene.is_object()) {
      int vehicles = 0;
      for (const auto& e : last_scene["entities"])
        if (e["id"].get<std::string>().rfind("vehicle/", 0) == 0) ++vehicles;
      std::printf("scene: %d vehicles\n", vehicles);
    }
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::printf("view_probe: %s\n", e.what());
    return 1;
  }
}
