// XCDR1 (plain CDR) encoding of the message structs, driven by their `fields()` lists.
// This is the one serialiser of the project: both DDS backends, the in-process transport
// and the recorder move these bytes. Layout: a 4-byte encapsulation header (CDR_LE or
// CDR_BE, options 0), then the fields in IDL order, each primitive aligned to its size
// (8 at most) relative to the end of the header. Enums are 4 bytes, booleans 1 byte,
// strings carry a length that counts the terminating NUL, sequences a 32-bit count.
// Not thread-safe per instance; instances are cheap.
#pragma once

#include <bit>
#include <cstring>
#include <string>

#include "swarm/msg/fields.hpp"

namespace swarm::msg::cdr {

static_assert(std::endian::native == std::endian::little, "the encoder assumes a little-endian host");

constexpr std::size_t kHeaderSize = 4;
constexpr std::uint8_t kCdrBe = 0x00;  // second header byte: 0 = big endian, 1 = little endian
constexpr std::uint8_t kCdrLe = 0x01;

namespace detail {
template <class T>
T bswap(T v) {
  if constexpr (sizeof(T) == 1) {
    return v;
  } else {
    using U = std::conditional_t<sizeof(T) == 2, std::uint16_t,
                                 std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>>;
    U u;
    std::memcpy(&u, &v, sizeof u);
    if constexpr (sizeof(T) == 2) u = __builtin_bswap16(u);
    if constexpr (sizeof(T) == 4) u = __builtin_bswap32(u);
    if constexpr (sizeof(T) == 8) u = __builtin_bswap64(u);
    std::memcpy(&v, &u, sizeof u);
    return v;
  }
}
// The wire representation of a scalar field: enums as uint32, bool as uint8.
template <class T>
using Wire = std::conditional_t<std::is_enum_v<T>, std::uint32_t,
                                std::conditional_t<std::is_same_v<T, bool>, std::uint8_t, T>>;
}  // namespace detail

// Appends the encoding of one message to `out` (cleared first). Fails, with a message
// naming the field, only when a string or sequence is longer than its IDL bound.
class Writer {
 public:
  explicit Writer(std::vector<std::uint8_t>& out, bool big_endian = false)
      : out_(out), swap_(big_endian) {
    out_.clear();
    out_.push_back(0);
    out_.push_back(big_endian ? kCdrBe : kCdrLe);
    out_.push_back(0);
    out_.push_back(0);
  }

  template <class T>
  void key(std::string_view name, const T& v) { field(name, v); }
  template <class T>
  void field(std::string_view name, const T& v) {
    if (!error_.empty()) return;
    name_ = name;
    put(v);
  }
  template <class T>
  void field(std::string_view name, const T& v, Bound bound) {
    if (!error_.empty()) return;
    name_ = name;
    if (v.size() > bound.max) {
      error_ = "field '" + std::string(name) + "': length " + std::to_string(v.size()) +
               " exceeds the IDL bound " + std::to_string(bound.max);
      return;
    }
    if constexpr (std::is_same_v<T, std::string>) {
      scalar<std::uint32_t>(static_cast<std::uint32_t>(v.size() + 1));
      out_.insert(out_.end(), v.begin(), v.end());
      out_.push_back(0);
    } else {
      scalar<std::uint32_t>(static_cast<std::uint32_t>(v.size()));
      range(v.data(), v.size());
    }
  }
  const std::string& error() const { return error_; }

 private:
  template <class T>
  void put(const T& v) {
    if constexpr (is_std_array<T>::value) {
      range(v.data(), v.size());
    } else if constexpr (Struct<T>) {
      T::fields(v, *this);
    } else {
      scalar(v);
    }
  }
  template <class T>
  void range(const T* p, std::size_t n) {
    if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
      if (n == 0) return;
      align(sizeof(T));
      if (!swap_) {
        auto at = out_.size();
        out_.resize(at + n * sizeof(T));
        std::memcpy(out_.data() + at, p, n * sizeof(T));
        return;
      }
    }
    for (std::size_t i = 0; i < n; ++i) put(p[i]);
  }
  template <class T>
  void scalar(const T& v) {
    auto w = static_cast<detail::Wire<T>>(v);
    align(sizeof w);
    if (swap_) w = detail::bswap(w);
    auto at = out_.size();
    out_.resize(at + sizeof w);
    std::memcpy(out_.data() + at, &w, sizeof w);
  }
  void align(std::size_t a) {
    auto pos = out_.size() - kHeaderSize;
    out_.resize(out_.size() + ((a - pos % a) % a), 0);
  }

  std::vector<std::uint8_t>& out_;
  bool swap_;
  std::string_view name_;
  std::string error_;
};

// Decodes one message. Every length, bound, enum value and boolean is checked; the first
// problem stops decoding and error() names the field and what was wrong.
class Reader {
 public:
  explicit Reader(std::span<const std::uint8_t> in) : in_(in) {
    if (in_.size() < kHeaderSize) {
      error_ = "sample of " + std::to_string(in_.size()) + " bytes is shorter than the CDR header";
      return;
    }
    if (in_[0] != 0 || (in_[1] != kCdrBe && in_[1] != kCdrLe)) {
      error_ = "unsupported CDR encapsulation 0x" + hex(in_[0]) + hex(in_[1]) +
               " (only plain CDR, XCDR1, is spoken)";
      return;
    }
    swap_ = in_[1] == kCdrBe;
    pos_ = kHeaderSize;
  }

