#pragma once
// What `mpcue bound` prints and writes (docs/bound.md, docs/outputs.md).

#include <filesystem>
#include <ostream>

#include "mpcue/run/run_bound.hpp"

namespace mpcue {

/// bound.json text: the settings and, per target and channel, bound_rmse, nothing_rmse and
/// joint_rmse (the "bound" object of metrics.json without a run's figures).
[[nodiscard]] std::string bound_json(const RunBound& bound);
/// A table per target: channel, doing nothing, the bound, the joint motion; with_run adds the
/// run's RMSE in the linear model and the gap it closed.
void print_bound_table(std::ostream& os, const RunBound& bound, bool with_run);

}  // namespace mpcue
