#include "isa/plant/parameters.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace isa::plant {

double GeometryParams::piston_area_m2() const {
  return std::numbers::pi / 4.0 * piston_diameter_m * piston_diameter_m;
}

double GeometryParams::annulus_area_m2() const {
  return piston_area_m2() - std::numbers::pi / 4.0 * rod_diameter_m * rod_diameter_m;
}

double GeometryParams::volume_1_m3(double y) const {
  return std::max(dead_volume_1_m3 + piston_area_m2() * y, 0.1 * dead_volume_1_m3);
}

double GeometryParams::volume_2_m3(double y) const {
  return std::max(dead_volume_2_m3 + annulus_area_m2() * (stroke_m - y), 0.1 * dead_volume_2_m3);
}

double FluidParams::flow_constant() const {
  return orifice_coefficient * std::sqrt(2.0 / density_kg_m3);  // Eq. (4)
}

PlantParams default_plant_params() {
  PlantParams params;
  for (LandParams* land : {&params.valve.land_b, &params.valve.land_c}) {
    land->area_gradient_m2_m *= kRetractionLandScale;
    land->saturation_area_m2 *= kRetractionLandScale;
  }
  return params;
}

}  // namespace isa::plant
