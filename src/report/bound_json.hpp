#pragma once
// The "bound" object of metrics.json and bound.json (docs/outputs.md), private to report/.

#include <nlohmann/json.hpp>

#include "mpcue/run/run_bound.hpp"

namespace mpcue::detail {

/// with_run: a run was measured against the bound (run_rmse, gap_closed); else the bound alone.
nlohmann::ordered_json bound_object(const RunBound& bound, bool with_run);

}  // namespace mpcue::detail
