// Basic value types shared by the whole engine. Units: SPEC.md §1 (a = eta = rho = 1).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

namespace densus {

using Vec3 = Eigen::Vector3d;
using Vec3i = Eigen::Vector3i;
// Row-major so that a std::vector<Mat3> is laid out as numpy's [N, 3, 3] with [a, b] = M(a, b).
using Mat3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
using Index = std::int64_t;

// Below this many particles the per-step loops run on one thread (threading costs more).
inline constexpr Index kMinParallel = 1000;

inline constexpr double pi = 3.14159265358979323846;

}  // namespace densus
