#pragma once
// The processes of one data-parallel training run, joined by libtorch's c10d: a TCPStore served by
// rank 0 at the master address for the rendezvous, and a ProcessGroupGloo for the collectives
// (TCP; tensors on a GPU are staged through host memory, since this libtorch has no NCCL). Every
// collective is bounded by the timeout; a peer that exits breaks the connection and fails the
// collective at once. Failures are zsm::Error saying which rank, which collective and what Gloo
// said. The header is torch-free (at::Tensor declared only); the c10d code is in the .cpp.
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace at {
class Tensor;
}

namespace zsm {

struct DataParallelOptions {
  int world_size = 1;                    // processes in the run; 1: none is connected
  int rank = 0;                          // this process, 0 .. world_size - 1; rank 0 serves the store
  int local_rank = 0;                    // this process among those of its machine (its GPU with --device cuda)
  std::string master_addr = "127.0.0.1"; // where rank 0 serves the store
  int master_port = 29500;
  std::chrono::seconds timeout{300};     // joining, and each collective
};

class DataParallelGroup {
 public:
  // Joins the run (blocks until every rank has joined, at most the timeout). Error when the port
  // is taken, the master cannot be reached, or a rank does not join in time.
  static std::shared_ptr<DataParallelGroup> connect(const DataParallelOptions& options);
  ~DataParallelGroup();
  DataParallelGroup(const DataParallelGroup&) = delete;
  DataParallelGroup& operator=(const DataParallelGroup&) = delete;

  int rank() const;
  int world_size() const;
  int local_rank() const;
  // In place (the tensors of one dtype, reduced as one flat buffer): every rank ends with the
  // element-wise sum over the ranks. `what` names the
  // collective in errors ("gradients of step 12").
  void all_reduce_sum(std::vector<at::Tensor>& tensors, const std::string& what);
  // In place: every rank ends with rank 0's values.
  void broadcast_from_rank0(std::vector<at::Tensor>& tensors, const std::string& what);
  void barrier(const std::string& what);
  // Seconds spent in collectives since connect (waiting for slower ranks included).
  double communication_seconds() const;

 private:
  struct Impl;
  explicit DataParallelGroup(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace zsm
