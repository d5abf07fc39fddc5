// A data set on disk: a directory with dataset.json (columns, seed, version) and one .npy per
// column, loadable with numpy.load.
#pragma once

#include <string>

#include "core/dataset.h"

namespace qscope {

// Writes the data set into `dir` (created if needed); every file is written atomically and
// dataset.json last, so a directory with dataset.json is complete.
void SaveDataset(const std::string& dir, const TransitionDataset& dataset);

// Loads and validates a data set directory. Throws StoreError naming the file and the problem.
TransitionDataset LoadDataset(const std::string& dir);

}  // namespace qscope
