// Fast DDS 2.9 behind the backend seam. Samples cross as CDR bytes through one generic
// TopicDataType (as rmw_fastrtps does with its type support): the type name, key and
// encoding are those of the IDL, so Cyclone DDS and fastddsgen-generated code match it.
// Network: built-in transports off; one UDPv4 transport whitelisted to the profile's
// address; discovery through explicit unicast locators and initial peers (loopback), or
// multicast on the LAN interface. Fast DDS headers stay in this file.
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <mutex>

#include <fmt/format.h>

#include "backend.hpp"
#include "fastdds_config.hpp"
#include "swarm/core/error.hpp"

namespace swarm::dds::backend {
namespace {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;

// Samples larger than this are not preallocated in the histories.
constexpr std::uint32_t kPreallocateLimitBytes = 64 * 1024;
// The shm profile's segment per participant (memory is touched only as it is used).
constexpr std::uint32_t kShmSegmentBytes = 8 * 1024 * 1024;

// A sample as encoded bytes: `bytes` owned (what a reader takes), or, on the write path,
// `out`, the caller's bytes, serialized straight into Fast DDS's payload (no copy of ours).
struct RawSample {
  std::vector<std::uint8_t> bytes;
  std::span<const std::uint8_t> out;
  std::span<const std::uint8_t> view() const { return out.empty() ? std::span<const std::uint8_t>(bytes) : out; }
};

class RawType final : public fdds::TopicDataType {
 public:
  explicit RawType(const msg::TypeSupport& t) : support_(t) {
    setName(std::string(t.name).c_str());
    m_typeSize = t.max_cdr_bytes + 4;  // + padding Fast DDS may add
    m_isGetKeyDefined = t.keyed;
  }

  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    const auto b = static_cast<RawSample*>(data)->view();
    if (b.size() < 4 || b.size() > payload->max_size) return false;
    std::memcpy(payload->data, b.data(), b.size());
    payload->length = static_cast<std::uint32_t>(b.size());
    payload->encapsulation = b[1] == 0 ? CDR_BE : CDR_LE;
    return true;
  }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    auto& b = static_cast<RawSample*>(data)->bytes;
    b.assign(payload->data, payload->data + payload->length);
    return true;
  }
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    auto n = static_cast<std::uint32_t>(static_cast<RawSample*>(data)->view().size());
    return [n] { return n; };
  }
  void* createData() override { return new RawSample; }
  void deleteData(void* data) override { delete static_cast<RawSample*>(data); }
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool) override {
    if (!support_.keyed) return false;
    msg::KeyHash k{};
    if (!support_.key_hash(static_cast<RawSample*>(data)->view(), k).empty()) return false;
    std::memcpy(handle->value, k.data(), k.size());
    return true;
  }

 private:
  const msg::TypeSupport& support_;
};

}  // namespace

namespace fastdds_config {
namespace {
eprosima::fastrtps::Duration_t duration(double s) {
  return s <= 0 ? eprosima::fastrtps::c_TimeInfinite : eprosima::fastrtps::Duration_t(s);
}

template <class EndpointQos>
void apply(const Qos& q, std::uint32_t max_bytes, EndpointQos& e) {
  e.reliability().kind = q.reliability == Qos::Reliability::reliable ? fdds::RELIABLE_RELIABILITY_QOS
                                                                     : fdds::BEST_EFFORT_RELIABILITY_QOS;
  e.durability().kind = q.durability == Qos::Durability::transient_local
                            ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS
                            : fdds::VOLATILE_DURABILITY_QOS;
  if (q.depth > 0) {
    e.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    e.history().depth = q.depth;
  } else {
    e.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
  }
  // Fast DDS defaults to 10 instances of 400 samples: a swarm has more vehicles than that.
  constexpr std::int32_t kMaxInstances = 1024, kMaxKeepAll = 5000;
  e.resource_limits().max_instances = kMaxInstances;
  e.resource_limits().max_samples_per_instance = q.depth > 0 ? q.depth : kMaxKeepAll;
  e.resource_limits().max_samples = kMaxInstances * e.resource_limits().max_samples_per_instance;
  e.resource_limits().allocated_samples = 16;
  e.deadline().period = duration(q.deadline_s);
  e.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
  e.liveliness().lease_duration = duration(q.liveliness_lease_s);
  if (q.liveliness_lease_s > 0) e.liveliness().announcement_period = eprosima::fastrtps::Duration_t(q.liveliness_lease_s / 3);
  if (max_bytes > kPreallocateLimitBytes)
    e.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
}

}  // namespace

fdds::DataWriterQos writer_qos(const Qos& q, std::uint32_t max_bytes) {
  fdds::DataWriterQos wq = fdds::DATAWRITER_QOS_DEFAULT;
  apply(q, max_bytes, wq);
  // The defaults (3 s heartbeats) stall a reliable burst; answer NACKs promptly.
  wq.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 100'000'000);
  wq.reliable_writer_qos().times.nackResponseDelay = eprosima::fastrtps::Duration_t(0, 0);
  return wq;
}

