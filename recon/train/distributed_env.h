#pragma once
// Who this process is in a distributed training run, from the environment a launcher sets
// (torch-free, for `lfg4d train`). torchrun's RANK, WORLD_SIZE, LOCAL_RANK, MASTER_ADDR, MASTER_PORT
// win; else Slurm's SLURM_PROCID, SLURM_NTASKS, SLURM_LOCALID (with MASTER_ADDR and, optionally,
// MASTER_PORT exported by the job script); else one process. LFG_DIST_TIMEOUT_S bounds how long a
// rank waits for the others (rendezvous and every collective).
#include <cstdlib>
#include <functional>
#include <string>

namespace lfg::train {

struct DistributedEnv {
  int rank = 0, world_size = 1, local_rank = 0;
  std::string master_addr;  // rank 0 serves the c10d TCPStore here
  int master_port = 29500;
  int timeout_seconds = 600;

  bool active() const { return world_size > 1; }
  bool is_main() const { return rank == 0; }  // writes checkpoints, curves and the output
};

using GetEnv = std::function<const char*(const char*)>;

// Throws lfg::Error naming the variable when a value is not a whole number in range (RANK outside
// [0, WORLD_SIZE), a port outside 1..65535) or MASTER_ADDR is missing in a run of several processes.
DistributedEnv distributed_env(const GetEnv& get = [](const char* name) { return std::getenv(name); });

// The config's batch is the global one: rank r trains on items r, r + W, r + 2W, ... of every step's
// batch, so W processes take exactly the steps of one, and a run resumes with any world size.
// Throws lfg::Error when the batch does not split evenly over the ranks.
void check_batch_split(int batch, const DistributedEnv& env);

}  // namespace lfg::train
