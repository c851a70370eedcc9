// Private: chunk compression. lz4 is the LZ4 frame format, zstd a Zstandard frame, as the
// MCAP specification's well-known compressions require.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "swarm/mcap/records.hpp"

namespace swarm::mcap::detail {

// Appends the compressed form of `in` to `out` (cleared first); "" or why it failed.
std::string compress(Compression c, int level, std::span<const std::uint8_t> in, std::vector<std::uint8_t>& out);
// Decompresses exactly `uncompressed_size` bytes; "" or why not (unknown name, corrupt data,
// size mismatch). `name` is the Chunk record's compression field.
std::string decompress(std::string_view name, std::span<const std::uint8_t> in, std::uint64_t uncompressed_size,
                       std::vector<std::uint8_t>& out);

// The largest uncompressed chunk a reader accepts (a corrupt size field must not allocate
// gigabytes).
inline constexpr std::uint64_t kMaxChunkBytes = 1ull << 31;

}  // namespace swarm::mcap::detail
