// Test helpers for the MCAP tests: a temporary folder, sample files, cut-off copies.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "swarm/mcap/reader.hpp"
#include "swarm/mcap/writer.hpp"
#include "swarm/msg/cdr.hpp"
#include "swarm/msg/sensing.hpp"
#include "swarm/msg/type_support.hpp"

namespace swarm::mcap::test {

// A fresh folder under $TMPDIR, removed with the object.
class TempDir {
 public:
  TempDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "swarm-mcap-XXXXXX").string();
    if (!::mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed");
    path_ = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

inline std::vector<std::uint8_t> read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void write_all(const std::string& path, std::span<const std::uint8_t> bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

inline std::vector<std::uint8_t> pose_cdr(unsigned i) {
  msg::VehiclePose p;
  p.vehicle_id = static_cast<std::uint16_t>(i % 7 + 1);
  p.team = i % 2 ? msg::Team::red : msg::Team::blue;
  p.motion = {static_cast<float>(i), 2.0f * static_cast<float>(i), 0.5f, -0.5f};
  p.stamp_ns = 1000 + static_cast<std::int64_t>(i);
  std::vector<std::uint8_t> b;
  EXPECT_EQ(msg::cdr::encode(p, b), "");
  return b;
}

inline std::uint16_t add_pose_schema(Writer& w) {
  const auto& ts = msg::type_support<msg::VehiclePose>();
  std::string idl = ts.idl();
  return w.add_schema(ts.name, "omgidl", {reinterpret_cast<const std::uint8_t*>(idl.data()), idl.size()});
}

// `count` VehiclePose messages on `channels` channels, log time 1 ms apart from 1e18 ns.
inline void write_pose_file(const std::string& path, unsigned count, WriterOptions o = {}, unsigned channels = 2) {
  Writer w(path, o);
  auto schema = add_pose_schema(w);
  std::vector<std::uint16_t> ids;
  for (unsigned c = 0; c < channels; ++c)
    ids.push_back(w.add_channel(schema, "swarm/mocap/pose", "cdr", {{"partition", "p" + std::to_string(c)}}));
  for (unsigned i = 0; i < count; ++i) {
    auto data = pose_cdr(i);
    Message m;
    m.channel_id = ids[i % ids.size()];
    m.sequence = i;
    m.log_time_ns = 1'000'000'000'000'000'000ull + i * 1'000'000ull;
    m.publish_time_ns = m.log_time_ns - 7;
    m.data = data;
    w.write(m);
  }
  w.close();
}

struct Got {
  std::uint16_t channel;
  std::uint32_t sequence;
  std::uint64_t log_time_ns, publish_time_ns;
  std::vector<std::uint8_t> data;
};

inline ReadStatus read_all_messages(Reader& r, std::vector<Got>& out, ReadOrder order = ReadOrder::file) {
  return r.read_messages(order, [&](const MessageView& v) {
    out.push_back({v.channel.id, v.message.sequence, v.message.log_time_ns, v.message.publish_time_ns,
                   {v.message.data.begin(), v.message.data.end()}});
    return true;
  });
}

}  // namespace swarm::mcap::test
