// grid_trace.h (internal): grid boundary tracing in fixed-point coordinates.
#pragma once

#include <vector>

#include "exact.h"
#include "navcore/grid.h"

namespace navcore::detail {

/// Rings of the boundary between blocked and free cells, blocked on the left,
/// one vertex per turn. Lattice point (x, y) maps to origin + unit * (x, y).
/// `outside_blocked`: cells beyond the grid count as blocked.
std::vector<std::vector<IPoint>> trace_grid_rings(const GridMap& grid, bool outside_blocked, i64 unit,
                                                  IPoint origin);

}  // namespace navcore::detail
