// An attacker on the LAN for forge_test.sh: it listens to the RTPS traffic it can hear on an
// interface (a raw packet socket: multicast, and unicast too where the medium floods it),
// keeps a pool of the swarm's own datagrams, and sends mutated copies of them back to where
// the originals went, from its own address, at a fixed rate:
//   seq    every DATA, DATA_FRAG and HEARTBEAT submessage's sequence numbers moved a little
//          ahead (a reader that takes the forgery drops the real sample with that number
//          as a duplicate) and a few bytes of its payload changed;
//   flip   1 to 4 random bytes after the RTPS header changed;
//   cut    the datagram cut short at a random length past the header.
// --target spdp or no-spdp keeps only the participant announcements, or all but them, as originals.
// The RTPS header (the sender's GUID prefix) is kept, so that each forgery claims to come
// from a real participant. Needs CAP_NET_RAW (root). Prints what it heard and sent; exit 0
// when it sent every datagram asked, 1 when it heard no RTPS datagram in --listen seconds.
#include <arpa/inet.h>
#include <linux/if_ether.h>
#include <linux/if_packet.h>
#include <net/if.h>
#include <netinet/ip.h>
#include <netinet/udp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "swarm/cli/cli.hpp"
#include "swarm/core/error.hpp"

namespace {

struct Datagram {
  sockaddr_in to{};
  std::vector<std::uint8_t> bytes;
};

class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const { return fd_; }

 private:
  int fd_;
};

constexpr std::size_t kRtpsHeader = 20;  // "RTPS", version, vendor, GUID prefix

bool is_rtps(const std::uint8_t* p, std::size_t n) { return n >= kRtpsHeader && std::memcmp(p, "RTPS", 4) == 0; }

// Calls f(id, little_endian, body_offset, body_length) for each whole submessage after the
// header, until f returns false or one runs past the datagram's end.
template <class F>
void for_each_submessage(const std::vector<std::uint8_t>& d, F f) {
  std::size_t at = kRtpsHeader;
  while (at + 4 <= d.size()) {
    const bool little = d[at + 1] & 1;
    std::size_t len = little ? (d[at + 2] | d[at + 3] << 8) : (d[at + 2] << 8 | d[at + 3]);
    const std::size_t body = at + 4;
    if (len == 0) len = d.size() - body;  // the last submessage may run to the end
    if (body + len > d.size() || !f(d[at], little, body, len)) return;
    at = body + len;
  }
}

// Whether the datagram carries participant discovery (SPDP): a DATA submessage of the
// built-in participant writer (entity id 00 01 00 c2), the one thing DDS Security leaves
// unprotected.
bool is_spdp(const std::vector<std::uint8_t>& d) {
  static const std::uint8_t kSpdpWriter[4] = {0x00, 0x01, 0x00, 0xc2};
  bool spdp = false;
  for_each_submessage(d, [&](std::uint8_t id, bool, std::size_t body, std::size_t len) {
    spdp = id == 0x15 && len >= 12 && std::memcmp(&d[body + 8], kSpdpWriter, 4) == 0;
    return !spdp;
  });
  return spdp;
}

// The UDP payload of one captured IPv4 frame (SOCK_DGRAM packet socket: no Ethernet header).
bool parse_udp(const std::uint8_t* p, std::size_t n, Datagram& out) {
  if (n < sizeof(iphdr)) return false;
  iphdr ip;
  std::memcpy(&ip, p, sizeof ip);
  const std::size_t ihl = ip.ihl * 4u;
  if (ip.version != 4 || ip.protocol != IPPROTO_UDP || ihl < sizeof(iphdr) || n < ihl + sizeof(udphdr)) return false;
  if ((ntohs(ip.frag_off) & 0x3fff) != 0) return false;  // fragments: not a whole datagram
  udphdr udp;
  std::memcpy(&udp, p + ihl, sizeof udp);
  const std::size_t len = std::min<std::size_t>(ntohs(udp.len), n - ihl);
  if (len < sizeof(udphdr)) return false;
  const std::uint8_t* payload = p + ihl + sizeof(udphdr);
  const std::size_t size = len - sizeof(udphdr);
  if (!is_rtps(payload, size)) return false;
  out.to.sin_family = AF_INET;
  out.to.sin_addr.s_addr = ip.daddr;
  out.to.sin_port = udp.dest;
  out.bytes.assign(payload, payload + size);
  return true;
}

