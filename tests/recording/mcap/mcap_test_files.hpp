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
#include "support/temp_files.hpp"

namespace swarm::mcap::test {

using swarm::test::read_all;
using swarm::test::TempDir;
using swarm::test::write_all;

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
