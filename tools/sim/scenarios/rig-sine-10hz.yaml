# Example scenario: the linear controller on the test rig (Sec. 6), 1 mm sine at 10 Hz
# (Fig. 20), Table 4 sensors. Every key is optional; `isa-sim run --print-scenario` lists
# all of them with their defaults. Run: isa-sim run --scenario this.yaml --csv out.csv
sensors: table4                  # ideal | table4
duration_s: 0.5
plant:
  compliance_stiffness_N_m: 4.65e6   # plant only: the controller keeps its rigid nominal model
controller:
  kind: linear                   # smc | linear
  estimator:
    mass_adaptation_enabled: false   # as state_estimator.hpp prescribes for a compliant mount
demand:
  kind: sine                     # step | ramp | sine | stepped_sine
  amplitude_m: 0.001
  frequency_hz: 10
