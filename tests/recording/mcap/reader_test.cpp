// The MCAP reader on bad input: files cut off at every byte, non-MCAP files, corrupt
// chunks and summaries; and log-time order across chunks that overlap in time.
#include "swarm/mcap/reader.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <functional>

#include "mcap_test_files.hpp"
#include "swarm/core/error.hpp"

namespace swarm::mcap {
namespace {

using test::TempDir;

// A cut-off copy must yield exactly the messages of the chunks that lie wholly before the cut,
// in order, and say it is truncated; never throw past the magic, never hang.
void check_cut(const std::vector<std::uint8_t>& full, const std::vector<ChunkIndex>& chunks,
               const std::vector<test::Got>& all, std::size_t cut, const std::string& path) {
  SCOPED_TRACE("cut at byte " + std::to_string(cut) + " of " + std::to_string(full.size()));
  test::write_all(path, {full.data(), cut});
  if (cut < 8) {
    try {
      Reader r(path);
      FAIL() << "a file shorter than the magic must be refused";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("truncated MCAP file"), std::string::npos) << e.what();
    }
    return;
  }
  Reader r(path);
  std::vector<test::Got> got;
  auto status = test::read_all_messages(r, got);
  std::size_t expected = 0;
  for (const auto& ci : chunks)
    if (ci.chunk_start_offset + ci.chunk_length <= cut) expected = &ci - chunks.data() + 1;
  std::size_t expected_messages = 0;
  // Messages per chunk, from the complete file's index.
  for (std::size_t c = 0; c < expected; ++c) {
    for (const auto& g : all)
      if (g.log_time_ns >= chunks[c].message_start_time_ns && g.log_time_ns <= chunks[c].message_end_time_ns)
        ++expected_messages;
  }
  EXPECT_EQ(status.chunks, expected);
  ASSERT_EQ(got.size(), expected_messages) << status.message;
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].sequence, all[i].sequence);
    EXPECT_EQ(got[i].data, all[i].data);
  }
  if (cut == full.size()) {
    EXPECT_TRUE(status.ok) << status.message;
  } else if (!status.ok) {
    EXPECT_TRUE(status.truncated) << status.message;
    EXPECT_NE(status.message.find("truncated"), std::string::npos) << status.message;
    EXPECT_NE(status.message.find(path), std::string::npos) << status.message;
    EXPECT_LE(status.stop_offset, cut);
  } else {
    // Only when the whole data section survived (the cut is in the summary or footer).
    EXPECT_EQ(got.size(), all.size());
  }
}

class mcap_reader_truncation : public ::testing::TestWithParam<Compression> {};

TEST_P(mcap_reader_truncation, EveryByteOfASmallFile) {
  TempDir dir;
  const auto path = dir.file("small.mcap");
  WriterOptions o;
  o.compression = GetParam();
  o.chunk_size_bytes = 300;
  test::write_pose_file(path, 40, o);
  const auto full = test::read_all(path);
  Reader whole(path);
  ASSERT_TRUE(whole.has_summary());
  const auto chunks = whole.chunk_indexes();
  ASSERT_GT(chunks.size(), 3u);
  std::vector<test::Got> all;
  ASSERT_TRUE(test::read_all_messages(whole, all).ok);
  ASSERT_EQ(all.size(), 40u);
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t cut = 0; cut <= full.size(); ++cut) check_cut(full, chunks, all, cut, dir.file("cut.mcap"));
  // Loose: a file per byte on two cores other engineers' builds share (27 s measured at a
  // load of 28); the bound only catches a reader that degenerates (quadratic rescans).
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(90));
}

INSTANTIATE_TEST_SUITE_P(compressions, mcap_reader_truncation,
                         ::testing::Values(Compression::zstd, Compression::lz4, Compression::none),
                         [](const auto& param_info) { return std::string(to_string(param_info.param)); });

