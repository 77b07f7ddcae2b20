// The floating-hand reverse process and the default weights path (torch-free: they use only the
// GraspNetworks interface; see grasp_networks.h).
#include "planner/learning/grasp_networks.h"

#include "twin/data_paths.h"

namespace twinpick::planner::learning {

std::vector<Eigen::Isometry3d> SampleGraspPoses(const GraspNetworks& nets, const DetectorVolumes& volumes, int count,
                                                int grs_bin, std::mt19937_64& rng) {
  // K reverse steps from the step-K distribution, each applied for dt = 1.
  std::vector<Eigen::Isometry3d> X = nets.SampleInitialPoses(volumes, count, rng);
  for (int k = kDiffusionSteps; k >= 1; --k) {
    const std::vector<Vector6d> V = nets.DenoisingTwists(volumes, X, k, grs_bin, &rng);
    for (size_t i = 0; i < X.size(); ++i) X[i] = ApplyTwist(X[i], V[i], 1.0);
  }
  return X;
}

std::string DefaultWeightsPath() { return twin::AssetsDir() + "/models/grasp_networks.pt"; }

}  // namespace twinpick::planner::learning
