// The vendor-neutral layer above the backend seam: typing, decoding, waiting, counting and
// logging, written once for every backend.
#include "swarm/dds/participant.hpp"

#include <spdlog/spdlog.h>

#include <atomic>
#include <cctype>
#include <condition_variable>
#include <mutex>

#include <fmt/format.h>

#include "backend.hpp"
#include "swarm/dds/error.hpp"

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

class ParticipantCore {
 public:
  ParticipantOptions options;
  std::unique_ptr<backend::Participant> impl;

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
    return {samples_.load(), malformed_.load(), lost_.load(), rejected_.load()};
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
  std::atomic<std::uint64_t> samples_{0}, malformed_{0}, lost_{0}, rejected_{0};

 private:
  std::mutex match_m_;
  std::condition_variable match_cv_;
  std::uint64_t match_events_ = 0;
};

class WriterCore final : public EndpointCore {
 public:
  using EndpointCore::EndpointCore;
  ~WriterCore() { impl.reset(); }  // stop vendor callbacks before members go

  void on_data_available() override {}
  int matched() const override { return impl->matched(); }

  bool write_cdr(std::span<const std::uint8_t> cdr) {
    auto why = impl->write(cdr);
    if (!why.empty()) {
      spdlog::error("{}: write failed: {}", topic_, why);
      return false;
    }
    ++samples_;
    return true;
  }

  bool write_message(const void* msg) {
    thread_local std::vector<std::uint8_t> buffer;
    auto why = type_->encode(msg, buffer);
    if (!why.empty()) {
      spdlog::error("{}: sample not written: {}", topic_, why);
      return false;
    }
    return write_cdr(buffer);
  }

  std::unique_ptr<backend::Writer> impl;
};

class ReaderCore final : public EndpointCore {
 public:
  ReaderCore(std::shared_ptr<ParticipantCore> p, std::string topic, const msg::TypeSupport& t,
             RawReader::BytesCallback cb, std::optional<msg::KeyHash> instance)
      : EndpointCore(std::move(p), std::move(topic), t), callback_(std::move(cb)), instance_(instance) {}
  ~ReaderCore() {
    ready_ = false;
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
      } while (!wanted(out));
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
          if (wanted(pending_bytes_)) pending_ = true;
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
          if (!wanted(drain_buffer_)) continue;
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

  // The instance filter: a sample of another instance (or whose key does not decode, which
  // the decoder will report) is not wanted.
  bool wanted(std::span<const std::uint8_t> cdr) const {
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
bool RawWriter::wait_acknowledged(std::chrono::milliseconds timeout) { return writer_->impl->wait_acknowledged(timeout); }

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
  switch (o.backend) {
    case Backend::inproc: core->impl = backend::create_inproc(o); break;
    case Backend::fastdds:
#ifdef SWARM_HAVE_FASTDDS
      core->impl = backend::create_fastdds(o);
      break;
#else
      throw Error("backend 'fast' is not built in (configure with -DSWARM_WITH_FASTDDS=ON)");
#endif
    case Backend::cyclonedds:
#ifdef SWARM_HAVE_CYCLONEDDS
      core->impl = backend::create_cyclonedds(o);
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
                                const EndpointOptions& o) {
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
  auto spec = make_spec(topic, type, o);
  auto w = std::make_shared<detail::WriterCore>(core_, spec.topic, type);
  w->impl = core_->impl->create_writer(spec, *w);
  return RawWriter(std::move(w));
}

RawReader Participant::raw_reader(std::string_view topic, const msg::TypeSupport& type,
                                  const EndpointOptions& o, RawReader::BytesCallback on_data) {
  auto spec = make_spec(topic, type, o);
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

}  // namespace swarm::dds