TEST(mcap_reader, StrideThroughALargeFile) {
  TempDir dir;
  const auto path = dir.file("large.mcap");
  WriterOptions o;
  o.chunk_size_bytes = 64 * 1024;
  test::write_pose_file(path, 60000, o, 4);
  const auto full = test::read_all(path);
  Reader whole(path);
  const auto chunks = whole.chunk_indexes();
  std::vector<test::Got> all;
  ASSERT_TRUE(test::read_all_messages(whole, all).ok);
  ASSERT_GT(chunks.size(), 10u);
  // A prime stride, plus the bytes around every chunk boundary.
  std::vector<std::size_t> cuts;
  for (std::size_t c = 0; c < full.size(); c += 7919) cuts.push_back(c);
  for (const auto& ci : chunks)
    for (std::int64_t d = -2; d <= 2; ++d) cuts.push_back(static_cast<std::size_t>(
        static_cast<std::int64_t>(ci.chunk_start_offset + ci.chunk_length) + d));
  for (auto cut : cuts) check_cut(full, chunks, all, std::min(cut, full.size()), dir.file("cut.mcap"));
}

TEST(mcap_reader, TruncationMessageSaysWhereAndWhy) {
  TempDir dir;
  const auto path = dir.file("f.mcap");
  WriterOptions o;
  o.chunk_size_bytes = 300;
  test::write_pose_file(path, 40, o);
  auto full = test::read_all(path);
  Reader whole(path);
  const auto& second = whole.chunk_indexes().at(1);
  const auto cut_path = dir.file("cut.mcap");
  test::write_all(cut_path, {full.data(), static_cast<std::size_t>(second.chunk_start_offset + 20)});
  Reader r(cut_path);
  EXPECT_FALSE(r.has_summary());
  std::vector<test::Got> got;
  auto status = test::read_all_messages(r, got);
  EXPECT_FALSE(status.ok);
  EXPECT_TRUE(status.truncated);
  EXPECT_EQ(status.chunks, 1u);
  EXPECT_EQ(status.stop_offset, second.chunk_start_offset);
  EXPECT_NE(status.message.find("the Chunk record at byte " + std::to_string(second.chunk_start_offset)),
            std::string::npos)
      << status.message;
}

TEST(mcap_reader, RefusesANonMcapFile) {
  TempDir dir;
  const auto path = dir.file("not.mcap");
  std::string text = "hello, this is not an MCAP file at all";
  test::write_all(path, {reinterpret_cast<const std::uint8_t*>(text.data()), text.size()});
  try {
    Reader r(path);
    FAIL() << "accepted a text file";
  } catch (const Error& e) {
    std::string what = e.what();
    EXPECT_NE(what.find(path + ": not an MCAP file"), std::string::npos) << what;
    EXPECT_NE(what.find("68 65 6c 6c"), std::string::npos) << what;  // "hell"
  }
  EXPECT_THROW(Reader(dir.file("missing.mcap")), Error);
  test::write_all(path, std::vector<std::uint8_t>{});
  EXPECT_THROW(Reader{path}, Error);
}

// The messages of `all` outside chunk `skip` (by its log-time range; the test files' chunks do not overlap).
std::vector<test::Got> outside(const std::vector<test::Got>& all, const ChunkIndex& skip) {
  std::vector<test::Got> out;
  for (const auto& g : all)
    if (g.log_time_ns < skip.message_start_time_ns || g.log_time_ns > skip.message_end_time_ns) out.push_back(g);
  return out;
}

// A small recording (40 messages in chunks of 300 bytes, compression `c`) and `bad.mcap`, a
// copy with `damage` done to its bytes at chunk `chunk` (its index entry given).
struct Damaged {
  std::string path;               // the damaged copy
  std::vector<test::Got> all;     // the intact file's messages
  std::size_t chunks = 0;         // the intact file's chunk count
  ChunkIndex chunk;               // the damaged chunk
};

Damaged damaged_copy(const TempDir& dir, Compression c, std::size_t chunk,
                     const std::function<void(std::vector<std::uint8_t>&, const ChunkIndex&)>& damage) {
  const auto path = dir.file("f.mcap");
  WriterOptions o;
  o.compression = c;
  o.chunk_size_bytes = 300;
  test::write_pose_file(path, 40, o);
  Reader whole(path);
  Damaged d{dir.file("bad.mcap"), {}, whole.chunk_indexes().size(), whole.chunk_indexes().at(chunk)};
  EXPECT_TRUE(test::read_all_messages(whole, d.all).ok);
  auto bytes = test::read_all(path);
  damage(bytes, d.chunk);
  test::write_all(d.path, bytes);
  return d;
}

