#include "compression.hpp"

#include <lz4frame.h>
#include <zstd.h>

#include <fmt/format.h>

namespace swarm::mcap::detail {

std::string compress(Compression c, int level, std::span<const std::uint8_t> in, std::vector<std::uint8_t>& out) {
  out.clear();
  switch (c) {
    case Compression::none:
      out.assign(in.begin(), in.end());
      return "";
    case Compression::zstd: {
      out.resize(ZSTD_compressBound(in.size()));
      std::size_t n = ZSTD_compress(out.data(), out.size(), in.data(), in.size(), level);
      if (ZSTD_isError(n)) return fmt::format("zstd compression failed: {}", ZSTD_getErrorName(n));
      out.resize(n);
      return "";
    }
    case Compression::lz4: {
      LZ4F_preferences_t prefs{};
      prefs.frameInfo.contentSize = in.size();
      prefs.compressionLevel = level;
      out.resize(LZ4F_compressFrameBound(in.size(), &prefs));
      std::size_t n = LZ4F_compressFrame(out.data(), out.size(), in.data(), in.size(), &prefs);
      if (LZ4F_isError(n)) return fmt::format("lz4 compression failed: {}", LZ4F_getErrorName(n));
      out.resize(n);
      return "";
    }
  }
  return "unknown compression";
}

std::string decompress(std::string_view name, std::span<const std::uint8_t> in, std::uint64_t uncompressed_size,
                       std::vector<std::uint8_t>& out) {
  if (uncompressed_size > kMaxChunkBytes)
    return fmt::format("uncompressed_size {} exceeds the {} byte limit", uncompressed_size, kMaxChunkBytes);
  // What the compressed bytes can hold at most is checked before the output is allocated: a
  // small damaged file must not make the reader allocate and clear gigabytes (found by fuzzing).
  if (name.empty()) {
    if (in.size() != uncompressed_size)
      return fmt::format("uncompressed chunk holds {} bytes but uncompressed_size says {}", in.size(),
                         uncompressed_size);
    out.assign(in.begin(), in.end());
    return "";
  }
  if (name == "zstd") {
    // The frame says its size (our writer and the reference ones write it); a frame that
    // does not is held to 1024 bytes out per byte in.
    const auto declared = ZSTD_getFrameContentSize(in.data(), in.size());
    if (declared == ZSTD_CONTENTSIZE_ERROR) return "zstd decompression failed: the data does not start with a zstd frame";
    if (declared != ZSTD_CONTENTSIZE_UNKNOWN && declared != uncompressed_size)
      return fmt::format("the zstd frame holds {} bytes but uncompressed_size says {}", declared, uncompressed_size);
    if (declared == ZSTD_CONTENTSIZE_UNKNOWN && uncompressed_size > 1024 * in.size() + (1u << 20))
      return fmt::format("uncompressed_size {} is more than {} bytes of zstd data are taken to hold", uncompressed_size,
                         in.size());
  } else if (name == "lz4") {
    constexpr std::uint64_t kLz4MaxRatio = 255;  // LZ4's densest encoding: 255 bytes out per byte in
    if (uncompressed_size > kLz4MaxRatio * in.size() + 64)
      return fmt::format("uncompressed_size {} is more than {} bytes of lz4 data can hold", uncompressed_size, in.size());
  }
  out.resize(static_cast<std::size_t>(uncompressed_size));
  if (name == "zstd") {
    std::size_t n = ZSTD_decompress(out.data(), out.size(), in.data(), in.size());
    if (ZSTD_isError(n)) return fmt::format("zstd decompression failed: {}", ZSTD_getErrorName(n));
    if (n != uncompressed_size)
      return fmt::format("zstd data decompressed to {} bytes but uncompressed_size says {}", n, uncompressed_size);
    return "";
  }
  if (name == "lz4") {
    LZ4F_dctx* ctx = nullptr;
    if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION))) return "lz4: cannot create a context";
    std::size_t src_pos = 0, dst_pos = 0, hint = 1;
    std::string error;
    while (hint != 0) {
      std::size_t src_n = in.size() - src_pos, dst_n = out.size() - dst_pos;
      hint = LZ4F_decompress(ctx, out.data() + dst_pos, &dst_n, in.data() + src_pos, &src_n, nullptr);
      if (LZ4F_isError(hint)) {
        error = fmt::format("lz4 decompression failed: {}", LZ4F_getErrorName(hint));
        break;
      }
      src_pos += src_n;
      dst_pos += dst_n;
      if (hint != 0 && src_n == 0 && dst_n == 0) {
        error = fmt::format("lz4 frame is incomplete or larger than uncompressed_size {}", uncompressed_size);
        break;
      }
    }
    LZ4F_freeDecompressionContext(ctx);
    if (!error.empty()) return error;
    if (dst_pos != uncompressed_size)
      return fmt::format("lz4 data decompressed to {} bytes but uncompressed_size says {}", dst_pos,
                         uncompressed_size);
    return "";
  }
  return fmt::format("unsupported compression '{}' (this reader knows zstd, lz4 and none)", name);
}

}  // namespace swarm::mcap::detail