fdds::DataReaderQos reader_qos(const Qos& q, std::uint32_t max_bytes) {
  fdds::DataReaderQos rq = fdds::DATAREADER_QOS_DEFAULT;
  apply(q, max_bytes, rq);
  return rq;
}

namespace {
Locator_t udp_locator(const std::string& address) {
  Locator_t l;
  l.kind = LOCATOR_KIND_UDPv4;
  IPLocator::setIPv4(l, address);
  l.port = 0;  // well-known ports, computed from domain and participant id
  return l;
}

}  // namespace

fdds::DomainParticipantQos participant_qos(const ParticipantOptions& o, std::string& address) {
  fdds::DomainParticipantQos pq = fdds::PARTICIPANT_QOS_DEFAULT;
  pq.name(o.name.c_str());
  pq.transport().use_builtin_transports = false;
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  auto& wp = pq.wire_protocol();
  auto& b = wp.builtin;
  b.discovery_config.discoveryProtocol = eprosima::fastrtps::rtps::DiscoveryProtocol_t::SIMPLE;
  b.initialPeersList.clear();
  b.metatrafficUnicastLocatorList.clear();
  b.metatrafficMulticastLocatorList.clear();
  wp.default_unicast_locator_list.clear();
  wp.default_multicast_locator_list.clear();
  wp.builtin.discovery_config.leaseDuration_announcementperiod = eprosima::fastrtps::Duration_t(1, 0);
  wp.builtin.discovery_config.initial_announcements.count = 5;
  wp.builtin.discovery_config.initial_announcements.period = eprosima::fastrtps::Duration_t(0, 50'000'000);
  b.avoid_builtin_multicast = true;

  address = o.network.kind == NetworkProfile::Kind::loopback
                            ? "127.0.0.1"
                            : interface_ipv4(o.network.interface_name);
  udp->interfaceWhiteList.push_back(address);
  pq.transport().user_transports.push_back(udp);
  if (o.network.shared_memory) {
    // Same host: Fast DDS announces an SHM locator beside the UDP one and, for a peer of this
    // host, keeps only the SHM one (the first discovery message goes to the UDP initial peers;
    // peers of other vendors or hosts drop SHM locators and stay on UDP). One segment per
    // participant: large enough for a few camera frames in flight (with the 512 KiB default a
    // 1 MB sample loses fragments and waits for repairs).
    auto shm = std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>();
    shm->segment_size(kShmSegmentBytes);
    pq.transport().user_transports.push_back(shm);
  }
  // Explicit unicast locators on the one address: no default (all-interface) locators.
  b.metatrafficUnicastLocatorList.push_back(udp_locator(address));
  wp.default_unicast_locator_list.push_back(udp_locator(address));
  if (o.network.kind == NetworkProfile::Kind::loopback) {
    b.initialPeersList.push_back(udp_locator("127.0.0.1"));
  } else if (!o.network.discovery_server.empty()) {
    // Discovery server: the SERVER (`swarm discovery-server`) listens for metatraffic on
    // server:port under a GUID prefix fixed per domain; every other participant is its
    // CLIENT and learns the others (and their endpoints) from it, with no multicast and
    // no peer probing. The domain id is in the prefix: a server serves one domain.
    eprosima::fastrtps::rtps::GuidPrefix_t prefix;
    const std::uint8_t bytes[12] = {'S', 'W', 'A', 'R', 'M', '-', 'D', 'S', static_cast<std::uint8_t>(o.domain_id), 0, 0, 1};
    std::memcpy(prefix.value, bytes, sizeof bytes);
    Locator_t server = udp_locator(o.network.discovery_server);
    server.port = static_cast<std::uint32_t>(o.network.discovery_server_port);
    if (o.discovery_server) {
      if (address != o.network.discovery_server)
        throw Error(fmt::format("Fast DDS discovery server: this host's address on {} is {}, not the profile's "
                                "server {} (network profile {})",
                                o.network.interface_name, address, o.network.discovery_server, o.network.source));
      b.discovery_config.discoveryProtocol = eprosima::fastrtps::rtps::DiscoveryProtocol_t::SERVER;
      wp.prefix = prefix;
      b.metatrafficUnicastLocatorList.clear();
      b.metatrafficUnicastLocatorList.push_back(server);
    } else {
      b.discovery_config.discoveryProtocol = eprosima::fastrtps::rtps::DiscoveryProtocol_t::CLIENT;
      eprosima::fastdds::rtps::RemoteServerAttributes r;
      r.guidPrefix = prefix;
      r.metatrafficUnicastLocatorList.push_back(server);
      b.discovery_config.m_DiscoveryServers.push_back(r);
      // Ping the server until it answers (default 450 ms).
      b.discovery_config.discoveryServer_client_syncperiod = eprosima::fastrtps::Duration_t(0, 250'000'000);
    }
  } else {
    for (const auto& peer : o.network.peers) b.initialPeersList.push_back(udp_locator(peer));
    if (o.network.multicast) {
      // The SPDP multicast port (RTPS: PB + DG * domain + d0); Fast DDS does not fill in
      // port 0 for a user's multicast metatraffic locator, which then listens nowhere.
      Locator_t m = udp_locator("239.255.0.1");
      m.port = static_cast<std::uint32_t>(7400 + 250 * o.domain_id);
      b.metatrafficMulticastLocatorList.push_back(m);
      b.initialPeersList.push_back(m);
    }
  }
  wp.participant_id = -1;
  // 1 MiB socket buffers. On the transport descriptor: the participant-level sizes apply only
  // to Fast DDS's built-in transports (off here); left at 0, the user transport got the
  // system default (212992 bytes here) and dropped datagrams at start-up bursts (counted as
  // UDP RcvbufErrors in the namespaced LAN, most with security on).
  pq.transport().send_socket_buffer_size = 1 << 20;
  pq.transport().listen_socket_buffer_size = 1 << 20;
  udp->sendBufferSize = 1 << 20;
  udp->receiveBufferSize = 1 << 20;
  // Probe this many participant ids on each peer: at least 128 on one host.
  udp->maxInitialPeersRange = static_cast<std::uint32_t>(o.network.max_participants_per_host);
  if (o.security.enabled()) {
    const auto& f = o.security;
    auto uri = [](const std::string& path) { return "file://" + path; };
    const std::pair<const char*, std::string> props[] = {
        {"dds.sec.auth.plugin", "builtin.PKI-DH"},
        {"dds.sec.auth.builtin.PKI-DH.identity_ca", uri(f.identity_ca)},
        {"dds.sec.auth.builtin.PKI-DH.identity_certificate", uri(f.certificate)},
        {"dds.sec.auth.builtin.PKI-DH.private_key", uri(f.private_key)},
        {"dds.sec.access.plugin", "builtin.Access-Permissions"},
        {"dds.sec.access.builtin.Access-Permissions.permissions_ca", uri(f.permissions_ca)},
        {"dds.sec.access.builtin.Access-Permissions.governance", uri(f.governance)},
        {"dds.sec.access.builtin.Access-Permissions.permissions", uri(f.permissions)},
        {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"},
    };
    for (const auto& [k, v] : props) pq.properties().properties().emplace_back(k, v);
  }
  return pq;
}

}  // namespace fastdds_config

