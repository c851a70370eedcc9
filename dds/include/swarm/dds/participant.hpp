// A DDS participant and its typed writers and readers, over Fast DDS, Cyclone DDS or the
// in-process transport, chosen at start-up. Vendor types never appear here.
//
// Threads: a reader's data callback runs on the vendor's receive thread; keep it short.
// Writers and readers may be used from any thread. Writers and readers keep their
// participant alive (shared ownership), so destruction order does not matter.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "swarm/core/limits.hpp"
#include "swarm/dds/event.hpp"
#include "swarm/dds/network_profile.hpp"
#include "swarm/dds/qos.hpp"
#include "swarm/dds/security.hpp"
#include "swarm/dds/topics.hpp"
#include "swarm/msg/type_support.hpp"

namespace swarm::dds {

enum class Backend { fastdds, cyclonedds, inproc };

// "fast" | "cyclone" | "inproc"; parse throws swarm::Error on anything else.
std::string_view to_string(Backend b);
Backend parse_backend(std::string_view s);
// Backends compiled into this build (the in-process one is always there).
std::vector<Backend> available_backends();

constexpr int kMaxDomainId = 230;  // RTPS port mapping with 128 participants per host
static_assert(kMaxDomainId == limits::kDomainId.hi, "one range for the domain id (swarm/core/limits.hpp)");

struct ParticipantOptions {
  Backend backend = Backend::cyclonedds;
  int domain_id = 0;
  NetworkProfile network = loopback_profile();
  std::string name = "swarm";
  SecurityFiles security;  // off unless a participant folder is named (--security)
  // Fast DDS, a "discovery: server" profile: this participant is the SERVER (on the
  // profile's discovery_server address), not one of its clients.
  bool discovery_server = false;
  // The IDL hash this participant announces (empty: this build's, msg::idl_hash()). Only a
  // tool that stands for another build (the tests' mismatched participant) sets it.
  std::string idl_hash;
};

// The first 12 bytes of every GUID of a participant's entities: who published a sample.
using GuidPrefix = std::array<std::uint8_t, 12>;

// Another participant of the domain, as its USER_DATA announced it. Every participant of
// this layer announces "swarm/1 version=V idl=H name=N host=HOST"; one that does not (a
// vendor tool) has swarm = false and is read as before. One whose IDL hash differs from ours
// is refused: logged once (name, host, both hashes), its samples dropped before decoding.
struct Peer {
  GuidPrefix prefix{};
  bool swarm = false;
  std::string version, idl_hash, name, host;
  bool compatible = true;  // its IDL hash is ours (or it is not a swarm participant)
};

struct EndpointOptions {
  std::optional<Qos> qos;  // default: the topic table's QoS for this topic
  // "" is the default partition; teams use "red" / "blue". Readers may give a pattern
  // ("*": every team). Per-instance topics (TopicInfo::instance_partition) given "": a writer
  // writes each instance in that instance's partition, a reader reads every instance (or,
  // with `instance`, only that one's partition: the others never reach it).
  std::string partition;
  // Readers of keyed topics: deliver only this instance (key hash, see instance_of()).
  // Other samples are dropped before they are decoded; on a per-instance topic DDS does not
  // even send them.
  std::optional<msg::KeyHash> instance;
};

// The key hash of a sample (the instance it belongs to): e.g. instance_of(VehiclePose{3}).
template <class T>
msg::KeyHash instance_of(const T& sample) {
  std::vector<std::uint8_t> cdr;
  msg::KeyHash k{};
  if (msg::type_support<T>().encode(&sample, cdr).empty()) msg::type_support<T>().key_hash(cdr, k);
  return k;
}

struct SampleInfo {
  std::int64_t source_timestamp_ns = 0;
  GuidPrefix publisher{};  // the writing participant (zero on the in-process transport)
};

struct EndpointStats {
  std::uint64_t samples = 0;     // written, or delivered to the application
  std::uint64_t malformed = 0;   // dropped because they did not decode
  std::uint64_t lost = 0;        // the vendor says these never arrived
  std::uint64_t rejected = 0;    // the vendor dropped these (resource limits)
  // Deadlines missed (offered by a writer, requested by a reader), every one counted, per
  // instance as the vendor reports them; the log shows only the 1st, 10th, 100th, ...
  std::uint64_t deadline_missed = 0;
  std::uint64_t refused = 0;     // dropped: from a participant whose IDL differs (Peer)
};

namespace detail {
class ParticipantCore;
class EndpointCore;
class WriterCore;
class ReaderCore;
}  // namespace detail

// What writers and readers share: the topic, the type, matching and counters.
class Endpoint {
 public:
  // Readers (for a writer) or writers (for a reader) matched now.
  int matched() const;
  // Waits until at least `n` are matched; false on timeout.
  bool wait_matched(int n, std::chrono::milliseconds timeout) const;
  EndpointStats stats() const;
  const std::string& topic() const;
  const msg::TypeSupport& type() const;
  explicit operator bool() const { return core_ != nullptr; }

