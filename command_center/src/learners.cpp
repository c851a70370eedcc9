#include "swarm/cc/learners.hpp"

#include <cstring>
#include <torch/csrc/distributed/c10d/ProcessGroupGloo.hpp>
#include <torch/csrc/distributed/c10d/TCPStore.hpp>

#include "swarm/cc/distributed.hpp"
#include "swarm/core/error.hpp"
#include "swarm/msg/type_support.hpp"
#include "torch_errors.hpp"

namespace swarm::cc {
namespace {

void put_u64(std::string& out, std::uint64_t v) { out.append(reinterpret_cast<const char*>(&v), sizeof v); }
std::uint64_t get_u64(const std::string& in, std::size_t& at) {
  if (at + 8 > in.size()) throw Error("learners: a rollout from rank 0 ends early");
  std::uint64_t v;
  std::memcpy(&v, in.data() + at, 8);
  at += 8;
  return v;
}

}  // namespace

struct LearnerGroup::Impl {
  c10::intrusive_ptr<c10d::Store> store;
  c10::intrusive_ptr<c10d::ProcessGroupGloo> group;
  int rank = 0, size = 1;
};

LearnerGroup::LearnerGroup(const LearnerGroupOptions& o) : impl_(std::make_unique<Impl>()) {
  impl_->rank = o.rank;
  impl_->size = o.size;
  const auto timeout = std::chrono::milliseconds(static_cast<std::int64_t>(o.timeout_s * 1000));
  guarded("learners", "join the group", [&] {
    c10d::TCPStoreOptions so;
    so.port = static_cast<std::uint16_t>(o.store_port);
    so.isServer = o.rank == 0;
    so.numWorkers = static_cast<std::size_t>(o.size);
    so.timeout = timeout;
    impl_->store = c10::make_intrusive<c10d::TCPStore>(o.store_host, so);
    auto go = c10d::ProcessGroupGloo::Options::create();
    go->devices.push_back(c10d::ProcessGroupGloo::createDeviceForInterface(o.interface));
    go->timeout = timeout;
    impl_->group = c10::make_intrusive<c10d::ProcessGroupGloo>(impl_->store, o.rank, o.size, go);
    return 0;
  });
}

LearnerGroup::~LearnerGroup() = default;
int LearnerGroup::rank() const { return impl_->rank; }
int LearnerGroup::size() const { return impl_->size; }

void LearnerGroup::allreduce(std::vector<torch::Tensor>& tensors) {
  if (tensors.empty()) return;
  // One flat buffer (Gloo's allreduce takes same-shaped tensors, one per device), summed, copied back.
  std::vector<torch::Tensor> flat;
  for (const auto& t : tensors) flat.push_back(t.reshape({-1}));
  std::vector<torch::Tensor> buffer{torch::cat(flat)};
  guarded("learners", "sum the gradients", [&] {
    impl_->group->allreduce(buffer)->wait();
    return 0;
  });
  std::int64_t at = 0;
  for (auto& t : tensors) {
    const auto n = t.numel();
    t.copy_(buffer[0].narrow(0, at, n).view_as(t));
    at += n;
  }
}

std::string LearnerGroup::broadcast(const std::string& bytes) {
  return guarded("learners", "broadcast rank 0's data", [&] {
    auto n = torch::tensor({static_cast<std::int64_t>(impl_->rank == 0 ? bytes.size() : 0)}, torch::kInt64);
    std::vector<torch::Tensor> v{n};
    impl_->group->broadcast(v)->wait();
    const auto size = n.item<std::int64_t>();
    auto data = torch::empty({size}, torch::kUInt8);
    if (impl_->rank == 0 && size > 0) std::memcpy(data.data_ptr(), bytes.data(), bytes.size());
    std::vector<torch::Tensor> d{data};
    if (size > 0) impl_->group->broadcast(d)->wait();
    return std::string(static_cast<const char*>(data.data_ptr()), static_cast<std::size_t>(size));
  });
}

std::string encode_rollout(const EpisodeRollout& r) {
  std::string out;
  put_u64(out, static_cast<std::uint64_t>(r.stats.decisions));
  put_u64(out, static_cast<std::uint64_t>(r.stats.forwards));
  double ms = r.stats.inference_ms;
  out.append(reinterpret_cast<const char*>(&ms), sizeof ms);
  put_u64(out, r.matches.size());
  std::vector<std::uint8_t> cdr;
  const auto& ts = msg::type_support<msg::Trajectory>();
  for (const auto& m : r.matches) {
    auto parts = to_messages(m);
    put_u64(out, parts.size());
    for (const auto& p : parts) {
      if (auto e = ts.encode(&p, cdr); !e.empty()) throw Error("learners: cannot encode a trajectory: " + e);
      put_u64(out, cdr.size());
      out.append(reinterpret_cast<const char*>(cdr.data()), cdr.size());
    }
  }
  return out;
}

EpisodeRollout decode_rollout(const std::string& in) {
  EpisodeRollout r;
  std::size_t at = 0;
  r.stats.decisions = static_cast<std::int64_t>(get_u64(in, at));
  r.stats.forwards = static_cast<std::int64_t>(get_u64(in, at));
  if (at + sizeof(double) > in.size()) throw Error("learners: a rollout from rank 0 ends early");
  std::memcpy(&r.stats.inference_ms, in.data() + at, sizeof(double));
  at += sizeof(double);
  const auto matches = get_u64(in, at);
  const auto& ts = msg::type_support<msg::Trajectory>();
  for (std::uint64_t k = 0; k < matches; ++k) {
    std::vector<msg::Trajectory> parts(get_u64(in, at));
    for (auto& p : parts) {
      const auto n = get_u64(in, at);
      if (at + n > in.size()) throw Error("learners: a rollout from rank 0 ends early");
      const std::span<const std::uint8_t> bytes(reinterpret_cast<const std::uint8_t*>(in.data() + at), n);
      if (auto e = ts.decode(bytes, &p); !e.empty())
        throw Error("learners: a trajectory from rank 0 does not decode: " + e);
      at += n;
    }
    r.matches.push_back(from_messages(std::move(parts)));
  }
  return r;
}

}  // namespace swarm::cc