namespace {
class FastWriter final : public Writer, public fdds::DataWriterListener {
 public:
  FastWriter(fdds::DomainParticipant* p, fdds::Topic* topic, const EndpointSpec& spec, Listener& l)
      : participant_(p), topic_name_(spec.topic), listener_(l) {
    fdds::PublisherQos pq = fdds::PUBLISHER_QOS_DEFAULT;
    if (!spec.partition.empty()) pq.partition().push_back(spec.partition.c_str());
    publisher_ = p->create_publisher(pq);
    if (!publisher_) throw Error(fmt::format("{}: Fast DDS could not create a publisher", spec.topic));
    auto wq = fastdds_config::writer_qos(spec.qos, spec.type->max_cdr_bytes);
    writer_ = publisher_->create_datawriter(topic, wq, this, fdds::StatusMask::all());
    if (!writer_) {
      p->delete_publisher(publisher_);
      throw Error(fmt::format("{}: Fast DDS could not create a writer (QoS {})", spec.topic, describe(spec.qos)));
    }
  }
  ~FastWriter() override {
    writer_->set_listener(nullptr);
    publisher_->delete_datawriter(writer_);
    participant_->delete_publisher(publisher_);
  }

  std::string write(std::span<const std::uint8_t> cdr) override {
    RawSample sample;
    sample.out = cdr;  // Fast DDS serializes (copies) it during write()
    if (!writer_->write(&sample)) return "Fast DDS refused the sample (history full or too large)";
    return {};
  }
  bool wait_acknowledged(std::chrono::milliseconds timeout) override {
    return writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(static_cast<double>(timeout.count()) / 1000)) ==
           ReturnCode_t::RETCODE_OK;
  }
  int matched() const override {
    fdds::PublicationMatchedStatus st;
    writer_->get_publication_matched_status(st);
    return st.current_count;
  }

  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& s) override {
    listener_.on_event({EventKind::publication_matched, topic_name_, s.current_count, s.current_count_change, {}, {}});
  }
  void on_offered_incompatible_qos(fdds::DataWriter*, const fdds::OfferedIncompatibleQosStatus& s) override {
    listener_.on_event({EventKind::offered_incompatible_qos, topic_name_, static_cast<int>(s.total_count),
                        static_cast<int>(s.total_count_change), policy_name(static_cast<int>(s.last_policy_id)), {}});
  }
  void on_offered_deadline_missed(fdds::DataWriter*, const fdds::OfferedDeadlineMissedStatus& s) override {
    listener_.on_event({EventKind::offered_deadline_missed, topic_name_, static_cast<int>(s.total_count),
                        static_cast<int>(s.total_count_change), {}, {}});
  }
  void on_liveliness_lost(fdds::DataWriter*, const fdds::LivelinessLostStatus& s) override {
    listener_.on_event({EventKind::liveliness_lost, topic_name_, static_cast<int>(s.total_count),
                        static_cast<int>(s.total_count_change), {}, {}});
  }

 private:
  fdds::DomainParticipant* participant_;
  std::string topic_name_;
  Listener& listener_;
  fdds::Publisher* publisher_ = nullptr;
  fdds::DataWriter* writer_ = nullptr;
};

