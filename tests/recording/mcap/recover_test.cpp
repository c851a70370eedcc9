// recover(): a cut-off file becomes a valid, closed file with the surviving messages.
#include "swarm/mcap/recover.hpp"

#include <gtest/gtest.h>

#include "mcap_test_files.hpp"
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
