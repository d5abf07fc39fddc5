#include "experiment/shards.h"

#include <stdexcept>
#include <string>

namespace qscope::experiment {

std::vector<int> ShardTasks(int num_tasks, const Shard& shard) {
  if (shard.count < 1 || shard.index < 1 || shard.index > shard.count) {
    throw std::invalid_argument("ShardTasks: part " + std::to_string(shard.index) + " of " +
                                std::to_string(shard.count) + " (need 1 <= K <= N)");
  }
  std::vector<int> out;
  for (int t = 0; t < num_tasks; ++t) {
    if (t % shard.count + 1 == shard.index) out.push_back(t);
  }
  return out;
}

}  // namespace qscope::experiment