class FastReader final : public Reader, public fdds::DataReaderListener {
 public:
  FastReader(fdds::DomainParticipant* p, fdds::Topic* topic, const EndpointSpec& spec, Listener& l)
      : participant_(p), topic_name_(spec.topic), listener_(l) {
    fdds::SubscriberQos sq = fdds::SUBSCRIBER_QOS_DEFAULT;
    if (!spec.partition.empty()) sq.partition().push_back(spec.partition.c_str());
    subscriber_ = p->create_subscriber(sq);
    if (!subscriber_) throw Error(fmt::format("{}: Fast DDS could not create a subscriber", spec.topic));
    auto rq = fastdds_config::reader_qos(spec.qos, spec.type->max_cdr_bytes);
    reader_ = subscriber_->create_datareader(topic, rq, this, fdds::StatusMask::all());
    if (!reader_) {
      p->delete_subscriber(subscriber_);
      throw Error(fmt::format("{}: Fast DDS could not create a reader (QoS {})", spec.topic, describe(spec.qos)));
    }
  }
  ~FastReader() override {
    reader_->set_listener(nullptr);
    subscriber_->delete_datareader(reader_);
    participant_->delete_subscriber(subscriber_);
  }

  bool take(std::vector<std::uint8_t>& cdr, SampleInfo& info) override {
    fdds::SampleInfo si;
    for (;;) {
      sample_.bytes.swap(cdr);
      auto rc = reader_->take_next_sample(&sample_, &si);
      sample_.bytes.swap(cdr);
      if (rc != ReturnCode_t::RETCODE_OK) return false;
      if (!si.valid_data) continue;  // disposal or unregistration: nothing to deliver
      info.source_timestamp_ns = si.source_timestamp.to_ns();
      const auto& prefix = si.sample_identity.writer_guid().guidPrefix.value;
      std::copy(std::begin(prefix), std::end(prefix), info.publisher.begin());
      return true;
    }
  }
  int matched() const override {
    fdds::SubscriptionMatchedStatus st;
    reader_->get_subscription_matched_status(st);
    return st.current_count;
  }

