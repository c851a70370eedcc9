// The vendor-neutral layer above the backend seam: typing, decoding, waiting, counting and
// logging, written once for every backend.
#include "swarm/dds/participant.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <condition_variable>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <shared_mutex>
#include <sstream>

#include "backend.hpp"
#include "swarm/core/error.hpp"
#include "swarm/core/host.hpp"

namespace swarm::dds {

std::string_view to_string(Backend b) {
  switch (b) {
    case Backend::fastdds: return "fast";
    case Backend::cyclonedds: return "cyclone";
    case Backend::inproc: return "inproc";
  }
  return "?";
}

Backend parse_backend(std::string_view s) {
  for (auto b : {Backend::fastdds, Backend::cyclonedds, Backend::inproc})
    if (s == to_string(b)) return b;
  throw Error(fmt::format("unknown backend '{}' (choose fast, cyclone or inproc)", s));
}

std::vector<Backend> available_backends() {
  std::vector<Backend> v;
#ifdef SWARM_HAVE_FASTDDS
  v.push_back(Backend::fastdds);
#endif
#ifdef SWARM_HAVE_CYCLONEDDS
  v.push_back(Backend::cyclonedds);
#endif
  v.push_back(Backend::inproc);
  return v;
}

namespace detail {

namespace {
// Log the 1st, 10th, 100th, ... occurrence: a flood stays visible without drowning the log.
bool worth_logging(int total) {
  if (total <= 1) return true;
  while (total % 10 == 0) total /= 10;
  return total == 1;
}
}  // namespace

// "swarm/1 version=V idl=H name=N host=HOST" (Peer): what every participant announces.
std::string announcement_of(const ParticipantOptions& o) {
  return fmt::format("swarm/1 version={} idl={} name={} host={}", SWARM_VERSION,
                     o.idl_hash.empty() ? msg::idl_hash() : std::string_view(o.idl_hash), o.name, host_name());
}

// Discovery data is not authenticated (DDS Security protects everything but the participant
// announcements): a value from it is logged only as printable ASCII, at most 64 characters.
std::string printable(std::string_view v) {
  std::string out;
  for (char c : v.substr(0, 64)) out += (c >= 0x21 && c <= 0x7e) ? c : '?';
  return out;
}

bool is_hash(std::string_view h) {
  return h.size() == 16 &&
         std::all_of(h.begin(), h.end(), [](char c) { return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'); });
}

Peer parse_announcement(const backend::PeerEvent& e) {
  Peer p;
  p.prefix = e.prefix;
  std::istringstream in(e.user_data);
  std::string word;
  if (!(in >> word) || word != "swarm/1") return p;  // not one of ours: read as before
  p.swarm = true;
  while (in >> word) {
    auto eq = word.find('=');
    if (eq == std::string::npos) continue;
    auto key = word.substr(0, eq), value = printable(word.substr(eq + 1));
    if (key == "version") p.version = value;
    if (key == "idl") p.idl_hash = value;
    if (key == "name") p.name = value;
    if (key == "host") p.host = value;
  }
  p.compatible = p.idl_hash == msg::idl_hash();
  return p;
}

// What one more announcement from a participant already known changes. A participant's
// announcement never changes (USER_DATA is set once, at creation), so a different one is
// forged or damaged discovery data: one that is not well formed (not "swarm/1", or an IDL
// hash that is not 16 hex digits) is ignored, and a participant that has announced this
// build's hash once stays readable whatever is announced in its name afterwards. One that
// was refused becomes readable when it announces this build's hash (the first was forged).
// Returns false when `next` is ignored.
bool take_announcement(const Peer& known, Peer& next) {
  if (!next.swarm || !is_hash(next.idl_hash)) return false;
  if (known.compatible && known.swarm && !next.compatible) return false;
  return true;
}

std::string prefix_text(const GuidPrefix& g) {
  std::string s;
  for (auto b : g) s += fmt::format("{:02x}", b);
  return s;
}

class ParticipantCore final : public backend::PeerListener {
 public:
  ParticipantOptions options;
  std::string announcement;
  std::unique_ptr<backend::Participant> impl;
  // The vendor's participant goes first: its discovery callbacks use the members below.
  ~ParticipantCore() { impl.reset(); }

  // Vendor thread (discovery): before any of the peer's endpoints match ours.
  void on_peer(const backend::PeerEvent& e) override {
    std::unique_lock lock(peers_m_);
    if (e.gone) {
      peers_.erase(e.prefix);
      count_incompatible();
      return;
    }
    auto p = parse_announcement(e);
    auto known = peers_.find(e.prefix);
    const bool fresh = known == peers_.end();
    if (fresh && p.swarm && !is_hash(p.idl_hash)) {  // unreadable: read as any DDS peer, until a readable one
      p.swarm = false;
      p.compatible = true;
    }
    if (!fresh && !take_announcement(known->second, p)) {
      const bool say = ignored_.insert(e.prefix).second;
      const std::string name = known->second.name;  // (copied: the map may change once unlocked)
      lock.unlock();
      if (say)
        spdlog::warn(
            "participant {} (GUID prefix {}): an announcement unlike its first ('{}'), ignored: forged or "
            "damaged discovery data (said once per participant)",
            name, prefix_text(e.prefix), printable(e.user_data));
      return;
    }
    const bool now_readable = !fresh && !known->second.compatible && p.compatible;
    peers_.insert_or_assign(e.prefix, p);
    count_incompatible();
    const bool warn = !p.compatible && warned_.insert(e.prefix).second;  // (once, even if it changes its QoS)
    lock.unlock();
    if (now_readable)
      spdlog::warn(
          "participant {} on host {} (GUID prefix {}) now announces this build's IDL hash: its samples are "
          "read (the other announcement was forged or damaged)",
          p.name, p.host, prefix_text(p.prefix));
    if (warn)
      spdlog::error(
          "participant {} on host {} (swarm {}, GUID prefix {}) has IDL hash {}, this one {}: {} (a fleet "
          "must run one build of the message types)",
          p.name, p.host, p.version, prefix_text(p.prefix), p.idl_hash, msg::idl_hash(),
          options.security.enabled() ? "its samples are read all the same: with DDS Security an "
                                       "announcement is not authenticated, and refusing on it would let "
                                       "anyone on the network silence a participant"
                                     : "its samples are not read");
    else if (fresh && p.swarm)
      spdlog::debug("participant {} on host {}: swarm {}, IDL {}", p.name, p.host, p.version, p.idl_hash);
    else if (fresh && !p.swarm)
      spdlog::debug("participant {} is not a swarm participant (no announcement): read as any DDS peer",
                    prefix_text(p.prefix));
  }

  // Every sample asks: without a peer of another build (the usual case) no lock is taken.
  // With DDS Security nothing is refused on an announcement (on_peer's log says why): the
  // vendor has authenticated every participant whose samples arrive, the announcement is
  // the one thing it has not (DDS Security 1.1 leaves participant discovery unprotected).
  bool refused(const GuidPrefix& g) const {
    if (incompatible_.load(std::memory_order_acquire) == 0 || options.security.enabled()) return false;
    std::shared_lock lock(peers_m_);
    auto it = peers_.find(g);
    return it != peers_.end() && !it->second.compatible;
  }

  std::vector<Peer> peers() const {
    std::shared_lock lock(peers_m_);
    std::vector<Peer> out;
    for (const auto& [g, p] : peers_) out.push_back(p);
    return out;
  }

  void set_handler(std::function<void(const Event&)> h) {
    std::lock_guard lock(m_);
    handler_ = std::move(h);
  }

  void report(const Event& e) {
    switch (e.kind) {
      case EventKind::publication_matched:
      case EventKind::subscription_matched:
      case EventKind::liveliness_changed:
        spdlog::debug("{}: {} (total {}, change {:+})", e.topic, to_string(e.kind), e.total, e.change);
        break;
      case EventKind::offered_incompatible_qos:
        spdlog::error("INCOMPATIBLE QoS on topic {}: a reader requests {} that this writer does not "
                      "offer; they will not talk (total {})",
                      e.topic, e.policy, e.total);
        break;
      case EventKind::requested_incompatible_qos:
        spdlog::error("INCOMPATIBLE QoS on topic {}: a writer offers less {} than this reader "
                      "requests; they will not talk (total {})",
                      e.topic, e.policy, e.total);
        break;
      case EventKind::offered_deadline_missed:
      case EventKind::requested_deadline_missed:
      case EventKind::liveliness_lost:
      case EventKind::sample_lost:
      case EventKind::sample_rejected:
        if (worth_logging(e.total)) spdlog::warn("{}: {} (total {})", e.topic, to_string(e.kind), e.total);
        break;
      case EventKind::malformed_sample:
        if (worth_logging(e.total))
          spdlog::error("{}: malformed sample dropped: {} (total {})", e.topic, e.detail, e.total);
        break;
    }
    std::function<void(const Event&)> h;
    {
      std::lock_guard lock(m_);
      h = handler_;
    }
    if (h) h(e);
  }

 private:
  std::mutex m_;
  std::function<void(const Event&)> handler_;
  // (under peers_m_, held for writing)
  void count_incompatible() {
    int n = 0;
    for (const auto& [g, p] : peers_) n += !p.compatible;
    incompatible_.store(n, std::memory_order_release);
  }

  mutable std::shared_mutex peers_m_;
  std::map<GuidPrefix, Peer> peers_;
  std::atomic<int> incompatible_{0};  // peers_ with another IDL
  std::set<GuidPrefix> warned_;  // (under peers_m_'s writers: on_peer is the only one)
  std::set<GuidPrefix> ignored_;  // participants whose announcement changed (said once each)
};

// What writers and readers share: identity, matching, counters, event routing.
class EndpointCore : public backend::Listener {
 public:
  EndpointCore(std::shared_ptr<ParticipantCore> p, std::string topic, const msg::TypeSupport& t)
      : participant_(std::move(p)), topic_(std::move(topic)), type_(&t) {}
  virtual ~EndpointCore() = default;

  void on_event(const Event& e) override {
    // Cyclone reports a partition mismatch as incompatible QoS; DDS does not call it that,
    // and red and blue endpoints differ in partition by design.
    if ((e.kind == EventKind::offered_incompatible_qos || e.kind == EventKind::requested_incompatible_qos) &&
        e.policy == "PARTITION")
      return;
    switch (e.kind) {
      case EventKind::publication_matched:
      case EventKind::subscription_matched: {
        std::lock_guard lock(match_m_);
        ++match_events_;
        match_cv_.notify_all();
        break;
      }
      case EventKind::sample_lost: lost_ += static_cast<std::uint64_t>(std::max(e.change, 0)); break;
      case EventKind::sample_rejected: rejected_ += static_cast<std::uint64_t>(std::max(e.change, 0)); break;
      case EventKind::offered_deadline_missed:
      case EventKind::requested_deadline_missed:
        deadline_missed_ += static_cast<std::uint64_t>(std::max(e.change, 0));
        break;
      default: break;
    }
    participant_->report(e);
  }

  virtual int matched() const = 0;

  // Never calls into the vendor while holding a lock of ours: vendor threads hold their own
  // locks when they call our listeners, and the opposite order would deadlock.
  bool wait_matched(int n, std::chrono::milliseconds timeout) {
    auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      std::uint64_t seen;
      {
        std::lock_guard lock(match_m_);
        seen = match_events_;
      }
      if (matched() >= n) return true;
      auto now = std::chrono::steady_clock::now();
      if (now >= deadline) return false;
      // The vendor's count is the truth; a match event only wakes us early.
      std::unique_lock lock(match_m_);
      match_cv_.wait_until(lock, std::min(deadline, now + std::chrono::milliseconds(20)),
                           [&] { return match_events_ != seen; });
    }
  }

  EndpointStats stats() const {
    return {samples_.load(), malformed_.load(), lost_.load(), rejected_.load(), deadline_missed_.load(), refused_.load()};
  }
  const std::string& topic() const { return topic_; }
  const msg::TypeSupport& type() const { return *type_; }

 protected:
  void report_malformed(const std::string& why) {
    auto total = ++malformed_;
    participant_->report(Event{EventKind::malformed_sample, topic_, static_cast<int>(total), 1, {}, why});
  }

  std::shared_ptr<ParticipantCore> participant_;
  std::string topic_;
  const msg::TypeSupport* type_;
  std::atomic<std::uint64_t> samples_{0}, malformed_{0}, lost_{0}, rejected_{0}, deadline_missed_{0}, refused_{0};

 private:
  std::mutex match_m_;
  std::condition_variable match_cv_;
  std::uint64_t match_events_ = 0;
};

// One backend writer, or (a per-instance topic written without a partition) one backend
// writer per instance, each in that instance's partition, created at the instance's first
// register_instance() or write().
class WriterCore final : public EndpointCore {
 public:
  WriterCore(std::shared_ptr<ParticipantCore> p, backend::EndpointSpec spec, const TopicInfo* per_instance)
      : EndpointCore(std::move(p), spec.topic, *spec.type), spec_(std::move(spec)), per_instance_(per_instance) {}
  ~WriterCore() {  // stop vendor callbacks before members go
    routes_.clear();
    impl.reset();
  }

  void start() {
    if (!per_instance_) impl = participant_->impl->create_writer(spec_, *this);
  }

  void on_data_available() override {}
  // Per instance: the fewest readers any registered instance has (0 before the first).
  int matched() const override {
    if (impl) return impl->matched();
    int fewest = -1;
    for (auto* w : writers()) fewest = fewest < 0 ? w->matched() : std::min(fewest, w->matched());
    return std::max(fewest, 0);
  }

  bool write_cdr(std::span<const std::uint8_t> cdr) { return send(cdr, false); }

  bool write_message(const void* msg) {
    thread_local std::vector<std::uint8_t> buffer;
    if (!encode(msg, buffer)) return false;
    return send(buffer, false);
  }

  // Bursts: every sample is held by the vendor and all leave together before the call
  // returns (also when a write throws); the count sent.
  std::size_t write_all_cdr(std::span<const std::span<const std::uint8_t>> samples) {
    return burst(samples.size(), [&](std::size_t i) { return std::optional(samples[i]); });
  }
  std::size_t write_messages(const void* first, std::size_t count, std::size_t stride) {
    thread_local std::vector<std::uint8_t> buffer;
    return burst(count, [&](std::size_t i) -> std::optional<std::span<const std::uint8_t>> {
      if (!encode(static_cast<const std::byte*>(first) + i * stride, buffer)) return std::nullopt;
      return buffer;
    });
  }

  // Creates the instance's writer now, so that readers match it before its first sample.
  bool register_message(const void* msg) {
    thread_local std::vector<std::uint8_t> buffer;
    if (!encode(msg, buffer)) return false;
    return register_cdr(buffer);
  }
  bool register_cdr(std::span<const std::uint8_t> cdr) { return impl || route(cdr); }

  bool wait_acknowledged(std::chrono::milliseconds timeout) {
    if (impl) return impl->wait_acknowledged(timeout);
    auto deadline = std::chrono::steady_clock::now() + timeout;
    bool all = true;
    for (auto* w : writers()) {
      auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      all = w->wait_acknowledged(std::max(left, std::chrono::milliseconds(0))) && all;
    }
    return all;
  }

  std::unique_ptr<backend::Writer> impl;

 private:
  // held: one sample of a burst, which the vendor may keep until flush().
  bool send(std::span<const std::uint8_t> cdr, bool held) {
    backend::Writer* w = impl ? impl.get() : route(cdr);
    if (!w) return false;
    auto why = held ? w->write_held(cdr) : w->write(cdr);
    if (!why.empty()) {
      spdlog::error("{}: write failed: {}", topic_, why);
      return false;
    }
    ++samples_;
    return true;
  }

  // Sample i of a burst is cdr_of(i) (none: not sent).
  template <class CdrOf>
  std::size_t burst(std::size_t count, CdrOf cdr_of) {
    struct FlushAtEnd {
      WriterCore* core;
      ~FlushAtEnd() { core->flush(); }
    } guard{this};
    std::size_t n = 0;
    for (std::size_t i = 0; i < count; ++i)
      if (auto cdr = cdr_of(i)) n += send(*cdr, true) ? 1 : 0;
    return n;
  }

  // Sends what send(..., true) held, on every backend writer of the core (flushing one that
  // holds nothing costs a lock).
  void flush() {
    if (impl) return impl->flush();
    for (auto* w : writers()) w->flush();
  }

  bool encode(const void* msg, std::vector<std::uint8_t>& buffer) const {
    auto why = type_->encode(msg, buffer);
    if (why.empty()) return true;
    spdlog::error("{}: sample not written: {}", topic_, why);
    return false;
  }

  // The instance's writer, created on first use. Writers are never removed before the
  // core goes, so the pointer stays valid outside the lock. Creating one calls into the
  // vendor under routes_m_; no vendor callback takes routes_m_, so that cannot deadlock.
  backend::Writer* route(std::span<const std::uint8_t> cdr) {
    msg::KeyHash k{};
    if (auto why = type_->key_hash(cdr, k); !why.empty()) {
      spdlog::error("{}: sample not written: its key does not decode: {}", topic_, why);
      return nullptr;
    }
    std::lock_guard lock(routes_m_);
    auto& w = routes_[k];
    if (!w) {
      auto spec = spec_;
      spec.partition = instance_partition(*per_instance_, k);
      try {
        w = participant_->impl->create_writer(spec, *this);
      } catch (const Error& e) {
        routes_.erase(k);
        spdlog::error("{}: no writer for partition {}: {}", topic_, spec.partition, e.what());
        return nullptr;
      }
      spdlog::debug("{}: writer for partition {}", topic_, spec.partition);
    }
    return w.get();
  }

  std::vector<backend::Writer*> writers() const {
    std::lock_guard lock(routes_m_);
    std::vector<backend::Writer*> out;
    for (const auto& [k, w] : routes_) out.push_back(w.get());
    return out;
  }

  backend::EndpointSpec spec_;
  const TopicInfo* per_instance_;
  mutable std::mutex routes_m_;
  std::map<msg::KeyHash, std::unique_ptr<backend::Writer>> routes_;
};

class ReaderCore final : public EndpointCore {
 public:
  ReaderCore(std::shared_ptr<ParticipantCore> p, std::string topic, const msg::TypeSupport& t,
             RawReader::BytesCallback cb, std::optional<msg::KeyHash> instance)
      : EndpointCore(std::move(p), std::move(topic), t), callback_(std::move(cb)), instance_(instance) {}
  // The vendor's reader destructor waits for listener callbacks in progress, and such a
  // callback may be draining (calling impl->take()). unique_ptr::reset() nulls impl before
  // it deletes the reader, so a drain must not run while impl goes: hold drain_m_ across
  // it. A drain in progress finishes first; a callback that gets here later finds drain_m_
  // held and returns (drain() only try-locks it), so the vendor's wait cannot deadlock.
  ~ReaderCore() {
    ready_ = false;
    std::lock_guard lock(drain_m_);
    impl.reset();
  }

  int matched() const override { return impl->matched(); }

  void start(std::unique_ptr<backend::Reader> r) {
    impl = std::move(r);
    ready_ = true;
    if (callback_) drain();  // what arrived while the reader was being created
  }

  // Vendor thread. Touches only notify_m_ (never held while calling the vendor).
  void on_data_available() override {
    if (!ready_) return;
    if (callback_) {
      drain();
      return;
    }
    std::lock_guard lock(notify_m_);
    ++notifications_;
    notify_cv_.notify_all();
  }

  bool take_cdr(std::vector<std::uint8_t>& out, SampleInfo* info) {
    std::lock_guard lock(take_m_);
    SampleInfo si;
    if (pending_) {
      pending_ = false;
      out.swap(pending_bytes_);
      si = pending_info_;
    } else {
      do {
        if (!impl->take(out, si)) return false;
      } while (!wanted(out, si));
    }
    if (info) *info = si;
    ++samples_;
    return true;
  }

  bool take_message(void* msg, SampleInfo* info) {
    thread_local std::vector<std::uint8_t> buffer;
    while (take_cdr(buffer, info)) {
      auto why = type_->decode(buffer, msg);
      if (why.empty()) return true;
      --samples_;
      report_malformed(why);
    }
    return false;
  }

  bool wait(std::chrono::milliseconds timeout) {
    auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      std::uint64_t seen;
      {
        std::lock_guard lock(notify_m_);
        seen = notifications_;
      }
      {
        std::lock_guard lock(take_m_);
        while (!pending_ && impl->take(pending_bytes_, pending_info_))
          if (wanted(pending_bytes_, pending_info_)) pending_ = true;
        if (pending_) return true;
      }
      std::unique_lock lock(notify_m_);
      if (!notify_cv_.wait_until(lock, deadline, [&] { return notifications_ != seen; })) return false;
    }
  }

  std::unique_ptr<backend::Reader> impl;

 private:
  // Delivers everything available to the callback. Runs on whichever thread asks; a thread
  // that finds another one draining leaves a request, which the drainer honours before
  // it lets go, so no sample waits for the next arrival.
  void drain() {
    drain_requested_ = true;
    for (;;) {
      std::unique_lock lock(drain_m_, std::try_to_lock);
      if (!lock) return;
      while (drain_requested_.exchange(false)) {
        SampleInfo info;
        while (impl->take(drain_buffer_, info)) {
          if (!wanted(drain_buffer_, info)) continue;
          auto why = callback_(drain_buffer_, info);
          if (why.empty()) {
            ++samples_;
          } else {
            report_malformed(why);
          }
        }
      }
      lock.unlock();
      if (!drain_requested_) return;
    }
  }

  // A sample of a refused participant (another IDL: counted) is not wanted; nor, with the
  // instance filter, one of another instance (or whose key does not decode, which the decoder
  // will report).
  bool wanted(std::span<const std::uint8_t> cdr, const SampleInfo& info) {
    if (participant_->refused(info.publisher)) {
      ++refused_;
      return false;
    }
    if (!instance_) return true;
    msg::KeyHash k{};
    return !type_->key_hash(cdr, k).empty() || k == *instance_;
  }

  RawReader::BytesCallback callback_;
  std::optional<msg::KeyHash> instance_;
  std::atomic<bool> ready_{false};
  std::mutex take_m_;  // serialises take() by application threads
  bool pending_ = false;
  std::vector<std::uint8_t> pending_bytes_;
  SampleInfo pending_info_;
  std::mutex notify_m_;
  std::condition_variable notify_cv_;
  std::uint64_t notifications_ = 0;
  std::mutex drain_m_;
  std::atomic<bool> drain_requested_{false};
  std::vector<std::uint8_t> drain_buffer_;
};

}  // namespace detail

// ---- Endpoint, RawWriter, RawReader ----

int Endpoint::matched() const { return core_->matched(); }
bool Endpoint::wait_matched(int n, std::chrono::milliseconds timeout) const {
  return core_->wait_matched(n, timeout);
}
EndpointStats Endpoint::stats() const { return core_->stats(); }
const std::string& Endpoint::topic() const { return core_->topic(); }
const msg::TypeSupport& Endpoint::type() const { return core_->type(); }

RawWriter::RawWriter(std::shared_ptr<detail::WriterCore> c) : Endpoint(c), writer_(c.get()) {}
bool RawWriter::write_cdr(std::span<const std::uint8_t> cdr) { return writer_->write_cdr(cdr); }
bool RawWriter::write_message(const void* msg) { return writer_->write_message(msg); }
std::size_t RawWriter::write_all_cdr(std::span<const std::span<const std::uint8_t>> samples) {
  return writer_->write_all_cdr(samples);
}
std::size_t RawWriter::write_messages(const void* first, std::size_t count, std::size_t stride) {
  return writer_->write_messages(first, count, stride);
}
bool RawWriter::register_instance_cdr(std::span<const std::uint8_t> cdr) { return writer_->register_cdr(cdr); }
bool RawWriter::register_message(const void* msg) { return writer_->register_message(msg); }
bool RawWriter::wait_acknowledged(std::chrono::milliseconds timeout) { return writer_->wait_acknowledged(timeout); }

RawReader::RawReader(std::shared_ptr<detail::ReaderCore> c) : Endpoint(c), reader_(c.get()) {}
bool RawReader::take_cdr(std::vector<std::uint8_t>& cdr, SampleInfo* info) {
  return reader_->take_cdr(cdr, info);
}
bool RawReader::take_message(void* msg, SampleInfo* info) { return reader_->take_message(msg, info); }
bool RawReader::wait(std::chrono::milliseconds timeout) { return reader_->wait(timeout); }

// ---- Participant ----

Participant Participant::create(const ParticipantOptions& o) {
  if (o.domain_id < 0 || o.domain_id > kMaxDomainId)
    throw Error(fmt::format("domain id {} is out of range 0..{}", o.domain_id, kMaxDomainId));
  validate(o.network);
  if (o.security.enabled() && o.backend == Backend::inproc)
    throw Error("--security: the in-process backend has no DDS Security; use fast or cyclone");
  auto core = std::make_shared<detail::ParticipantCore>();
  core->options = o;
  core->announcement = detail::announcement_of(o);
  switch (o.backend) {
    case Backend::inproc: core->impl = backend::create_inproc(o); break;
    case Backend::fastdds:
#ifdef SWARM_HAVE_FASTDDS
      core->impl = backend::create_fastdds(o, core->announcement, *core);
      break;
#else
      throw Error("backend 'fast' is not built in (configure with -DSWARM_WITH_FASTDDS=ON)");
#endif
    case Backend::cyclonedds:
#ifdef SWARM_HAVE_CYCLONEDDS
      core->impl = backend::create_cyclonedds(o, core->announcement, *core);
      break;
#else
      throw Error("backend 'cyclone' is not built in (configure with -DSWARM_WITH_CYCLONEDDS=ON)");
#endif
  }
  spdlog::debug("participant '{}': {}", o.name, core->impl->describe());
  return Participant(std::move(core));
}

namespace {
backend::EndpointSpec make_spec(std::string_view topic, const msg::TypeSupport& type,
                                const EndpointOptions& o, bool reader) {
  // The characters both vendors accept (Cyclone is the stricter one).
  bool valid = !topic.empty() && topic.front() != '/' && topic.back() != '/';
  for (char c : topic) valid = valid && (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '/');
  if (!valid)
    throw Error(fmt::format("topic name '{}' is not valid: use letters, digits, '_' and '/' "
                            "(not first or last)",
                            topic));
  backend::EndpointSpec spec;
  spec.topic = std::string(topic);
  spec.type = &type;
  spec.partition = o.partition;
  const TopicInfo* info = find_topic(topic);
  if (info) {
    if (info->type->name != type.name)
      throw Error(fmt::format("topic '{}' carries {}, not {}", topic, info->type->name, type.name));
    if (info->per_team && o.partition.empty())
      throw Error(fmt::format("topic '{}' is a team topic: give the team's partition (red or blue)",
                              topic));
    spec.qos = o.qos.value_or(info->qos);
    // A reader of a per-instance topic joins its instance's partition, or every instance's.
    if (reader && !info->instance_partition.empty() && o.partition.empty())
      spec.partition = o.instance ? instance_partition(*info, *o.instance) : instance_partition_pattern(*info);
  } else if (o.qos) {
    spec.qos = *o.qos;
  } else {
    throw Error(fmt::format("topic '{}' is not in the topic table (swarm topics lists it); give "
                            "its QoS explicitly",
                            topic));
  }
  return spec;
}
}  // namespace

RawWriter Participant::raw_writer(std::string_view topic, const msg::TypeSupport& type,
                                  const EndpointOptions& o) {
  auto spec = make_spec(topic, type, o, false);
  const TopicInfo* info = find_topic(topic);
  const bool per_instance = info && !info->instance_partition.empty() && o.partition.empty();
  auto w = std::make_shared<detail::WriterCore>(core_, std::move(spec), per_instance ? info : nullptr);
  w->start();
  return RawWriter(std::move(w));
}

RawReader Participant::raw_reader(std::string_view topic, const msg::TypeSupport& type,
                                  const EndpointOptions& o, RawReader::BytesCallback on_data) {
  auto spec = make_spec(topic, type, o, true);
  if (o.instance && !type.keyed)
    throw Error(fmt::format("topic '{}': an instance filter needs a keyed type ({} has no key)", topic, type.name));
  auto r = std::make_shared<detail::ReaderCore>(core_, spec.topic, type, std::move(on_data), o.instance);
  r->start(core_->impl->create_reader(spec, *r));
  return RawReader(std::move(r));
}

void Participant::on_event(std::function<void(const Event&)> handler) {
  core_->set_handler(std::move(handler));
}
Backend Participant::backend() const { return core_->options.backend; }
int Participant::domain_id() const { return core_->options.domain_id; }
const NetworkProfile& Participant::network() const { return core_->options.network; }
std::string Participant::describe() const { return core_->impl->describe(); }
std::vector<Peer> Participant::peers() const { return core_->peers(); }
const std::string& Participant::announcement() const { return core_->announcement; }

}  // namespace swarm::dds
