// `swarm record-bench`: how fast the MCAP writer (and reader) goes with small messages,
// per compression. Writes VehiclePose samples as the recorder does (CDR bytes, one channel
// per vehicle), to a temporary file that it deletes.
#include <unistd.h>

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "swarm/cli/cli.hpp"
#include "swarm/mcap/reader.hpp"
#include "swarm/mcap/writer.hpp"
#include "swarm/msg/sensing.hpp"
#include "swarm/msg/type_support.hpp"

namespace {

struct Result {
  double write_s = 0, read_s = 0;
  std::uint64_t messages = 0, payload_bytes = 0, file_bytes = 0;
};

Result run_one(swarm::mcap::Compression c, std::uint64_t count, std::uint64_t chunk_bytes, const std::string& path) {
  const auto& ts = swarm::msg::type_support<swarm::msg::VehiclePose>();
  // Pre-encode a few distinct samples so the measure is the writer, not the CDR codec.
  std::vector<std::vector<std::uint8_t>> samples(64);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    swarm::msg::VehiclePose p;
    p.vehicle_id = static_cast<std::uint16_t>(1 + i % 16);
    p.team = i % 2 ? swarm::msg::Team::red : swarm::msg::Team::blue;
    p.motion = {static_cast<float>(std::cos(0.1 * static_cast<double>(i)) * 10), static_cast<float>(i), 0.5f, -0.5f};
    p.yaw_rad = static_cast<float>(i) * 0.01f;
    p.quality = 1;
    p.stamp_ns = 1'700'000'000'000'000'000 + static_cast<std::int64_t>(i) * 1'000'000;
    ts.encode(&p, samples[i]);
  }
  swarm::mcap::WriterOptions wo;
  wo.compression = c;
  wo.chunk_size_bytes = chunk_bytes;
  Result r;
  auto t0 = std::chrono::steady_clock::now();
  {
    swarm::mcap::Writer w(path, wo);
    std::string idl = ts.idl();
    auto schema = w.add_schema(ts.name, "omgidl", {reinterpret_cast<const std::uint8_t*>(idl.data()), idl.size()});
    std::vector<std::uint16_t> channels;
    for (int v = 0; v < 16; ++v) channels.push_back(w.add_channel(schema, "swarm/mocap/pose", "cdr", {{"vehicle", std::to_string(v)}}));
    std::uint64_t t_ns = 1'700'000'000'000'000'000ull;
    for (std::uint64_t i = 0; i < count; ++i) {
      const auto& s = samples[i % samples.size()];
      swarm::mcap::Message m;
      m.channel_id = channels[i % channels.size()];
      m.sequence = static_cast<std::uint32_t>(i);
      m.log_time_ns = t_ns + i * 1'000'000;  // 1 kHz
      m.publish_time_ns = m.log_time_ns - 200'000;
      m.data = s;
      w.write(m);
      r.payload_bytes += s.size();
    }
    w.close();
  }
  r.write_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.file_bytes = std::filesystem::file_size(path);
  t0 = std::chrono::steady_clock::now();
  swarm::mcap::Reader reader(path);
  auto st = reader.read_messages(swarm::mcap::ReadOrder::file, [](const swarm::mcap::MessageView&) { return true; });
  r.read_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.messages = st.messages;
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"MCAP writer/reader throughput with small messages (VehiclePose), per compression.",
               "swarm record-bench"};
  std::uint64_t count = 1'000'000, chunk = 1 << 20;
  std::string dir = std::filesystem::temp_directory_path().string();
  app.add_option("--count", count, "messages per compression")->capture_default_str();
  app.add_option("--chunk-size", chunk, "chunk size threshold in bytes")->capture_default_str();
  app.add_option("--dir", dir, "folder for the temporary file")->capture_default_str();
  return swarm::cli::run(app, argc, argv, [&] {
    std::printf("%-5s %10s %12s %12s %12s %10s %12s\n", "comp", "messages", "write msg/s", "write MB/s", "file MB",
                "ratio", "read msg/s");
    for (auto c : {swarm::mcap::Compression::zstd, swarm::mcap::Compression::lz4, swarm::mcap::Compression::none}) {
      auto path = fmt::format("{}/swarm-record-bench-{}.mcap", dir, ::getpid());
      auto r = run_one(c, count, chunk, path);
      std::filesystem::remove(path);
      if (r.messages != count) {
        std::fprintf(stderr, "swarm record-bench: read back %llu of %llu messages\n",
                     static_cast<unsigned long long>(r.messages), static_cast<unsigned long long>(count));
        return swarm::cli::kExitFailed;
      }
      // MB/s counts the message payload (CDR bytes) written, 1 MB = 1e6 bytes.
      std::printf("%-5s %10llu %12.0f %12.1f %12.2f %10.2f %12.0f\n", std::string(to_string(c)).c_str(),
                  static_cast<unsigned long long>(count), static_cast<double>(count) / r.write_s,
                  static_cast<double>(r.payload_bytes) / r.write_s / 1e6, static_cast<double>(r.file_bytes) / 1e6,
                  static_cast<double>(r.payload_bytes) / static_cast<double>(r.file_bytes),
                  static_cast<double>(count) / r.read_s);
    }
    return swarm::cli::kExitOk;
  });
}