// A sequence number (RTPS: high int32, low uint32, in the submessage's byte order) moved by `by`.
void bump_sn(std::uint8_t* at, bool little, std::uint32_t by) {
  auto get = [&](const std::uint8_t* q) {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= std::uint32_t(q[i]) << (little ? 8 * i : 8 * (3 - i));
    return v;
  };
  auto put = [&](std::uint8_t* q, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) q[i] = std::uint8_t(v >> (little ? 8 * i : 8 * (3 - i)));
  };
  std::uint64_t sn = (std::uint64_t(get(at)) << 32) | get(at + 4);
  sn += by;
  put(at, std::uint32_t(sn >> 32));
  put(at + 4, std::uint32_t(sn));
}

// Walks the submessages; returns how many it changed.
int forge_sequence_numbers(std::vector<std::uint8_t>& d, std::mt19937& rng) {
  int changed = 0;
  for_each_submessage(d, [&](std::uint8_t id, bool little, std::size_t body, std::size_t len) {
    if ((id == 0x15 || id == 0x16) && len >= 20) {  // DATA, DATA_FRAG: writerSN at body + 12
      bump_sn(&d[body + 12], little, 1 + rng() % 32);
      for (int k = 0; k < 3 && len > 24; ++k) d[body + 24 + rng() % (len - 24)] ^= std::uint8_t(1 + rng() % 255);
      ++changed;
    } else if (id == 0x07 && len >= 28) {  // HEARTBEAT: firstSN at body + 8, lastSN at body + 16
      bump_sn(&d[body + 16], little, 1 + rng() % 1000);
      ++changed;
    }
    return true;
  });
  return changed;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Forge RTPS datagrams from the traffic heard on an interface (forged-packet tests).", "rtps_forge"};
  std::string interface = "eth0";
  int pool = 400, rate = 2000;
  double listen_s = 10, duration_s = 20;
  unsigned seed = 1;
  std::string target = "all";
  app.add_option("--target", target, "the originals forged: all, spdp (participant discovery only) or no-spdp")
      ->capture_default_str()
      ->check(CLI::IsMember({"all", "spdp", "no-spdp"}));
  app.add_option("--interface", interface, "the interface to listen on")->capture_default_str();
  app.add_option("--pool", pool, "datagrams to keep as the originals (the newest replace the oldest)")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  app.add_option("--rate", rate, "forged datagrams per second")->capture_default_str()->check(CLI::Range(1, 100000));
  app.add_option("--listen", listen_s, "seconds to wait for the first RTPS datagram")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 600.0));
  app.add_option("--duration", duration_s, "seconds to send forgeries for")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 600.0));
  app.add_option("--seed", seed, "the mutations' random seed")->capture_default_str();
  return swarm::cli::run(app, argc, argv, [&] {
    const unsigned index = if_nametoindex(interface.c_str());
    if (index == 0) throw swarm::Error("--interface " + interface + ": no such interface");
    Fd raw(::socket(AF_PACKET, SOCK_DGRAM | SOCK_NONBLOCK, htons(ETH_P_IP)));
    if (raw.get() < 0) throw swarm::Error(std::string("packet socket: ") + std::strerror(errno) + " (needs root)");
    sockaddr_ll ll{};
    ll.sll_family = AF_PACKET;
    ll.sll_protocol = htons(ETH_P_IP);
    ll.sll_ifindex = static_cast<int>(index);
    if (::bind(raw.get(), reinterpret_cast<sockaddr*>(&ll), sizeof ll) != 0)
      throw swarm::Error("--interface " + interface + ": " + std::strerror(errno));
    packet_mreq mr{};
    mr.mr_ifindex = static_cast<int>(index);
    mr.mr_type = PACKET_MR_PROMISC;
    ::setsockopt(raw.get(), SOL_PACKET, PACKET_ADD_MEMBERSHIP, &mr, sizeof mr);
    Fd out(::socket(AF_INET, SOCK_DGRAM, 0));
    if (out.get() < 0) throw swarm::Error(std::string("udp socket: ") + std::strerror(errno));
    // Out of the interface it listens on, multicast included (no route needed).
    if (::setsockopt(out.get(), SOL_SOCKET, SO_BINDTODEVICE, interface.c_str(),
                     static_cast<socklen_t>(interface.size())) != 0)
      throw swarm::Error("--interface " + interface + ": cannot send from it: " + std::strerror(errno));
    const unsigned char no = 0;
    ::setsockopt(out.get(), IPPROTO_IP, IP_MULTICAST_LOOP, &no, sizeof no);

    std::vector<Datagram> originals;
    std::size_t next_slot = 0;
    long heard = 0, heard_multicast = 0;
    std::array<std::uint8_t, 65536> buf{};
    auto drain = [&] {
      for (;;) {
        sockaddr_ll from{};
        socklen_t from_len = sizeof from;
        const ssize_t n =
            ::recvfrom(raw.get(), buf.data(), buf.size(), 0, reinterpret_cast<sockaddr*>(&from), &from_len);
        if (n <= 0) return;
        if (from.sll_pkttype == PACKET_OUTGOING) continue;  // our own forgeries
        Datagram d;
        if (!parse_udp(buf.data(), static_cast<std::size_t>(n), d)) continue;
        ++heard;
        if (target != "all" && is_spdp(d.bytes) != (target == "spdp")) continue;
        if (IN_MULTICAST(ntohl(d.to.sin_addr.s_addr))) ++heard_multicast;
        if (originals.size() < static_cast<std::size_t>(pool)) {
          originals.push_back(std::move(d));
        } else {
          originals[next_slot] = std::move(d);
          next_slot = (next_slot + 1) % originals.size();
        }
      }
    };
    const auto listen_end = std::chrono::steady_clock::now() + std::chrono::duration<double>(listen_s);
    while (originals.empty() && !swarm::cli::g_stop && std::chrono::steady_clock::now() < listen_end) {
      pollfd pfd{raw.get(), POLLIN, 0};
      ::poll(&pfd, 1, 100);
      drain();
    }
    if (originals.empty()) {
      std::printf("rtps_forge: heard no RTPS datagram on %s in %.1f s\n", interface.c_str(), listen_s);
      return swarm::cli::kExitFailed;
    }
    std::printf("rtps_forge: heard RTPS on %s, forging %d datagrams/s for %.1f s (originals: %s)\n", interface.c_str(),
                rate, duration_s, target.c_str());
    std::fflush(stdout);

    std::mt19937 rng(seed);
    long sent = 0, failed = 0, by_kind[3] = {0, 0, 0}, submessages = 0;
    std::string first_error;
    const long due = std::lround(rate * duration_s);
    const auto start = std::chrono::steady_clock::now();
    const auto period = std::chrono::duration<double>(1.0 / rate);
    while (sent + failed < due && !swarm::cli::g_stop) {
      drain();  // keep the pool current: forgeries of the newest traffic
      const auto& o = originals[rng() % originals.size()];
      std::vector<std::uint8_t> d = o.bytes;
      const int kind = static_cast<int>((sent + failed) % 3);
      if (kind == 0) {
        submessages += forge_sequence_numbers(d, rng);
      } else if (kind == 1) {
        const int flips = 1 + static_cast<int>(rng() % 4);
        for (int k = 0; k < flips && d.size() > kRtpsHeader; ++k)
          d[kRtpsHeader + rng() % (d.size() - kRtpsHeader)] ^= std::uint8_t(1 + rng() % 255);
      } else if (d.size() > kRtpsHeader + 1) {
        d.resize(kRtpsHeader + 1 + rng() % (d.size() - kRtpsHeader - 1));
      }
      const ssize_t n =
          ::sendto(out.get(), d.data(), d.size(), 0, reinterpret_cast<const sockaddr*>(&o.to), sizeof o.to);
      if (n == static_cast<ssize_t>(d.size())) {
        ++sent;
        ++by_kind[kind];
      } else {
        if (first_error.empty()) first_error = std::strerror(errno);
        ++failed;
      }
      const auto when =
          start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(period * (sent + failed));
      std::this_thread::sleep_until(when);  // the send rate (a traffic source, not a test's wait)
    }
    const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf(
        "rtps_forge: heard %ld RTPS datagrams (%ld multicast, pool %zu); sent %ld forgeries in %.1f s (seq %ld with "
        "%ld "
        "submessages moved, flip %ld, cut %ld), %ld failed%s%s\n",
        heard, heard_multicast, originals.size(), sent, took, by_kind[0], submessages, by_kind[1], by_kind[2], failed,
        failed ? ": " : "", first_error.c_str());
    return sent == due ? swarm::cli::kExitOk : swarm::cli::kExitFailed;
  });
}
