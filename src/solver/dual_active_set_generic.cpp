// Instantiation of the dual active-set core for one block shape (own translation unit, as the
// interior-point cores).
#include "dual_active_set_impl.hpp"

namespace mpcue::solver::detail {

std::unique_ptr<CoreBase> make_dual_active_set_core_generic(const LqProblemData& data,
                                                            int horizon) {
  return std::make_unique<DualActiveSetCore<Eigen::Dynamic, Eigen::Dynamic>>(data, horizon);
}

}  // namespace mpcue::solver::detail