  void on_data_available(fdds::DataReader*) override { listener_.on_data_available(); }
  void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& s) override {
    listener_.on_event({EventKind::subscription_matched, topic_name_, s.current_count, s.current_count_change, {}, {}});
  }
  void on_requested_incompatible_qos(fdds::DataReader*, const fdds::RequestedIncompatibleQosStatus& s) override {
    listener_.on_event({EventKind::requested_incompatible_qos, topic_name_, static_cast<int>(s.total_count),
                        static_cast<int>(s.total_count_change), policy_name(static_cast<int>(s.last_policy_id)), {}});
  }
  void on_requested_deadline_missed(fdds::DataReader*, const fdds::RequestedDeadlineMissedStatus& s) override {
    listener_.on_event({EventKind::requested_deadline_missed, topic_name_, static_cast<int>(s.total_count),
                        static_cast<int>(s.total_count_change), {}, {}});
  }
  void on_liveliness_changed(fdds::DataReader*, const fdds::LivelinessChangedStatus& s) override {
    listener_.on_event({EventKind::liveliness_changed, topic_name_, s.alive_count, s.alive_count_change, {}, {}});
  }
  void on_sample_lost(fdds::DataReader*, const fdds::SampleLostStatus& s) override {
    listener_.on_event({EventKind::sample_lost, topic_name_, s.total_count, s.total_count_change, {}, {}});
  }
  void on_sample_rejected(fdds::DataReader*, const fdds::SampleRejectedStatus& s) override {
    listener_.on_event({EventKind::sample_rejected, topic_name_, static_cast<int>(s.total_count),
                        static_cast<int>(s.total_count_change), {}, {}});
  }

 private:
  fdds::DomainParticipant* participant_;
  std::string topic_name_;
  Listener& listener_;
  fdds::Subscriber* subscriber_ = nullptr;
  fdds::DataReader* reader_ = nullptr;
  RawSample sample_;
};

template <class List>
std::string locators_text(const List& list) {
  std::string s;
  for (const auto& l : list) s += (s.empty() ? "" : ",") + IPLocator::ip_to_string(l) + ":" + std::to_string(l.port);
  return s.empty() ? "-" : s;
}

// Discovery's news of other participants (their USER_DATA), for the layer's version check.
class PeerWatch final : public fdds::DomainParticipantListener {
 public:
  explicit PeerWatch(PeerListener& peers) : peers_(peers) {}
  void on_participant_discovery(fdds::DomainParticipant*, eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using S = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
    PeerEvent e;
    const auto& prefix = info.info.m_guid.guidPrefix.value;
    std::copy(std::begin(prefix), std::end(prefix), e.prefix.begin());
    e.gone = info.status == S::REMOVED_PARTICIPANT || info.status == S::DROPPED_PARTICIPANT;
    const auto& data = info.info.m_userData.data_vec();
    e.user_data.assign(data.begin(), data.end());
    peers_.on_peer(e);
  }

 private:
  PeerListener& peers_;
};

class FastParticipant final : public Participant {
 public:
  FastParticipant(const ParticipantOptions& o, const std::string& user_data, PeerListener& peers)
      : options_(o), watch_(peers) {
    if (const char* v = std::getenv("ROS_DISCOVERY_SERVER"); v && *v)
      throw Error("Fast DDS: ROS_DISCOVERY_SERVER is set; it would replace the network profile's "
                  "discovery. Unset it (a discovery server is a LAN profile option)");
    // Diagnostics: SWARM_FASTDDS_LOG=warning (or info, where the library was built with it)
    // lets Fast DDS print its warnings too (default: errors only), e.g. the security plugins'.
    if (const char* v = std::getenv("SWARM_FASTDDS_LOG"); v && *v) {
      std::string level(v);
      if (level == "warning") fdds::Log::SetVerbosity(fdds::Log::Kind::Warning);
      else if (level == "info") fdds::Log::SetVerbosity(fdds::Log::Kind::Info);
      else if (level != "error")
        throw Error(fmt::format("SWARM_FASTDDS_LOG={}: expected error, warning or info", level));
    }
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    std::string address;
    auto pq = fastdds_config::participant_qos(o, address);
    pq.user_data().data_vec(std::vector<eprosima::fastrtps::rtps::octet>(user_data.begin(), user_data.end()));
    // (The mask: the listener hears discovery only; the endpoints have their own.)
    participant_ = factory->create_participant(o.domain_id, pq, &watch_, fdds::StatusMask::none());
    if (!participant_)
      throw Error(fmt::format("Fast DDS could not create a participant on domain {} with network "
                              "profile '{}' (address {}){}",
                              o.domain_id, o.network.name, address,
                              o.security.enabled() ? fmt::format(", security {} (certificate, key, signatures and "
                                                                 "permissions are checked here; see the log)",
                                                                 o.security.folder)
                                                   : ""));
    verify(address);
  }

