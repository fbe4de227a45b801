// navcore/eigen.h: conversions between navcore::Vec2 and Eigen::Vector2d for
// engines and tools that use Eigen (FCL does).
#pragma once

#include <Eigen/Core>

#include "navcore/types.h"

namespace navcore {

inline Eigen::Vector2d to_eigen(Vec2 v) { return {v.x, v.y}; }
inline Vec2 from_eigen(const Eigen::Vector2d& v) { return {v.x(), v.y()}; }

}  // namespace navcore
