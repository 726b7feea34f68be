#pragma once
// The interior-point core, all parts (see riccati_core_data.hpp for the map). Included only by
// the instantiations riccati_core_{8x2,4x1,generic}.cpp.

#include "riccati_core_data.hpp"
#include "riccati_ipm.hpp"
#include "riccati_kkt.hpp"
#include "riccati_residuals.hpp"
#include "riccati_start.hpp"
