// The controllers' own copy of the actuator model: nominal parameters only (77 kg, nominal
// bulk modulus, nominal lands), never the plant's true state. Built once at configuration
// time from a plant parameter set; everything here is RT-safe and allocation-free.
#pragma once

#include "isa/plant/parameters.hpp"
#include "isa/plant/spool_land.hpp"

namespace isa::control {

class NominalModel {
 public:
  explicit NominalModel(const plant::PlantParams& nominal);

  const plant::PlantParams& params() const { return params_; }
  double mass_kg() const { return params_.load.mass_kg; }
  double bulk_modulus_Pa() const { return params_.fluid.bulk_modulus_Pa; }
  double piston_area_m2() const { return area_1_; }
  double annulus_area_m2() const { return area_2_; }
  double stroke_m() const { return params_.geometry.stroke_m; }
  double spool_range_m() const { return params_.valve.spool_range_m; }

  double volume_1_m3(double y) const { return params_.geometry.volume_1_m3(y); }
  double volume_2_m3(double y) const { return params_.geometry.volume_2_m3(y); }
  // Hydraulic stiffness term beta/m (A1^2/V1 + A2^2/V2) [1/s^2]: g(x) = this * velocity.
  double stiffness_over_mass_1_s2(double y) const;

  const plant::SpoolLand& land_a() const { return land_a_; }
  const plant::SpoolLand& land_b() const { return land_b_; }
  const plant::SpoolLand& land_c() const { return land_c_; }
  const plant::SpoolLand& land_d() const { return land_d_; }
  double flow_constant() const { return kv_; }

 private:
  plant::PlantParams params_;
  plant::SpoolLand land_a_, land_b_, land_c_, land_d_;
  double area_1_, area_2_, kv_;
};

}  // namespace isa::control
