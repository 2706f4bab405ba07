#include "isa/control/nominal_model.hpp"

namespace isa::control {

NominalModel::NominalModel(const plant::PlantParams& nominal)
    : params_(nominal),
      land_a_(nominal.valve.land_a),
      land_b_(nominal.valve.land_b),
      land_c_(nominal.valve.land_c),
      land_d_(nominal.valve.land_d),
      area_1_(nominal.geometry.piston_area_m2()),
      area_2_(nominal.geometry.annulus_area_m2()),
      kv_(nominal.fluid.flow_constant()) {}

double NominalModel::stiffness_over_mass_1_s2(double y) const {
  return bulk_modulus_Pa() / mass_kg() *
         (area_1_ * area_1_ / volume_1_m3(y) + area_2_ * area_2_ / volume_2_m3(y));
}

}  // namespace isa::control
