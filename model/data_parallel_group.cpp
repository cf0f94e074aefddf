#include "model/data_parallel_group.h"

// ProcessGroupGloo.hpp declares its class only when the build has Gloo (Debian's libtorch does).
#ifndef USE_C10D_GLOO
#define USE_C10D_GLOO
#endif
#include <torch/csrc/distributed/c10d/ProcessGroupGloo.hpp>
#include <torch/csrc/distributed/c10d/TCPStore.hpp>
#include <torch/torch.h>

#include <cstdlib>
#include <limits>

#include "core/error.h"

namespace zsm {

namespace {

bool is_loopback(const std::string& addr) { return addr == "localhost" || addr.rfind("127.", 0) == 0 || addr == "::1"; }

// GLOO_SOCKET_IFNAME (as in PyTorch) names the interface; else loopback for a loopback master,
// else the address this machine's hostname resolves to.
std::shared_ptr<::gloo::transport::Device> gloo_device(const std::string& master_addr) {
  if (const char* ifname = std::getenv("GLOO_SOCKET_IFNAME"); ifname && *ifname)
    return c10d::ProcessGroupGloo::createDeviceForInterface(ifname);
  if (is_loopback(master_addr)) return c10d::ProcessGroupGloo::createDeviceForHostname("127.0.0.1");
  return c10d::ProcessGroupGloo::createDefaultDevice();
}

}  // namespace

struct DataParallelGroup::Impl {
  DataParallelOptions options;
  c10::intrusive_ptr<c10d::TCPStore> store;
  c10::intrusive_ptr<c10d::ProcessGroupGloo> group;
  double communication_seconds = 0;

  std::string who() const {
    return "data-parallel training, rank " + std::to_string(options.rank) + " of " + std::to_string(options.world_size);
  }

  template <typename Start>
  void run(const std::string& what, Start start) {
    const auto t0 = std::chrono::steady_clock::now();
    try {
      auto work = start();
      work->wait();
    } catch (const std::exception& e) {
      const std::string gloo = first_line(e.what());
      if (gloo.find("Timed out") != std::string::npos || gloo.find("timed out") != std::string::npos)
        throw Error(who() + ": " + what + " timed out after --dist-timeout " + std::to_string(options.timeout.count()) +
                    " s (another rank hung or is that much slower; see its own log): " + gloo);
      throw Error(who() + ": " + what + " failed: another rank exited or cannot be reached (see its own log): " + gloo);
    }
    communication_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

  static std::string first_line(const std::string& s) {  // c10 errors append a backtrace
    const auto nl = s.find('\n');
    return nl == std::string::npos ? s : s.substr(0, nl);
  }

  // Gloo's collectives take one tensor per device: the tensors (one dtype) go as one flat host
  // tensor (a GPU's through host memory: no NCCL in this libtorch), and the result is copied back.
  template <typename Collective>
  void flat_on_host(std::vector<at::Tensor>& tensors, Collective collective) {
    if (tensors.empty()) return;
    std::vector<at::Tensor> parts;
    for (const auto& t : tensors) parts.push_back(t.detach().to(torch::kCPU).reshape({-1}));
    std::vector<at::Tensor> flat{torch::cat(parts).contiguous()};
    collective(flat);
    torch::NoGradGuard no_grad;
    std::int64_t offset = 0;
    for (auto& t : tensors) {
      const auto n = t.numel();
      t.copy_(flat[0].slice(0, offset, offset + n).view(t.sizes()));
      offset += n;
    }
  }
};

DataParallelGroup::DataParallelGroup(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
DataParallelGroup::~DataParallelGroup() = default;

std::shared_ptr<DataParallelGroup> DataParallelGroup::connect(const DataParallelOptions& options) {
  if (options.world_size < 2) throw Error("data-parallel training needs a world size of at least 2 (1 trains without a group)");
  if (options.rank < 0 || options.rank >= options.world_size)
    throw Error("data-parallel training: rank " + std::to_string(options.rank) + " is not in 0.." + std::to_string(options.world_size - 1));
  if (options.master_port <= 0 || options.master_port > std::numeric_limits<std::uint16_t>::max())
    throw Error("data-parallel training: master port " + std::to_string(options.master_port) + " is not a TCP port");
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  const std::string master = options.master_addr + ":" + std::to_string(options.master_port);
  const auto timeout = std::chrono::duration_cast<std::chrono::milliseconds>(options.timeout);
  try {
    c10d::TCPStoreOptions store_options;
    store_options.port = static_cast<std::uint16_t>(options.master_port);
    store_options.isServer = options.rank == 0;
    store_options.numWorkers = static_cast<std::size_t>(options.world_size);
    store_options.waitWorkers = true;
    store_options.timeout = timeout;
    impl->store = c10::make_intrusive<c10d::TCPStore>(options.master_addr, store_options);
  } catch (const std::exception& e) {
    throw Error(impl->who() + ": " + (options.rank == 0 ? "cannot serve the rendezvous store at " : "cannot reach the rendezvous store at ") +
                master + " within " + std::to_string(options.timeout.count()) + " s (" +
                (options.rank == 0 ? "is the port taken? pass another --master-port; " : "is rank 0 running, and --master-addr right? ") +
                "do all ranks have the same --world-size?): " + Impl::first_line(e.what()));
  }
  try {
    auto gloo_options = c10d::ProcessGroupGloo::Options::create(timeout);
    gloo_options->devices.push_back(gloo_device(options.master_addr));
    gloo_options->threads = 1;
    impl->group = c10::make_intrusive<c10d::ProcessGroupGloo>(impl->store, options.rank, options.world_size, gloo_options);
  } catch (const std::exception& e) {
    throw Error(impl->who() + ": the ranks did not all connect through " + master + " within " + std::to_string(options.timeout.count()) +
                " s (a rank missing, or a firewall between the machines; GLOO_SOCKET_IFNAME picks the interface): " +
                Impl::first_line(e.what()));
  }
  return std::shared_ptr<DataParallelGroup>(new DataParallelGroup(std::move(impl)));
}

int DataParallelGroup::rank() const { return impl_->options.rank; }
int DataParallelGroup::world_size() const { return impl_->options.world_size; }
int DataParallelGroup::local_rank() const { return impl_->options.local_rank; }
double DataParallelGroup::communication_seconds() const { return impl_->communication_seconds; }

void DataParallelGroup::all_reduce_sum(std::vector<at::Tensor>& tensors, const std::string& what) {
  impl_->flat_on_host(tensors, [&](std::vector<at::Tensor>& host) {
    impl_->run(what, [&] { return impl_->group->allreduce(host, c10d::AllreduceOptions{}); });
  });
}

void DataParallelGroup::broadcast_from_rank0(std::vector<at::Tensor>& tensors, const std::string& what) {
  impl_->flat_on_host(tensors, [&](std::vector<at::Tensor>& host) {
    impl_->run(what, [&] { return impl_->group->broadcast(host, c10d::BroadcastOptions{}); });
  });
}

void DataParallelGroup::barrier(const std::string& what) {
  impl_->run(what, [&] { return impl_->group->barrier(c10d::BarrierOptions{}); });
}

}  // namespace zsm
