#include "swarm/mcap/recover.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <map>

#include "swarm/core/error.hpp"

namespace swarm::mcap {

RecoverResult recover(const std::string& in, const std::string& out, std::optional<Compression> compression) {
  std::error_code ec;
  if (std::filesystem::equivalent(in, out, ec))
    throw Error(fmt::format("recover: the output {} is the input; name another file", out));
  Reader reader(in);
  WriterOptions wo;
  wo.library = "swarm (recovered from " + std::filesystem::path(in).filename().string() + ")";
  if (compression) {
    wo.compression = *compression;
  } else if (!reader.chunk_indexes().empty()) {
    wo.compression = parse_compression(reader.chunk_indexes().front().compression);
  }
  wo.profile = reader.header().profile;
  Writer writer(out, wo);
  // Ids in the output are the writer's own; these map the input's to them.
  std::map<std::uint16_t, std::uint16_t> schema_ids, channel_ids;
  auto channel_id = [&](const Channel& c, const Schema* schema) {
    auto it = channel_ids.find(c.id);
    if (it != channel_ids.end()) return it->second;
    std::uint16_t schema_id = 0;
    if (schema) {
      auto s = schema_ids.find(schema->id);
      if (s == schema_ids.end())
        s = schema_ids.emplace(schema->id, writer.add_schema(schema->name, schema->encoding, schema->data)).first;
      schema_id = s->second;
    }
    auto id = writer.add_channel(schema_id, c.topic, c.message_encoding, c.metadata);
    channel_ids.emplace(c.id, id);
    return id;
  };
  // Channels known before any chunk is read keep their place even without messages.
  for (const auto& [id, c] : reader.channels()) {
    auto s = reader.schemas().find(c.schema_id);
    channel_id(c, s == reader.schemas().end() ? nullptr : &s->second);
  }
  RecoverResult result;
  result.source = reader.read_messages(ReadOrder::file, [&](const MessageView& v) {
    Message m = v.message;
    m.channel_id = channel_id(v.channel, v.schema);
    writer.write(m);
    ++result.messages;
    return true;
  });
  result.channels = channel_ids.size();
  writer.close();
  return result;
}

}  // namespace swarm::mcap
