#include "recon/train/distributed_env.h"

#include <cerrno>
#include <climits>

#include "recon/error.h"

namespace lfg::train {
namespace {

// The variable's value as a whole number in [low, high], or `fallback` when it is unset.
int env_int(const GetEnv& get, const char* name, int fallback, long low, long high) {
  const char* text = get(name);
  if (!text) return fallback;
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(text, &end, 10);
  if (end == text || *end != '\0' || errno == ERANGE || v < low || v > high)
    throw Error(std::string("environment ") + name + "='" + printable_excerpt(text) + "': not a whole number in " +
                std::to_string(low) + ".." + std::to_string(high));
  return static_cast<int>(v);
}

}  // namespace

DistributedEnv distributed_env(const GetEnv& get) {
  DistributedEnv e;
  const bool torchrun = get("WORLD_SIZE") != nullptr;
  const bool slurm = !torchrun && get("SLURM_NTASKS") != nullptr;
  const char* world_var = torchrun ? "WORLD_SIZE" : "SLURM_NTASKS";
  const char* rank_var = torchrun ? "RANK" : "SLURM_PROCID";
  const char* local_var = torchrun ? "LOCAL_RANK" : "SLURM_LOCALID";
  if (!torchrun && !slurm) return e;
  e.world_size = env_int(get, world_var, 1, 1, 1 << 20);
  e.rank = env_int(get, rank_var, 0, 0, e.world_size - 1);
  if (e.world_size > 1 && !get(rank_var))
    throw Error(std::string("environment ") + world_var + "=" + std::to_string(e.world_size) + " but " + rank_var +
                " is not set");
  e.local_rank = env_int(get, local_var, e.rank, 0, INT_MAX);
  e.master_port = env_int(get, "MASTER_PORT", e.master_port, 1, 65535);
  e.timeout_seconds = env_int(get, "LFG_DIST_TIMEOUT_S", e.timeout_seconds, 1, 7 * 24 * 3600);
  if (const char* addr = get("MASTER_ADDR")) e.master_addr = addr;
  if (e.active() && e.master_addr.empty())
    throw Error(std::string("environment ") + world_var + "=" + std::to_string(e.world_size) +
                " but MASTER_ADDR (the host of rank 0) is not set");
  return e;
}

void check_batch_split(int batch, const DistributedEnv& env) {
  if (batch % env.world_size != 0)
    throw Error("the config's batch " + std::to_string(batch) + " (the global batch) does not split evenly over " +
                std::to_string(env.world_size) + " processes");
}

}  // namespace lfg::train
