// Writes the generated seed corpora of the fuzz targets that have no real files in the tree:
// DIR/cdr (each message type, default and with every field filled: the type's index byte, then
// the sample) and DIR/mcap (small recordings with several chunks, each compression).
// Usage: fuzz_seeds DIR
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "support/fill.hpp"
#include "swarm/mcap/writer.hpp"
#include "swarm/msg/cdr.hpp"
#include "swarm/msg/messages.hpp"
#include "swarm/msg/type_support.hpp"

namespace {

namespace fs = std::filesystem;
namespace msg = swarm::msg;

void write(const fs::path& p, const std::vector<std::uint8_t>& bytes) {
  std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()),
                                           static_cast<std::streamsize>(bytes.size()));
}

template <class T>
void cdr_seeds(const fs::path& dir) {
  const auto types = msg::all_types();
  std::uint8_t index = 0;
  while (index < types.size() && types[index]->name != msg::type_support<T>().name) ++index;
  int n = 0;
  for (const T& m : {T{}, swarm::test::filled<T>()}) {
    std::vector<std::uint8_t> bytes{index};
    std::vector<std::uint8_t> cdr;
    if (!msg::cdr::encode(m, cdr).empty()) continue;
    bytes.insert(bytes.end(), cdr.begin(), cdr.end());
    std::string name(msg::type_support<T>().name);
    write(dir / (name.substr(name.rfind(':') + 1) + "-" + std::to_string(n++) + ".bin"), bytes);
  }
}

void mcap_seed(const fs::path& path, swarm::mcap::Compression c) {
  swarm::mcap::WriterOptions o;
  o.compression = c;
  o.chunk_size_bytes = 400;
  swarm::mcap::Writer w(path.string(), o);
  const auto& ts = msg::type_support<msg::VehiclePose>();
  const std::string idl = ts.idl();
  const auto schema = w.add_schema(ts.name, "omgidl", {reinterpret_cast<const std::uint8_t*>(idl.data()), idl.size()});
  const std::uint16_t channels[] = {w.add_channel(schema, "swarm/mocap/pose", "cdr", {{"partition", "vehicle/1"}}),
                                    w.add_channel(schema, "swarm/perception/pose", "cdr", {})};
  for (unsigned i = 0; i < 40; ++i) {
    auto pose = swarm::test::filled<msg::VehiclePose>(i + 1);
    std::vector<std::uint8_t> data;
    (void)msg::cdr::encode(pose, data);
    swarm::mcap::Message m;
    m.channel_id = channels[i % 2];
    m.sequence = i;
    m.log_time_ns = 1'000'000'000ull + (i * 7 % 40) * 1'000'000ull;  // not in order: chunks overlap in time
    m.publish_time_ns = m.log_time_ns;
    m.data = data;
    w.write(m);
  }
  w.close();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2 || std::string(argv[1]) == "--help") {
    std::printf("usage: %s DIR   (writes DIR/cdr and DIR/mcap)\n", argv[0]);
    return argc == 2 ? 0 : 2;
  }
  const fs::path dir = argv[1];
  fs::create_directories(dir / "cdr");
  fs::create_directories(dir / "mcap");
  swarm::test::for_each_type<msg::AllMessages>([&]<class T>() { cdr_seeds<T>(dir / "cdr"); });
  mcap_seed(dir / "mcap" / "none.mcap", swarm::mcap::Compression::none);
  mcap_seed(dir / "mcap" / "lz4.mcap", swarm::mcap::Compression::lz4);
  mcap_seed(dir / "mcap" / "zstd.mcap", swarm::mcap::Compression::zstd);
  std::printf("seeds written to %s\n", dir.c_str());
  return 0;
}