  template <class T>
  void key(std::string_view name, T& v) {
    field(name, v);
    ++keys_read_;
  }
  template <class T>
  void field(std::string_view name, T& v) {
    if (stopped()) return;
    name_ = name;
    get(v);
  }
  template <class T>
  void field(std::string_view name, T& v, Bound bound) {
    if (stopped()) return;
    name_ = name;
    std::uint32_t n = 0;
    scalar(n);
    if (!error_.empty()) return;
    if constexpr (std::is_same_v<T, std::string>) {
      if (n == 0) return fail("string length 0 (it must count the terminating NUL)");
      if (n - 1 > bound.max)
        return fail("string of length " + std::to_string(n - 1) + " exceeds the IDL bound " +
                    std::to_string(bound.max));
      if (remaining() < n) return truncated();
      if (in_[pos_ + n - 1] != 0) return fail("string is not NUL-terminated");
      v.assign(reinterpret_cast<const char*>(in_.data() + pos_), n - 1);
      pos_ += n;
    } else {
      if (n > bound.max)
        return fail("sequence of " + std::to_string(n) + " elements exceeds the IDL bound " +
                    std::to_string(bound.max));
      // A sequence cannot hold more elements than there are bytes left (each is >= 1 byte):
      // this stops a hostile count from allocating gigabytes.
      if (n > remaining()) return truncated();
      v.resize(n);
      range(v.data(), n);
    }
  }

  // Stop after the key fields (for key extraction); `keys` is the number of key fields.
  void stop_after_keys(int keys) { stop_after_keys_ = keys; }
  const std::string& error() const { return error_; }
  std::size_t position() const { return pos_; }
  bool big_endian() const { return swap_; }

 private:
  bool stopped() const {
    return !error_.empty() || (stop_after_keys_ >= 0 && keys_read_ >= stop_after_keys_);
  }
  template <class T>
  void get(T& v) {
    if constexpr (is_std_array<T>::value) {
      range(v.data(), v.size());
    } else if constexpr (Struct<T>) {
      T::fields(v, *this);
    } else {
      scalar(v);
    }
  }
  template <class T>
  void range(T* p, std::size_t n) {
    if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
      if (n == 0) return;
      if (!align(sizeof(T))) return;
      if (remaining() < n * sizeof(T)) return truncated();
      std::memcpy(p, in_.data() + pos_, n * sizeof(T));
      pos_ += n * sizeof(T);
      if (swap_)
        for (std::size_t i = 0; i < n; ++i) p[i] = detail::bswap(p[i]);
      return;
    }
    for (std::size_t i = 0; i < n && error_.empty(); ++i) get(p[i]);
  }
  template <class T>
  void scalar(T& v) {
    detail::Wire<T> w{};
    if (!align(sizeof w)) return;
    if (remaining() < sizeof w) return truncated();
    std::memcpy(&w, in_.data() + pos_, sizeof w);
    pos_ += sizeof w;
    if (swap_) w = detail::bswap(w);
    if constexpr (std::is_same_v<T, bool>) {
      if (w > 1) return fail("boolean holds " + std::to_string(w));
      v = w != 0;
    } else if constexpr (std::is_enum_v<T>) {
      if (w >= labels(T{}).size()) return fail("enum value " + std::to_string(w) + " out of range");
      v = static_cast<T>(w);
    } else {
      v = w;
    }
  }
  bool align(std::size_t a) {
    auto rel = pos_ - kHeaderSize;
    auto pad = (a - rel % a) % a;
    if (remaining() < pad) {
      truncated();
      return false;
    }
    pos_ += pad;
    return true;
  }
  std::size_t remaining() const { return in_.size() - pos_; }
  void truncated() { fail("sample truncated at byte " + std::to_string(pos_) + " of " + std::to_string(in_.size())); }
  void fail(const std::string& what) {
    if (error_.empty()) error_ = "field '" + std::string(name_) + "': " + what;
  }
  static std::string hex(std::uint8_t b) {
    const char* d = "0123456789abcdef";
    return {d[b >> 4], d[b & 15]};
  }

  std::span<const std::uint8_t> in_;
  std::size_t pos_ = 0;
  bool swap_ = false;
  int keys_read_ = 0;
  int stop_after_keys_ = -1;
  std::string_view name_ = "<header>";
  std::string error_;
};

template <Struct T>
std::string encode(const T& msg, std::vector<std::uint8_t>& out) {
  Writer w(out);
  T::fields(msg, w);
  return w.error();
}

template <Struct T>
std::string decode(std::span<const std::uint8_t> in, T& msg) {
  Reader r(in);
  if (!r.error().empty()) return r.error();
  T::fields(msg, r);
  return r.error();
}

}  // namespace swarm::msg::cdr