  ~FastParticipant() override {
    participant_->set_listener(nullptr);
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }

  std::unique_ptr<Writer> create_writer(const EndpointSpec& spec, Listener& l) override {
    return std::make_unique<FastWriter>(participant_, topic(spec), spec, l);
  }
  std::unique_ptr<Reader> create_reader(const EndpointSpec& spec, Listener& l) override {
    return std::make_unique<FastReader>(participant_, topic(spec), spec, l);
  }

  std::string describe() const override {
    const auto& q = participant_->get_qos();
    std::string server;
    if (!options_.network.discovery_server.empty())
      server = fmt::format(", discovery {} {}:{}", options_.discovery_server ? "SERVER on" : "client of server",
                           options_.network.discovery_server, options_.network.discovery_server_port);
    return fmt::format("Fast DDS, domain {}, profile {}{}{}, security {}, metatraffic {}, user {}, initial peers {} (x{} ids)",
                       options_.domain_id, options_.network.name, server,
                       options_.network.shared_memory
                           ? fmt::format(", shared memory (SHM transport, {} MiB segment) with UDP", kShmSegmentBytes >> 20)
                           : "",
                       options_.security.enabled() ? options_.security.folder : "off",
                       locators_text(q.wire_protocol().builtin.metatrafficUnicastLocatorList),
                       locators_text(q.wire_protocol().default_unicast_locator_list),
                       locators_text(q.wire_protocol().builtin.initialPeersList),
                       options_.network.max_participants_per_host);
  }

 private:
  // Fail closed: every locator the participant listens on must be on the profile's address.
  void verify(const std::string& address) {
    const auto& q = participant_->get_qos();
    auto check = [&](const auto& list, const char* what) {
      for (const auto& l : list) {
        auto ip = IPLocator::ip_to_string(l);
        bool ok = ip == address || (options_.network.multicast && IPLocator::isMulticast(l));
        if (!ok) {
          fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
          throw Error(fmt::format("Fast DDS: {} locator {} is outside network profile '{}' ({}); "
                                  "refusing to start",
                                  what, ip, options_.network.name, address));
        }
      }
    };
    check(q.wire_protocol().builtin.metatrafficUnicastLocatorList, "metatraffic unicast");
    check(q.wire_protocol().builtin.metatrafficMulticastLocatorList, "metatraffic multicast");
    check(q.wire_protocol().default_unicast_locator_list, "user unicast");
    check(q.wire_protocol().default_multicast_locator_list, "user multicast");
  }

  fdds::Topic* topic(const EndpointSpec& spec) {
    std::lock_guard lock(m_);
    std::string type_name(spec.type->name);
    if (!participant_->find_type(type_name).get()) {
      fdds::TypeSupport ts(new RawType(*spec.type));
      if (ts.register_type(participant_) != ReturnCode_t::RETCODE_OK)
        throw Error(fmt::format("{}: Fast DDS could not register type {}", spec.topic, type_name));
    }
    auto it = topics_.find(spec.topic);
    if (it != topics_.end()) return it->second;
    auto* t = participant_->create_topic(spec.topic, type_name, fdds::TOPIC_QOS_DEFAULT);
    if (!t) throw Error(fmt::format("{}: Fast DDS could not create the topic", spec.topic));
    topics_.emplace(spec.topic, t);
    return t;
  }

  ParticipantOptions options_;
  PeerWatch watch_;
  fdds::DomainParticipant* participant_ = nullptr;
  std::mutex m_;
  std::map<std::string, fdds::Topic*> topics_;
};

}  // namespace

std::unique_ptr<Participant> create_fastdds(const ParticipantOptions& o, const std::string& user_data,
                                            PeerListener& peers) {
  return std::make_unique<FastParticipant>(o, user_data, peers);
}

}  // namespace swarm::dds::backend
