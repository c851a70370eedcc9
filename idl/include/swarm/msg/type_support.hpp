// Type-erased description of one message type: what the DDS backends, the in-process
// transport, `swarm echo` and the recorder need to move a type without knowing it.
// One immutable instance per type (static storage); thread-safe to use from any thread.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace swarm::msg {

// The RTPS key hash: the key fields as big-endian XCDR1, zero-padded to 16 bytes
// (every key in this project fits in 16 bytes, so the MD5 form is never needed).
using KeyHash = std::array<std::uint8_t, 16>;

struct TypeSupport {
  std::string_view name;            // fully scoped IDL name, e.g. "swarm_idl::VehiclePose"
  bool keyed = false;               // has @key fields
  std::uint32_t key_bytes = 0;      // length of the big-endian key stream (<= 16)
  std::uint32_t max_cdr_bytes = 0;  // upper bound of an encoded sample, header included

  // Encode `*msg` (a T) into `out`; returns "" or why it cannot be encoded.
  std::string (*encode)(const void* msg, std::vector<std::uint8_t>& out) = nullptr;
  // Decode into `*msg` (a T); returns "" or what was wrong, naming the field.
  std::string (*decode)(std::span<const std::uint8_t> cdr, void* msg) = nullptr;
  // Key hash of an encoded sample (all zero for a type without keys).
  std::string (*key_hash)(std::span<const std::uint8_t> cdr, KeyHash& out) = nullptr;
  // Human-readable YAML text of `*msg`, as `swarm echo` prints it.
  std::string (*to_text)(const void* msg) = nullptr;
  // The type's IDL definition, flattened: every nested type and enum it uses, then itself.
  std::string (*idl)() = nullptr;

  void* (*create)() = nullptr;
  void (*destroy)(void*) = nullptr;
};

// The support of message type T (defined for the types in swarm/msg/messages.hpp).
template <class T>
const TypeSupport& type_support();

// Every top-level message type; and a look-up by scoped IDL name (nullptr if unknown).
std::span<const TypeSupport* const> all_types();
const TypeSupport* find_type(std::string_view name);

// The first 16 hex digits of the SHA-256 of idl/msg/*.idl as this build saw them: two
// participants with the same hash read each other's samples; one with another is refused.
std::string_view idl_hash();

}  // namespace swarm::msg