TEST(mcap_reader, AChunkWithABadCrcIsSkippedAndTheRestRead) {
  TempDir dir;
  // Flip a byte of a message payload inside the second chunk (uncompressed: the CRC catches it).
  const auto d = damaged_copy(dir, Compression::none, 1, [](auto& bytes, const ChunkIndex& ci) {
    bytes[ci.chunk_start_offset + ci.chunk_length - 5] ^= 0x40;
  });
  const auto& all = d.all;
  const auto& second = d.chunk;
  const auto& bad = d.path;
  const auto n = d.chunks;
  ASSERT_GE(n, 4u);
  const std::string where = "Chunk at byte " + std::to_string(second.chunk_start_offset) + ": uncompressed_crc";
  for (auto order : {ReadOrder::file, ReadOrder::log_time}) {
    SCOPED_TRACE(order == ReadOrder::file ? "file order" : "log-time order");
    Reader r(bad);
    EXPECT_TRUE(r.has_summary());  // the summary itself is intact
    std::vector<test::Got> got;
    auto status = test::read_all_messages(r, got, order);
    EXPECT_FALSE(status.ok);
    EXPECT_FALSE(status.truncated);
    EXPECT_EQ(status.chunks, n - 1);
    ASSERT_EQ(status.skipped.size(), 1u);
    EXPECT_EQ(status.skipped[0].offset, second.chunk_start_offset);
    EXPECT_EQ(status.skipped[0].start_ns, second.message_start_time_ns);
    EXPECT_EQ(status.skipped[0].why.find("uncompressed_crc is 0x"), 0u) << status.skipped[0].why;
    EXPECT_NE(status.message.find("1 corrupt chunk(s) skipped"), std::string::npos) << status.message;
    EXPECT_NE(status.message.find("the first at byte " + std::to_string(second.chunk_start_offset) + ": uncompressed_crc"),
              std::string::npos)
        << status.message;
    // every message of every other chunk, in order
    const auto expected = outside(all, second);
    ASSERT_EQ(got.size(), expected.size());
    for (std::size_t i = 0; i < got.size(); ++i) EXPECT_EQ(got[i].sequence, expected[i].sequence);
  }
  // Asked to stop there, it does, after the first chunk's messages.
  Reader r(bad);
  std::vector<test::Got> got;
  auto status = r.read_messages(ReadOrder::file, [&](const MessageView&) { return got.emplace_back(), true; },
                                OnBadChunk::stop);
  EXPECT_FALSE(status.ok);
  EXPECT_EQ(status.chunks, 1u);
  EXPECT_TRUE(status.skipped.empty());
  EXPECT_EQ(status.stop_offset, second.chunk_start_offset);
  EXPECT_NE(status.message.find(where), std::string::npos) << status.message;
}

TEST(mcap_reader, CorruptCompressedDataIsSkipped) {
  TempDir dir;
  for (auto c : {Compression::zstd, Compression::lz4}) {
    SCOPED_TRACE(std::string(to_string(c)));
    const auto d = damaged_copy(dir, c, 0, [](auto& bytes, const ChunkIndex& ci) {
      for (std::uint64_t i = ci.chunk_length - ci.compressed_size + 4; i < ci.chunk_length; i += 3)
        bytes[ci.chunk_start_offset + i] ^= 0x5A;
    });
    Reader r(d.path);
    std::vector<test::Got> got;
    auto status = test::read_all_messages(r, got);
    EXPECT_FALSE(status.ok);
    ASSERT_EQ(status.skipped.size(), 1u);
    EXPECT_EQ(status.skipped[0].offset, d.chunk.chunk_start_offset);
    EXPECT_NE(status.message.find("the first at byte " + std::to_string(d.chunk.chunk_start_offset)), std::string::npos)
        << status.message;
    EXPECT_EQ(got.size(), outside(d.all, d.chunk).size());
  }
}