 protected:
  Endpoint() = default;
  explicit Endpoint(std::shared_ptr<detail::EndpointCore> c) : core_(std::move(c)) {}
  std::shared_ptr<detail::EndpointCore> core_;
};

// Writes encoded samples of one type on one topic. Untyped: the recorder/player use it.
class RawWriter : public Endpoint {
 public:
  RawWriter() = default;
  // False (with a logged reason) when the sample cannot be sent.
  bool write_cdr(std::span<const std::uint8_t> cdr);
  // A burst: every sample written in order and sent before it returns, packed into as few
  // datagrams as the vendor can (Cyclone DDS: one per about 14 KB to each reader; Fast DDS
  // 2.9: one per sample). Returns how many were sent (a sample that was not is logged).
  std::size_t write_all_cdr(std::span<const std::span<const std::uint8_t>> samples);
  // Per-instance topics: creates the sample's instance writer now (DDS register_instance),
  // so that its readers have matched when the first sample goes out; else does nothing.
  // matched() of such a writer is the fewest readers any registered instance has.
  bool register_instance_cdr(std::span<const std::uint8_t> cdr);
  // Reliable topics: waits until every matched reader acknowledged every sample (call it
  // before destroying a writer whose last samples must arrive); false on timeout.
  bool wait_acknowledged(std::chrono::milliseconds timeout);

 protected:
  friend class Participant;
  explicit RawWriter(std::shared_ptr<detail::WriterCore> c);
  bool write_message(const void* msg);
  // A burst of `count` messages, `stride` bytes apart from `first` (see write_all_cdr()).
  std::size_t write_messages(const void* first, std::size_t count, std::size_t stride);
  bool register_message(const void* msg);
  detail::WriterCore* writer_ = nullptr;
};

template <class T>
class Writer : public RawWriter {
 public:
  Writer() = default;
  bool write(const T& msg) { return write_message(&msg); }
  // A burst (see write_all_cdr()): all of `msgs`, sent together before it returns.
  std::size_t write_all(std::span<const T> msgs) { return write_messages(msgs.data(), msgs.size(), sizeof(T)); }
  // See register_instance_cdr(): only the key fields of `key` matter.
  bool register_instance(const T& key) { return register_message(&key); }

 private:
  friend class Participant;
  explicit Writer(RawWriter w) : RawWriter(std::move(w)) {}
};

// Reads encoded samples. Either take()/wait(), or a callback set at creation.
class RawReader : public Endpoint {
 public:
  RawReader() = default;
  // Gets each sample's bytes; returns "" or, for a sample it could not decode, why (the
  // reader then logs it and counts it as malformed).
  using BytesCallback =
      std::function<std::string(std::span<const std::uint8_t>, const SampleInfo&)>;
  // Next valid sample's bytes, if any.
  bool take_cdr(std::vector<std::uint8_t>& cdr, SampleInfo* info = nullptr);
  // True as soon as a sample is ready to take; false after `timeout` without one.
  bool wait(std::chrono::milliseconds timeout);

 protected:
  friend class Participant;
  explicit RawReader(std::shared_ptr<detail::ReaderCore> c);
  bool take_message(void* msg, SampleInfo* info);
  detail::ReaderCore* reader_ = nullptr;
};

template <class T>
class Reader : public RawReader {
 public:
  using Callback = std::function<void(const T&, const SampleInfo&)>;
  Reader() = default;
  // Next valid sample (malformed ones are dropped, logged and counted).
  std::optional<T> take(SampleInfo* info = nullptr) {
    T msg;
    if (take_message(&msg, info)) return msg;
    return std::nullopt;
  }
  // Waits up to `timeout` for a sample and takes it.
  std::optional<T> take_wait(std::chrono::milliseconds timeout, SampleInfo* info = nullptr) {
    if (!wait(timeout)) return std::nullopt;
    return take(info);
  }

 private:
  friend class Participant;
  explicit Reader(RawReader r) : RawReader(std::move(r)) {}
};

class Participant {
 public:
  // Creates the participant with its network profile applied; throws swarm::Error when the
  // backend is not built, the domain id is out of range or the profile cannot be applied.
  static Participant create(const ParticipantOptions& options);

  // Typed endpoints. `topic` is looked up in the topic table; a topic that is not there
  // needs EndpointOptions::qos. Throws swarm::Error when the table's type differs from T.
  template <class T>
  Writer<T> writer(std::string_view topic, const EndpointOptions& o = {}) {
    return Writer<T>(raw_writer(topic, msg::type_support<T>(), o));
  }
  template <class T>
  Reader<T> reader(std::string_view topic, const EndpointOptions& o = {},
                   typename Reader<T>::Callback on_data = {}) {
    RawReader::BytesCallback cb;
    if (on_data) {
      cb = [f = std::move(on_data)](std::span<const std::uint8_t> cdr, const SampleInfo& info) {
        T msg;
        std::string error = msg::type_support<T>().decode(cdr, &msg);
        if (error.empty()) f(msg, info);
        return error;
      };
    }
    return Reader<T>(raw_reader(topic, msg::type_support<T>(), o, std::move(cb)));
  }

  RawWriter raw_writer(std::string_view topic, const msg::TypeSupport& type,
                       const EndpointOptions& o = {});
  RawReader raw_reader(std::string_view topic, const msg::TypeSupport& type,
                       const EndpointOptions& o = {}, RawReader::BytesCallback on_data = {});

  // Called for every event of every endpoint of this participant (after it is logged).
  void on_event(std::function<void(const Event&)> handler);

  // The other participants discovered so far (alive now), with what they announced.
  std::vector<Peer> peers() const;
  // What this participant announces in its USER_DATA.
  const std::string& announcement() const;

  Backend backend() const;
  int domain_id() const;
  const NetworkProfile& network() const;
  // One line for logs: backend, domain, profile, vendor details (locators, config).
  std::string describe() const;

  Participant() = default;

 private:
  explicit Participant(std::shared_ptr<detail::ParticipantCore> c) : core_(std::move(c)) {}
  std::shared_ptr<detail::ParticipantCore> core_;
};

}  // namespace swarm::dds
