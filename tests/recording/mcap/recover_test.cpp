// recover(): a cut-off file becomes a valid, closed file with the surviving messages.
#include "swarm/mcap/recover.hpp"

#include <gtest/gtest.h>

#include "mcap_test_files.hpp"
#include "swarm/mcap/file_summary.hpp"
#include "swarm/core/error.hpp"

namespace swarm::mcap {
namespace {

using test::TempDir;

TEST(mcap_recover, CutOffFileBecomesValidWithTheSurvivingMessages) {
  TempDir dir;
  const auto path = dir.file("f.mcap");
  WriterOptions o;
  o.compression = Compression::lz4;
  o.chunk_size_bytes = 400;
  test::write_pose_file(path, 200, o, 3);
  Reader whole(path);
  std::vector<test::Got> all;
  ASSERT_TRUE(test::read_all_messages(whole, all).ok);
  const auto full = test::read_all(path);
  for (std::size_t cut : {std::size_t{8}, std::size_t{100}, full.size() / 3, full.size() / 2, full.size() - 50,
                          full.size() - 1}) {
    SCOPED_TRACE("cut at " + std::to_string(cut));
    const auto cut_path = dir.file("cut.mcap"), out = dir.file("recovered.mcap");
    test::write_all(cut_path, {full.data(), cut});
    Reader cut_reader(cut_path);
    std::vector<test::Got> survived;
    const auto cut_status = test::read_all_messages(cut_reader, survived);

    auto result = recover(cut_path, out);
    EXPECT_EQ(result.messages, survived.size());
    EXPECT_EQ(result.source.ok, cut_status.ok);
    EXPECT_EQ(result.source.truncated, cut_status.truncated);
    EXPECT_EQ(result.source.message, cut_status.message);
    EXPECT_EQ(result.channels, cut_reader.channels().size());
    if (cut > full.size() / 3) {
      EXPECT_EQ(result.channels, 3u);  // the channels precede the chunks
    }
    if (cut <= full.size() / 2) {  // (a cut inside the summary leaves the data section whole)
      EXPECT_TRUE(cut_status.truncated);
    }
    if (cut > full.size() / 2) {
      EXPECT_GT(survived.size(), 90u);
    }

    Reader r(out);
    EXPECT_TRUE(r.has_summary()) << r.index_status().message;
    EXPECT_TRUE(r.index_status().ok) << r.index_status().message;
    ASSERT_TRUE(r.statistics().has_value());
    EXPECT_EQ(r.statistics()->message_count, survived.size());
    for (const auto& ci : r.chunk_indexes()) EXPECT_EQ(ci.compression, "lz4");
    std::vector<test::Got> got;
    auto status = test::read_all_messages(r, got);
    EXPECT_TRUE(status.ok) << status.message;
    ASSERT_EQ(got.size(), survived.size());
    for (std::size_t i = 0; i < got.size(); ++i) {
      EXPECT_EQ(got[i].data, survived[i].data);
      EXPECT_EQ(got[i].log_time_ns, survived[i].log_time_ns);
      EXPECT_EQ(got[i].publish_time_ns, survived[i].publish_time_ns);
      EXPECT_EQ(got[i].sequence, survived[i].sequence);
      EXPECT_EQ(r.channels().at(got[i].channel).metadata, whole.channels().at(all[i].channel).metadata);
    }
  }
}

// A bit flipped in a middle chunk of a closed file (the case: chunk 5 of 18): recover
// keeps every intact chunk, before and after it, and says what it dropped; info --verify
// (summarize(reader, true)) finds the bad chunk that the summary alone does not show.
TEST(mcap_recover, ABitFlipInAMiddleChunkLosesThatChunkOnly) {
  TempDir dir;
  const auto path = dir.file("f.mcap");
  WriterOptions o;
  o.compression = Compression::zstd;
  o.chunk_size_bytes = 700;
  test::write_pose_file(path, 400, o, 3);
  Reader whole(path);
  std::vector<test::Got> all;
  ASSERT_TRUE(test::read_all_messages(whole, all).ok);
  const auto& chunks = whole.chunk_indexes();
  ASSERT_GE(chunks.size(), 10u);
  const auto fifth = chunks.at(4);
  std::size_t in_fifth = 0;
  for (const auto& g : all) in_fifth += g.log_time_ns >= fifth.message_start_time_ns && g.log_time_ns <= fifth.message_end_time_ns;
  auto bytes = test::read_all(path);
  bytes[fifth.chunk_start_offset + fifth.chunk_length - fifth.compressed_size / 2] ^= 0x10;  // one bit
  const auto bad = dir.file("bad.mcap");
  test::write_all(bad, bytes);

  Reader bad_reader(bad);
  const auto quick = summarize(bad_reader);  // the summary's counts: it cannot know
  EXPECT_EQ(quick.messages, all.size());
  EXPECT_FALSE(quick.verified);
  const auto checked = summarize(bad_reader, true);
  EXPECT_TRUE(checked.verified);
  ASSERT_EQ(checked.bad_chunks.size(), 1u);
  EXPECT_EQ(checked.bad_chunks[0].offset, fifth.chunk_start_offset);
  EXPECT_EQ(checked.messages, all.size() - in_fifth);
  EXPECT_EQ(checked.summary_messages, all.size());
  EXPECT_EQ(checked.chunks, chunks.size());
  const auto text = format_summary(checked);
  EXPECT_NE(text.find("verify:      1 of " + std::to_string(chunks.size()) + " chunks corrupt"), std::string::npos) << text;
  EXPECT_NE(text.find("chunk at byte " + std::to_string(fifth.chunk_start_offset)), std::string::npos) << text;
  EXPECT_NE(text.find("readable (the summary says " + std::to_string(all.size()) + ")"), std::string::npos) << text;
  Reader good(path);
  const auto clean = format_summary(summarize(good, true));
  EXPECT_NE(clean.find("verify:      every chunk's CRC checks out (" + std::to_string(chunks.size()) + " chunks)"),
            std::string::npos)
      << clean;

  const auto out = dir.file("recovered.mcap");
  auto result = recover(bad, out);
  EXPECT_EQ(result.messages, all.size() - in_fifth);
  ASSERT_EQ(result.source.skipped.size(), 1u);
  EXPECT_EQ(result.source.skipped[0].offset, fifth.chunk_start_offset);
  Reader r(out);
  std::vector<test::Got> got;
  EXPECT_TRUE(test::read_all_messages(r, got).ok);
  ASSERT_EQ(got.size(), all.size() - in_fifth);
  EXPECT_EQ(got.back().sequence, all.back().sequence);  // the chunks after the bad one are there
}

TEST(mcap_recover, RefusesToOverwriteItsInputAndNonMcap) {
  TempDir dir;
  const auto path = dir.file("f.mcap");
  test::write_pose_file(path, 10);
  EXPECT_THROW(recover(path, path), Error);
  const auto text = dir.file("t.txt");
  test::write_all(text, std::vector<std::uint8_t>(100, 'x'));
  EXPECT_THROW(recover(text, dir.file("o.mcap")), Error);
}

}  // namespace
}  // namespace swarm::mcap
