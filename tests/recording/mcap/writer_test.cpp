// The MCAP writer: every message type round trips field for field through every compression,
// and the file's structure (summary, indexes, CRCs) is what the specification says.
#include "swarm/mcap/writer.hpp"

#include <gtest/gtest.h>
#include <zlib.h>

#include <map>

#include "support/fill.hpp"
#include "mcap_test_files.hpp"
#include "swarm/core/error.hpp"
#include "swarm/dds/topics.hpp"
#include "swarm/mcap/reader.hpp"
#include "swarm/msg/messages.hpp"

namespace swarm::mcap {
namespace {

using test::TempDir;

std::uint64_t le64(const std::vector<std::uint8_t>& b, std::size_t at) {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(b[at + i]) << (8 * i);
  return v;
}
std::uint32_t le32(const std::vector<std::uint8_t>& b, std::size_t at) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(b[at + i]) << (8 * i);
  return v;
}
std::uint32_t crc(const std::vector<std::uint8_t>& b, std::size_t from, std::size_t to) {
  return static_cast<std::uint32_t>(::crc32(0, b.data() + from, static_cast<uInt>(to - from)));
}

class mcap_writer : public ::testing::TestWithParam<Compression> {};

TEST_P(mcap_writer, EveryTypeRoundTripsFieldForField) {
  TempDir dir;
  const auto path = dir.file("all.mcap");
  WriterOptions o;
  o.compression = GetParam();
  o.chunk_size_bytes = 4096;  // several chunks: the camera frame alone fills one
  constexpr unsigned kPerType = 3;
  std::map<std::string, std::uint16_t> channel_of;  // type name -> channel
  {
    Writer w(path, o);
    std::uint64_t t = 5'000'000'000;
    swarm::test::for_each_type<msg::AllMessages>([&]<class T>() {
      const auto& ts = msg::type_support<T>();
      std::string idl = ts.idl();
      auto schema = w.add_schema(ts.name, "omgidl", {reinterpret_cast<const std::uint8_t*>(idl.data()), idl.size()});
      auto channel = w.add_channel(schema, "test/" + std::string(ts.name), "cdr", {{"qos", "x"}, {"partition", ""}});
      channel_of[std::string(ts.name)] = channel;
      for (unsigned seed = 1; seed <= kPerType; ++seed) {
        std::vector<std::uint8_t> bytes;
        const T msg = swarm::test::filled<T>(seed * 100);
        ASSERT_EQ(msg::cdr::encode(msg, bytes), "");
        w.write({channel, seed, t, t - 3, bytes});
        t += 1000;
      }
    });
    w.close();
  }
  Reader r(path);
  ASSERT_TRUE(r.has_summary()) << r.index_status().message;
  ASSERT_TRUE(r.index_status().ok) << r.index_status().message;
  EXPECT_GT(r.chunk_indexes().size(), 1u);
  for (const auto& ci : r.chunk_indexes()) EXPECT_EQ(ci.compression, chunk_name(GetParam()));
  std::map<std::uint16_t, std::vector<std::vector<std::uint8_t>>> got;
  std::uint64_t last_t = 0;
  auto status = r.read_messages(ReadOrder::log_time, [&](const MessageView& v) {
    EXPECT_GE(v.message.log_time_ns, last_t);
    last_t = v.message.log_time_ns;
    EXPECT_EQ(v.message.publish_time_ns, v.message.log_time_ns - 3);
    EXPECT_NE(v.schema, nullptr);
    got[v.channel.id].emplace_back(v.message.data.begin(), v.message.data.end());
    return true;
  });
  ASSERT_TRUE(status.ok) << status.message;
  EXPECT_EQ(status.messages, kPerType * std::tuple_size_v<msg::AllMessages>);
  swarm::test::for_each_type<msg::AllMessages>([&]<class T>() {
    const auto& ts = msg::type_support<T>();
    SCOPED_TRACE(std::string(ts.name));
    auto channel = channel_of.at(std::string(ts.name));
    const auto& ch = r.channels().at(channel);
    EXPECT_EQ(ch.message_encoding, "cdr");
    EXPECT_EQ(ch.metadata.at("qos"), "x");
    const auto& schema = r.schemas().at(ch.schema_id);
    EXPECT_EQ(schema.name, ts.name);
    EXPECT_EQ(schema.encoding, "omgidl");
    EXPECT_EQ(std::string(schema.data.begin(), schema.data.end()), ts.idl());
    ASSERT_EQ(got[channel].size(), kPerType);
    for (unsigned seed = 1; seed <= kPerType; ++seed) {
      T out;
      ASSERT_EQ(msg::cdr::decode(got[channel][seed - 1], out), "");
      EXPECT_EQ(out, swarm::test::filled<T>(seed * 100));
    }
  });
  ASSERT_TRUE(r.statistics().has_value());
  EXPECT_EQ(r.statistics()->message_count, kPerType * std::tuple_size_v<msg::AllMessages>);
  EXPECT_EQ(r.statistics()->chunk_count, r.chunk_indexes().size());
  EXPECT_EQ(r.statistics()->channel_message_counts.at(channel_of.begin()->second), kPerType);
}

INSTANTIATE_TEST_SUITE_P(compressions, mcap_writer,
                         ::testing::Values(Compression::zstd, Compression::lz4, Compression::none),
                         [](const auto& param_info) { return std::string(to_string(param_info.param)); });

// The layout, checked byte by byte against the specification rather than through the reader.
TEST(mcap_writer_layout, MagicCrcsSummaryAndMessageIndexes) {
  TempDir dir;
  const auto path = dir.file("layout.mcap");
  WriterOptions o;
  o.compression = Compression::none;  // so the test can find messages inside the chunks
  o.chunk_size_bytes = 1000;
  test::write_pose_file(path, 100, o, 3);
  const auto b = test::read_all(path);
  ASSERT_GT(b.size(), 16u + 29u);
  EXPECT_TRUE(std::equal(kMagic.begin(), kMagic.end(), b.begin()));
  EXPECT_TRUE(std::equal(kMagic.begin(), kMagic.end(), b.end() - 8));
  // Header: profile "" and library "swarm".
  EXPECT_EQ(b[8], 0x01);
  EXPECT_EQ(le32(b, 17), 0u);
  EXPECT_EQ(le32(b, 21), 5u);
  EXPECT_EQ(std::string(b.begin() + 25, b.begin() + 30), "swarm");
  // Footer.
  const std::size_t footer = b.size() - 8 - 29;
  ASSERT_EQ(b[footer], 0x02);
  ASSERT_EQ(le64(b, footer + 1), 20u);
  const auto summary_start = le64(b, footer + 9);
  const auto summary_offset_start = le64(b, footer + 17);
  EXPECT_EQ(le32(b, footer + 25), crc(b, summary_start, footer + 25)) << "summary_crc";
  // DataEnd right before the summary, with the CRC of everything before it.
  const std::size_t data_end = summary_start - 13;
  ASSERT_EQ(b[data_end], 0x0F);
  EXPECT_EQ(le32(b, data_end + 9), crc(b, 0, data_end)) << "data_section_crc";
  // SummaryOffset records name groups that hold records of their opcode only.
  std::map<std::uint8_t, int> groups;
  for (std::size_t p = summary_offset_start; p < footer; p += 9 + le64(b, p + 1)) {
    ASSERT_EQ(b[p], 0x0E);
    auto op = b[p + 9];
    auto start = le64(b, p + 10), length = le64(b, p + 18);
    for (std::size_t q = start; q < start + length; q += 9 + le64(b, q + 1)) {
      EXPECT_EQ(b[q], op);
      ++groups[op];
    }
  }
  EXPECT_EQ(groups[0x03], 1);  // one schema
  EXPECT_EQ(groups[0x04], 3);  // three channels
  EXPECT_EQ(groups[0x0B], 1);  // statistics
  EXPECT_GT(groups[0x08], 3);  // chunk indexes
  // Every chunk index points at a chunk whose message indexes point at its messages.
  Reader r(path);
  ASSERT_TRUE(r.has_summary());
  std::uint64_t indexed = 0;
  for (const auto& ci : r.chunk_indexes()) {
    ASSERT_EQ(b[ci.chunk_start_offset], 0x06);
    EXPECT_EQ(9 + le64(b, ci.chunk_start_offset + 1), ci.chunk_length);
    const std::size_t records = ci.chunk_start_offset + 9 + 8 + 8 + 8 + 4 + 4 + 0 + 8;
    EXPECT_EQ(le32(b, ci.chunk_start_offset + 9 + 24), crc(b, records, records + ci.uncompressed_size))
        << "uncompressed_crc";
    std::uint64_t index_bytes = 0;
    for (const auto& [channel, at] : ci.message_index_offsets) {
      ASSERT_EQ(b[at], 0x07);
      EXPECT_EQ(le64(b, at + 9) & 0xFFFF, channel);
      const auto n = le32(b, at + 11);
      index_bytes += 9 + le64(b, at + 1);
      for (std::size_t e = 0; e < n; e += 16) {
        const auto log_time = le64(b, at + 15 + e), offset = le64(b, at + 15 + e + 8);
        const std::size_t msg = records + offset;
        ASSERT_EQ(b[msg], 0x05);
        EXPECT_EQ(le64(b, msg + 9) & 0xFFFF, channel);
        EXPECT_EQ(le64(b, msg + 9 + 6), log_time);
        ++indexed;
      }
    }
    EXPECT_EQ(index_bytes, ci.message_index_length);
  }
  EXPECT_EQ(indexed, 100u);
}

TEST(mcap_writer_layout, EmptyFileIsValid) {
  TempDir dir;
  const auto path = dir.file("empty.mcap");
  { Writer w(path); }
  Reader r(path);
  EXPECT_TRUE(r.index_status().ok) << r.index_status().message;
  std::vector<test::Got> got;
  auto status = test::read_all_messages(r, got);
  EXPECT_TRUE(status.ok) << status.message;
  EXPECT_TRUE(got.empty());
}

TEST(mcap_writer_layout, EveryCompleteChunkIsInTheFileBeforeClose) {
  TempDir dir;
  const auto path = dir.file("open.mcap");
  WriterOptions o;
  o.chunk_size_bytes = 500;
  Writer w(path, o);
  auto schema = test::add_pose_schema(w);
  auto channel = w.add_channel(schema, "swarm/mocap/pose", "cdr", {});
  unsigned written = 0;
  for (; written < 50; ++written) {
    auto d = test::pose_cdr(written);
    w.write({channel, written, 1000 + written, 1000 + written, d});
  }
  // Without close(): what a crash leaves. Every full chunk must be readable now.
  Reader r(path);
  EXPECT_TRUE(r.index_status().truncated);
  std::vector<test::Got> got;
  auto status = test::read_all_messages(r, got);
  EXPECT_GT(got.size(), 30u);
  EXPECT_LE(got.size(), 50u);
  const std::uint64_t record_bytes = 9 + 22 + test::pose_cdr(0).size();
  EXPECT_EQ(got.size() + w.pending_bytes() / record_bytes, 50u);
  w.flush();
  Reader r2(path);
  got.clear();
  test::read_all_messages(r2, got);
  EXPECT_EQ(got.size(), 50u);
}

TEST(mcap_writer_layout, BadPathIsAClearError) {
  try {
    Writer w("/nonexistent-folder/x.mcap");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-folder/x.mcap: cannot create"), std::string::npos) << e.what();
  }
}

TEST(mcap_compression_names, ParseAndPrint) {
  EXPECT_EQ(parse_compression("zstd"), Compression::zstd);
  EXPECT_EQ(parse_compression("lz4"), Compression::lz4);
  EXPECT_EQ(parse_compression("none"), Compression::none);
  EXPECT_THROW(parse_compression("gzip"), Error);
  EXPECT_EQ(chunk_name(Compression::none), "");
}

}  // namespace
}  // namespace swarm::mcap
