#pragma once
// A depth-camera noise model for the twin's sensor frames (issue 10, FACTS §9): what a real
// structured-light or active-stereo camera returns instead of the renderer's exact depth.
// Applied to a SensorFrame's depth (CV_32FC1, metres along the optical axis, 0 = no return)
// and its object mask (CV_16UC1 labels), seeded: the same (model, seed, frame) gives the same
// noisy frame. "none" leaves the frame untouched (unit tests); "kinect" and "d435" are the two
// documented models (docs/depth_noise.md: every parameter with its source).
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace twinpick::render {

struct DepthNoiseModel {
  std::string name = "none";
  // Axial noise: sigma_z(z) = axial_a_m + axial_b_per_m * (z - axial_z0_m)^2 [m], Gaussian,
  // multiplied by angle_gain(theta) for surfaces at angle theta to the optical axis
  // (1 below 60 deg, growing beyond: 1 + axial_angle_gain * (theta - 60 deg)^2 / (30 deg)^2).
  // theta from the exact depth's gradient (square pixels, principal point at the image centre,
  // as the twin's cameras; differences across an edge_jump_m step are not used).
  double axial_a_m = 0.0;
  double axial_b_per_m = 0.0;
  double axial_z0_m = 0.4;
  double axial_angle_gain = 0.0;
  // Lateral noise: each pixel takes the depth of a neighbour displaced by N(0, lateral_px) px
  // per axis, rounded to whole pixels (clamped to +-8 px and to the image).
  double lateral_px = 0.0;
  // Quantisation of disparity: disparity fx * baseline_m / z rounded to a multiple of
  // disparity_step_px (fx: the image's focal length), depth recomputed; either 0 = off. The
  // axial Gaussian's variance is reduced by the quantisation's step^2 / 12 so that the total
  // axial spread still equals sigma_z (the published fits include the quantisation).
  double baseline_m = 0.0;
  double disparity_step_px = 0.0;
  // Occlusion shadow: pixels of this view that the second view (projector or second imager,
  // baseline_m along +x_C, i.e. to the right in the image) cannot see are invalid; the band
  // lies left of a near object's edge. Needs baseline_m > 0.
  bool occlusion_shadow = false;
  // Invalid pixels: at depth discontinuities (a neighbour within edge_radius_px differs by
  // more than edge_jump_m) with probability edge_dropout, and at random with random_dropout.
  double edge_jump_m = 0.0;
  int edge_radius_px = 0;
  double edge_dropout = 0.0;
  double random_dropout = 0.0;
  // Flying pixels: a discontinuity pixel that is not dropped takes, with probability
  // flying_pixel, a depth uniformly between the nearest and farthest depth within
  // edge_radius_px (a mixed foreground/background return). edge_dropout + flying_pixel <= 1.
  double flying_pixel = 0.0;
  // Mask boundary error: each object's mask is eroded or dilated (chosen per object and seed)
  // by r in [1, mask_boundary_px] px; a dilation may bleed onto a touching neighbour, an
  // erosion never removes an object entirely. 0 = off.
  int mask_boundary_px = 0;

  bool IsNone() const { return name == "none"; }
};

// The models by name: "none", "kinect", "d435". Throws twinpick::InputError("--depth-noise",
// "model", "unknown '<name>'; use none, kinect or d435") otherwise.
DepthNoiseModel DepthNoiseByName(const std::string& name);
// The names DepthNoiseByName accepts, in that order.
const std::vector<std::string>& DepthNoiseNames();

// Applies the model in place to depth_m (CV_32FC1) and, when not empty, mask (CV_16UC1, same
// size). fx_px: the image's focal length (quantisation, shadow, surface angle). Throws
// twinpick::InputError("depth noise", field, ...) for other types or sizes, a negative or
// non-finite depth, fx_px outside (0, 1e5] or invalid model parameters, before changing
// anything. Deterministic in seed (std::mt19937_64 and the project's own draws, no
// std::*_distribution, whose algorithms differ between standard libraries). A model with
// IsNone() returns at once. Thread-safe (per-thread scratch images, kept between calls).
// Order of the steps: docs/depth_noise.md.
void ApplyDepthNoise(const DepthNoiseModel& model, std::uint64_t seed, double fx_px, cv::Mat* depth_m, cv::Mat* mask);

}  // namespace twinpick::render
