#pragma once
// Parametric household shapes shared by both procedural object sets (twin/object_generator.h,
// twin/wide_object_set.h): each takes its dimensions [m] and draws nothing at random, so either
// generator decides how its parameters are drawn.
#include <vector>

#include <Eigen/Core>

#include "twin/object_catalog.h"

namespace twinpick::twin {

// A rounded rectangle centred on the origin, counter-clockwise, 4 arc points per corner.
std::vector<Eigen::Vector2d> RoundedRectangle(double width_m, double depth_m, double corner_radius_m);

// A bowl: quarter-ellipse outer wall from the foot radius to the rim radius, the inner wall
// offset by the wall thickness down to a floor of the given thickness.
TriangleMesh BowlMesh(double foot_radius_m, double rim_radius_m, double height_m, double wall_m, double floor_m,
                      int segments);

// A mug: chamfered open cylinder plus a half-ring handle tube in the XZ plane (radius of the
// half ring, height of its centre, tube radius), both ends sunk 2 mm into the wall.
TriangleMesh MugMesh(double radius_m, double height_m, double wall_m, double floor_m, double chamfer_m,
                     double handle_radius_m, double handle_z_m, double tube_radius_m, int segments);

// A gable-top drink carton with the sealed fin on the ridge, standing upright (+Z).
TriangleMesh CartonMesh(double width_m, double depth_m, double body_height_m, double roof_height_m);

}  // namespace twinpick::twin
