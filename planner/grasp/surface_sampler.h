#pragma once
// Seeded surface points drawn uniformly by area over a triangle mesh.
#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "planner/grasp/mesh_bvh.h"

namespace twinpick::planner::grasp {

// A uniform double in [0, 1) from the top 53 raw bits (same sequence on every platform).
inline double Uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);
}

struct SurfacePoint {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  int triangle = -1;
};

// `count` points, triangle chosen by area, point uniform on the triangle. Empty for zero area.
std::vector<SurfacePoint> SampleSurfaceByArea(const TriangleBvh& mesh, int count,
                                              std::uint64_t seed);

}  // namespace twinpick::planner::grasp
