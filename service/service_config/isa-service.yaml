# isa-service configuration. All SI. Every key is required; unknown keys are errors; every
# problem is reported at once, naming the key, the value and what is allowed.
# Loaded by isa::service::load_service_config (service/service_config/include/isa/service/
# service_config.hpp), which documents each field and its range.

dds:
  domain_id: 0                    # 0..232; the network config comes from CYCLONEDDS_URI
  publish_v1: true                # also the frozen isa/v1 topics beside isa/v2 (false: v2 only)

rt:
  period_s: 100.0e-6              # loop period: 10 kHz
  telemetry_decimation: 10        # telemetry every 10th cycle: 1 kHz
  priority: 80                    # SCHED_FIFO priority (0: none); warn and carry on if refused
  cpu: -1                         # pin the RT thread to this CPU (-1: no pinning)
  lock_memory: true               # mlockall; warn and carry on if refused
  max_consecutive_late_cycles: 0  # late wake-ups in a row that make an rt_overrun fault; 0: off.
                                  # Off here: with catch_up the simulated plant keeps exact time, so
                                  # a loaded host delays the loop but does not harm the control.
                                  # A hardware backend wants it on (e.g. 10).
  max_stall_s: 0.01               # a loop stall (a wake-up >= 1 ms late) longer than this is
                                  # an rt_overrun fault on a hardware backend (keep it at or
                                  # below the device's own watchdog); the simulated plant waits
                                  # for the loop, so there a stall is only counted. 1e-3..1
  late_policy: catch_up           # catch_up (plant time exact) | skip (one longer step)

actuators:
  - id: 1                         # the DDS key actuator_id, unique in the domain, >= 1
    name: rig                     # 1..32 of A-Z a-z 0-9 _ . -
    backend: simulated            # simulated | hardware
    plant_parameters: default     # a plant parameter file, relative to this file, or
                                  # "default" ($ISA_PLANT_PARAMS, else the installed copy)
    safe_state: hold              # in FAULT: hold | valve_null | retract
    tuning:
      controller: sliding_mode    # sliding_mode | linear (switchable in DISABLED or HOLD)
      demand_source: constrained_trajectory  # raw | linear_filter | constrained_trajectory
      lambda_max_rad_s: 314.1592653589793    # 2 pi 50 Hz: a tuning request beyond it needs
                                             # allow_beyond_lambda_max (v2), then Status
                                             # warns; interim, until a stability envelope
      smc:
        lambda_rad_s: 282.7433388230814      # 2 pi 45 Hz, the one tuning knob
        eta_m_s3: 500.0
        gain_bound: 1.48
        g_factor: 0.32
        inversion: piecewise              # piecewise (the paper's six regions, Eq. 36) | exact
                                          # (Eq. 35 solved; switchable at any time, bumpless)
      linear:
        damping_ratio: 0.7
        phase_margin_rad: 1.0471975511965976  # 60 deg
        dual_gain_compensation: true
        incremental_velocity_gain: false      # Kv: false = Eq. 39 v(x_b)/x_b, true = slope over [x_t, x_b]
    soft_limits:                  # positions from the retracted end stop, inside the stroke
      min_position_m: 0.005
      max_position_m: 0.095
    supervision:
      setpoint_timeout_s: 0.05            # ACTIVE without setpoints this long: STOPPING -> HOLD
      following_error_limit_m: 0.005      # |demand - position| beyond this ...
      following_error_time_s: 0.05        # ... this long: following_error fault
      min_supply_pressure_Pa: 50.0e5      # supply below this ...
      supply_pressure_loss_time_s: 0.02   # ... this long: supply_pressure_loss fault
      stop_deceleration_m_s2: 2.0         # HOLD command, setpoint timeout
      quick_stop_deceleration_m_s2: 20.0  # QUICK_STOP command
      retract_spool_fraction: 0.05        # retract safe state: spool opening / spool range
      sensor_implausible_time_s: 0.01     # a reading beyond its sensor's range this long
                                          # (0: at once): that sensor's fault
      sensor_stuck_time_s: 0.05           # a reading bit-identical this long while the valve
                                          # is driven (0: off): that sensor's fault
      sensor_stuck_excitation_fraction: 0.1  # "driven": the spool command moved by this
                                          # fraction of the spool range since the reading
                                          # last changed, supply pressure up
      position_stale_time_s: 0.005        # no new encoder sample this long (0: off; at least
                                          # two encoder periods): position_sensor fault
      hard_stroke_margin_m: 0.002         # estimated position this far outside [0, stroke]:
                                          # hard_stroke_limit fault
    backend_link:                         # the loop's check of the backend's frames
      max_missed_frames: 10               # device frame periods in a row without a fresh
                                          # frame: backend_link fault (10 at 10 kHz: 1 ms)
