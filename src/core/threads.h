// How many workers a parallel step runs with.
#pragma once

#include <algorithm>

#include <tbb/task_arena.h>

namespace subdisp {

// `requested` (0 = all), at most what the machine runs at once: TBB cannot
// give an arena more (it prints a two-line warning to stderr and runs with
// fewer), and the results never depend on the count.
inline int workerThreads(int requested) {
    const int all = tbb::this_task_arena::max_concurrency();
    return requested > 0 ? std::min(requested, all) : all;
}

}  // namespace subdisp