// A chunk that claims a gigabyte of records in a few hundred compressed bytes is refused before
// anything is allocated (the fuzzer's case: a 5 KB file that made the reader clear 2 GB).
TEST(mcap_reader, AnOverstatedUncompressedSizeIsRefusedUpFront) {
  TempDir dir;
  for (auto c : {Compression::zstd, Compression::lz4}) {
    SCOPED_TRACE(std::string(to_string(c)));
    const auto d = damaged_copy(dir, c, 0, [](auto& bytes, const ChunkIndex& ci) {
      const std::uint64_t huge = 1ull << 30;  // the Chunk's uncompressed_size: after the opcode, length and two times
      std::memcpy(&bytes[ci.chunk_start_offset + 1 + 8 + 16], &huge, 8);
    });
    Reader r(d.path);
    std::vector<test::Got> got;
    auto status = test::read_all_messages(r, got);
    ASSERT_EQ(status.skipped.size(), 1u) << status.message;
    EXPECT_NE(status.skipped[0].why.find(c == Compression::zstd ? "the zstd frame holds" : "bytes of lz4 data can hold"),
              std::string::npos)
        << status.skipped[0].why;
  }
}

TEST(mcap_reader, ACorruptSummaryFallsBackToScanning) {
  TempDir dir;
  const auto path = dir.file("f.mcap");
  WriterOptions o;
  o.chunk_size_bytes = 300;
  test::write_pose_file(path, 40, o);
  auto bytes = test::read_all(path);
  bytes[bytes.size() - 8 - 29 - 10] ^= 0xFF;  // inside the summary offsets: the summary CRC fails
  test::write_all(path, bytes);
  Reader r(path);
  EXPECT_FALSE(r.has_summary());
  EXPECT_NE(r.index_status().message.find("summary_crc"), std::string::npos) << r.index_status().message;
  std::vector<test::Got> got;
  auto status = test::read_all_messages(r, got);
  EXPECT_TRUE(status.ok) << status.message;
  EXPECT_EQ(got.size(), 40u);
}

TEST(mcap_reader, LogTimeOrderMergesOverlappingChunks) {
  TempDir dir;
  const auto path = dir.file("f.mcap");
  WriterOptions o;
  o.chunk_size_bytes = 200;
  {
    Writer w(path, o);
    auto schema = test::add_pose_schema(w);
    auto ch = w.add_channel(schema, "t", "cdr", {});
    // Interleaved times: every chunk overlaps the next; and one late message far back.
    std::vector<std::uint64_t> times;
    for (unsigned i = 0; i < 60; ++i) times.push_back(1000 + (i % 2 ? i * 10 : i * 10 + 25));
    times.push_back(1001);
    for (unsigned i = 0; i < times.size(); ++i) {
      auto d = test::pose_cdr(i);
      w.write({ch, i, times[i], times[i], d});
    }
  }
  for (bool truncate : {false, true}) {
    SCOPED_TRACE(truncate ? "scanned" : "indexed");
    std::string p = path;
    if (truncate) {
      auto b = test::read_all(path);
      p = dir.file("cut.mcap");
      test::write_all(p, {b.data(), b.size() - 40});
    }
    Reader r(p);
    std::vector<test::Got> got;
    auto status = test::read_all_messages(r, got, ReadOrder::log_time);
    ASSERT_EQ(got.size(), 61u) << status.message;
    for (std::size_t i = 1; i < got.size(); ++i) EXPECT_LE(got[i - 1].log_time_ns, got[i].log_time_ns) << i;
    got.clear();
    test::read_all_messages(r, got, ReadOrder::file);
    ASSERT_EQ(got.size(), 61u);
    for (std::size_t i = 0; i < got.size(); ++i) EXPECT_EQ(got[i].sequence, i);
  }
}

TEST(mcap_reader, CallbackCanStopEarly) {
  TempDir dir;
  const auto path = dir.file("f.mcap");
  test::write_pose_file(path, 100);
  Reader r(path);
  int n = 0;
  auto status = r.read_messages(ReadOrder::file, [&](const MessageView&) { return ++n < 10; });
  EXPECT_TRUE(status.ok);
  EXPECT_EQ(n, 10);
}

}  // namespace
}  // namespace swarm::mcap
