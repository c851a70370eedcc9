#include "swarm/mcap/records.hpp"

#include <fmt/format.h>

#include "swarm/core/error.hpp"

namespace swarm::mcap {

std::string opcode_name(std::uint8_t opcode) {
  static constexpr const char* names[] = {"",           "Header",          "Footer",     "Schema",
                                          "Channel",    "Message",         "Chunk",      "MessageIndex",
                                          "ChunkIndex", "Attachment",      "AttachmentIndex",
                                          "Statistics", "Metadata",        "MetadataIndex",
                                          "SummaryOffset", "DataEnd"};
  if (opcode >= 1 && opcode <= 0x0F) return names[opcode];
  return fmt::format("opcode 0x{:02x}", opcode);
}

std::string_view chunk_name(Compression c) {
  switch (c) {
    case Compression::none: return "";
    case Compression::lz4: return "lz4";
    case Compression::zstd: return "zstd";
  }
  return "";
}

std::string_view to_string(Compression c) { return c == Compression::none ? "none" : chunk_name(c); }

Compression parse_compression(std::string_view s) {
  if (s == "none" || s.empty()) return Compression::none;
  if (s == "lz4") return Compression::lz4;
  if (s == "zstd") return Compression::zstd;
  throw Error(fmt::format("unknown compression '{}' (zstd, lz4 or none)", s));
}

}  // namespace swarm::mcap
