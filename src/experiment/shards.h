// Splitting a job's task list into disjoint parts that separate machines run alone
// (`--shard K/N`); `qscope merge` joins their outputs.
#pragma once

#include <vector>

namespace qscope::experiment {

// Part `index` (1-based) of `count`: task t belongs to part t % count + 1.
struct Shard {
  int index = 1;
  int count = 1;
};

// The tasks of `shard` among tasks 0 .. num_tasks - 1, in order. Throws std::invalid_argument
// unless 1 <= index <= count.
std::vector<int> ShardTasks(int num_tasks, const Shard& shard);

}  // namespace qscope::experiment
