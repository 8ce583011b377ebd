# ForceBot rig description: the paper's rig (seed/forcebot-paper.tex, sections 2 and 6), the input to
# sizing (`tools/forcebot size` reads it, picks the drivetrain and writes out/sizing/profile.yaml) and a
# valid rig profile in its own right (control/profile loads and validates it; keys = rig_profile.hpp).
# Units are in every key. `<key>_source` / `<key>_verified` beside a value: where the number comes from and
# whether a primary source we read (the paper, a datasheet) states it. verified: false = estimated, derived
# or recalled; see data/rig/SOURCES.md for the component-by-component mass estimates and the reasoning.
# Numbers without a note are settings (thresholds, margins), not facts about the rig.

name: "forcebot"
generated_by: "hand-written: data/rig/forcebot.yaml (the paper's rig, sizing input)"
design_user_mass_kg: 90
design_user_mass_kg_source: "paper sec 2.1: simulated load of a 90 kg user"
design_user_mass_kg_verified: true

workspace:
  x_range_m: 1.0
  x_range_m_source: "paper sec 2.1: 1 m horizontal range of motion"
  x_range_m_verified: true
  z_range_m: 0.5
  z_range_m_source: "paper sec 2.1: 0.5 m vertical range of motion"
  z_range_m_verified: true
  x_center_m: 0.0                  # rig x = 0 at the middle of the X travel
  ground_z_m: 0.1                  # flat virtual ground 0.1 m above the lowest Z position (room for slopes down)
  margin_m: 0.02

axes:
  x:
    drivetrain:
      motor: "omron_r88m_1l2k030t"
      motor_source: "paper sec 2.2: Omron R88M-1L2K030TS2 on all four axes"
      motor_verified: true
      motor_rated_torque_Nm: 6.37
      motor_rated_torque_Nm_source: "paper sec 2.2: '6.37 Nm rated torque' (quoting the Omron datasheet)"
      motor_rated_torque_Nm_verified: true
      motor_peak_torque_Nm: 19.1
      motor_peak_torque_Nm_source: "paper sec 2.2: 19.1 N m momentary maximum"
      motor_peak_torque_Nm_verified: true
      motor_max_speed_rpm: 5000
      motor_max_speed_rpm_source: "inferred from paper Table 1: 1667 rpm after 3:1 and 500 rpm after 10:1 imply 5000 rpm at the motor; the paper never states 5000 rpm and the Omron datasheet was not read"
      motor_max_speed_rpm_verified: false
      motor_rated_speed_rpm: 3000
      motor_rated_speed_rpm_source: "paper sec 2.2: nominal 3000 rpm"
      motor_rated_speed_rpm_verified: true
      motor_inertia_kgm2: 3.19e-4
      motor_inertia_kgm2_source: "Omron 1S datasheet not found by search; the Yaskawa SGMSH-20A of identical rating (2 kW, 6.36/19.1 N m, 3000/5000 rpm) lists 3.19e-4; as data/catalog/motors.yaml"
      motor_inertia_kgm2_verified: false
      motor_torque_constant_Nm_per_A: 0.56
      motor_torque_constant_Nm_per_A_source: "paper sec 2.2: 0.56 N m/A"
      motor_torque_constant_Nm_per_A_verified: true
      max_inertia_ratio: 10
      max_inertia_ratio_source: "estimate as data/catalog/motors.yaml: 10x, the Yaskawa guideline for this class; Omron 1S applicable load inertia not read"
      max_inertia_ratio_verified: false
      gearbox: "parker_pv90"
      gearbox_source: "paper sec 2.2: Parker PV90 on X (the figure caption says Omron)"
      gearbox_verified: true
      gear_ratio: 3
      gear_ratio_source: "paper sec 2.2 and Table 1: 3:1 on X"
      gear_ratio_verified: true
      gear_efficiency: 0.97
      gear_efficiency_source: "estimate as data/catalog/gearboxes.yaml parker_pv90 3:1: 1-stage planetary of the 90 mm class (Neugart NPT035 97 %); PV90 datasheet not found"
      gear_efficiency_verified: false
      gear_inertia_kgm2: 4.0e-4
      gear_inertia_kgm2_source: "estimate as data/catalog/gearboxes.yaml parker_pv90 3:1: Neugart NPT035 i=3, 4 kg cm^2 at the input (another 90 mm catalog lists 3.25); PV90 not found"
      gear_inertia_kgm2_verified: false
      travel_per_rev_m: 0.1288
      travel_per_rev_m_source: "derived from paper Table 1: 2 pi x 19.11 N m / 932.2 N (rated torque and force after gear); the simulated 24.1 N m / 1179 N gives 0.1284; the HMRB-18 catalogue page was not found"
      travel_per_rev_m_verified: false
      stage: "parker_hmrb18"
      stage_source: "paper sec 2.2: Parker HMRB-18 belt axis on X (its limits in data/catalog/linear_stages.yaml are unverified: catalogue not found)"
      stage_verified: true
      encoder_counts_per_rev: 8388608
      encoder_counts_per_rev_source: "paper sec 2.2: 23-bit absolute encoder (2^23 = 8388608 counts per revolution)"
      encoder_counts_per_rev_verified: true
    mechanics:
      moving_mass_kg: 28.3
      moving_mass_kg_source: "sum of component estimates in data/rig/SOURCES.md (HMRB-18 carriage, OSPE32-BHD body, Z motor + RX90, plates, cables, and everything Z carries)"
      moving_mass_kg_verified: false
      coulomb_friction_N: 50
      coulomb_friction_N_source: "estimate: belt actuator no-load torque ~1 N m at 0.129 m/rev (OSP-E25BV lists 1.2 N m at 160 mm/rev, Parker PDE2600PNUK p. 315, ~47 N) plus guide preload; HMRB-18 catalogue not found"
      coulomb_friction_N_verified: false
      viscous_friction_Ns_per_m: 20
      viscous_friction_Ns_per_m_source: "estimate: belt, seals and gearbox churning, ~20 N at 1 m/s"
      viscous_friction_Ns_per_m_verified: false
    limits:
      min_m: -0.5
      min_m_source: "chosen placement: the paper (sec 2.1) gives a 1 m X range only; centring it on x = 0 is our convention"
      min_m_verified: false
      max_m: 0.5
      max_m_source: "chosen placement: the paper (sec 2.1) gives a 1 m X range only; centring it on x = 0 is our convention"
      max_m_verified: false
      soft_margin_m: 0.02
      max_speed_mps: 1.0
      max_speed_mps_source: "paper sec 6: actuator speed limited to 1000 mm/s"
      max_speed_mps_verified: true
      max_accel_mps2: 30
      max_accel_mps2_source: "setting (chosen, not a rig fact): covers the mocap peaks 26.75 (x) and 15.06 (z) m/s^2 of paper Table 1"
      max_accel_mps2_verified: false
    velocity_loop:
      gain: 1.0
      tau_s: 0.005
      tau_s_source: "assumption: ~30 Hz closed velocity loop with the load (motor alone: 0.5 ms mechanical time constant, paper sec 2.2); to be fitted (forcebot fit)"
      tau_s_verified: false
      delay_s: 0.003
      delay_s_source: "paper sec 6: at least three 1 ms communication cycles from force reading to encoder reading; 4-6 ms force-to-motion measured"
      delay_s_verified: false
      provenance: "default (not fitted)"
    admittance:
      # Fitted, not hand-tuned (the paper's 8 kg / 4 N s/m ring with a stiff, lightly damped leg: see fit.json).
      mass_kg: 2.18
      mass_kg_source: "forcebot fit admittance --profile data/rig/forcebot.yaml (2026-12-13, subject01 swing slowed 2.8x): least swing effort with 1-|pole| >= 5e-4, damping ratio >= 0.1 and 6 dB gain margin over the whole user box (paper 8/4: unstable at 8000 N/m, 20 N s/m)"
      mass_kg_verified: false
      damping_Ns_per_m: 56.5
      damping_Ns_per_m_source: "forcebot fit admittance (as mass_kg): the stiff-leg corner needs c_v ~ k T_delay; the swing feed-forward (walking.swing_feedforward_gain) takes the damping's cost off the user"
      damping_Ns_per_m_verified: false
      transition_mass_kg: 0             # phase-scheduled gains off
      transition_damping_Ns_per_m: 0
      transition_window_s: 0
      discretisation: "zoh"
      provenance: "fit admittance 2026-12-13 on this profile's plant and user box (paper's hand-tuned 8 kg / 4 N s/m replaced)"
  z:
    drivetrain:
      motor: "omron_r88m_1l2k030t"
      motor_source: "paper sec 2.2: Omron R88M-1L2K030TS2 on all four axes"
      motor_verified: true
      motor_rated_torque_Nm: 6.37
      motor_rated_torque_Nm_source: "paper sec 2.2: '6.37 Nm rated torque' (quoting the Omron datasheet)"
      motor_rated_torque_Nm_verified: true
      motor_peak_torque_Nm: 19.1
      motor_peak_torque_Nm_source: "paper sec 2.2: 19.1 N m momentary maximum"
      motor_peak_torque_Nm_verified: true
      motor_max_speed_rpm: 5000
      motor_max_speed_rpm_source: "inferred from paper Table 1: 1667 rpm after 3:1 and 500 rpm after 10:1 imply 5000 rpm at the motor; the paper never states 5000 rpm and the Omron datasheet was not read"
      motor_max_speed_rpm_verified: false
      motor_rated_speed_rpm: 3000
      motor_rated_speed_rpm_source: "paper sec 2.2: nominal 3000 rpm"
      motor_rated_speed_rpm_verified: true
      motor_inertia_kgm2: 3.19e-4
      motor_inertia_kgm2_source: "Omron 1S datasheet not found by search; the Yaskawa SGMSH-20A of identical rating (2 kW, 6.36/19.1 N m, 3000/5000 rpm) lists 3.19e-4; as data/catalog/motors.yaml"
      motor_inertia_kgm2_verified: false
      motor_torque_constant_Nm_per_A: 0.56
      motor_torque_constant_Nm_per_A_source: "paper sec 2.2: 0.56 N m/A"
      motor_torque_constant_Nm_per_A_verified: true
      max_inertia_ratio: 10
      max_inertia_ratio_source: "estimate as data/catalog/motors.yaml: 10x, the Yaskawa guideline for this class; Omron 1S applicable load inertia not read"
      max_inertia_ratio_verified: false
      gearbox: "parker_rx90"
      gearbox_source: "paper sec 2.2: Parker RX90 on Z (the figure caption says Omron)"
      gearbox_verified: true
      gear_ratio: 10
      gear_ratio_source: "paper sec 2.2 and Table 1: 10:1 on Z"
      gear_ratio_verified: true
      gear_efficiency: 0.94
      gear_efficiency_source: "estimate as data/catalog/gearboxes.yaml parker_rx90 10:1: 97 % planetary stage x ~97 % right-angle mesh; RX90 datasheet not found"
      gear_efficiency_verified: false
      gear_inertia_kgm2: 2.55e-4
      gear_inertia_kgm2_source: "estimate as data/catalog/gearboxes.yaml parker_rx90 10:1: 1.5 x Neugart NPT035 i=10 (1.7 kg cm^2); RX90 not found"
      gear_inertia_kgm2_verified: false
      travel_per_rev_m: 0.240
      travel_per_rev_m_source: "Parker catalogue PDE2600PNUK p. 310, table T1: OSP-E32BHD linear motion per drive-shaft revolution 240 mm (paper Table 1 gives 0.2388 as 2 pi x 63.7 N m / 1676.3 N)"
      travel_per_rev_m_verified: true
      stage: "parker_ospe32_bhd"
      stage_source: "paper sec 2.2: Parker OSP-E32BHD belt axis on Z; its limits in data/catalog/linear_stages.yaml (PDE2600PNUK p. 310)"
      stage_verified: true
      encoder_counts_per_rev: 8388608
      encoder_counts_per_rev_source: "paper sec 2.2: 23-bit absolute encoder (2^23 = 8388608 counts per revolution)"
      encoder_counts_per_rev_verified: true
    mechanics:
      moving_mass_kg: 5.4
      moving_mass_kg_source: "sum of component estimates in data/rig/SOURCES.md (OSPE32-BHD carriage, 40x40 support frame, PLA platform, ATI Mini58 + plates, rubber layer, sensor board)"
      moving_mass_kg_verified: false
      coulomb_friction_N: 57.6
      coulomb_friction_N_source: "derived: OSP-E32BHD no-load torque 2.2 N m at 0.240 m/rev (Parker PDE2600PNUK p. 310, table T1), 2 pi x 2.2 / 0.240 = 57.6 N; guide preload of the rig and the gearbox's own drag not included"
      coulomb_friction_N_verified: false
      viscous_friction_Ns_per_m: 15
      viscous_friction_Ns_per_m_source: "estimate: belt, seals and gearbox churning, ~15 N at 1 m/s"
      viscous_friction_Ns_per_m_verified: false
    limits:
      min_m: 0.0
      min_m_source: "chosen placement: the paper (sec 2.1) gives a 0.5 m Z range only; z = 0 at the lowest position is our convention"
      min_m_verified: false
      max_m: 0.5
      max_m_source: "chosen placement: the paper (sec 2.1) gives a 0.5 m Z range only; z = 0 at the lowest position is our convention"
      max_m_verified: false
      soft_margin_m: 0.02
      max_speed_mps: 1.0
      max_speed_mps_source: "paper sec 6: actuator speed limited to 1000 mm/s"
      max_speed_mps_verified: true
      max_accel_mps2: 30
      max_accel_mps2_source: "setting (chosen, not a rig fact): covers the mocap peaks 26.75 (x) and 15.06 (z) m/s^2 of paper Table 1"
      max_accel_mps2_verified: false
    velocity_loop:
      gain: 1.0
      tau_s: 0.005
      tau_s_source: "assumption: ~30 Hz closed velocity loop with the load (motor alone: 0.5 ms mechanical time constant, paper sec 2.2); to be fitted (forcebot fit)"
      tau_s_verified: false
      delay_s: 0.003
      delay_s_source: "paper sec 6: at least three 1 ms communication cycles from force reading to encoder reading; 4-6 ms force-to-motion measured"
      delay_s_verified: false
      provenance: "default (not fitted)"
    admittance:
      mass_kg: 2.18
      mass_kg_source: "forcebot fit admittance --profile data/rig/forcebot.yaml (2026-12-13, subject01 swing slowed 2.8x): least swing effort with 1-|pole| >= 5e-4, damping ratio >= 0.1 and 6 dB gain margin over the whole user box (paper 8/4: unstable at 8000 N/m, 20 N s/m)"
      mass_kg_verified: false
      damping_Ns_per_m: 56.5
      damping_Ns_per_m_source: "forcebot fit admittance (as mass_kg): the stiff-leg corner needs c_v ~ k T_delay; the swing feed-forward (walking.swing_feedforward_gain) takes the damping's cost off the user"
      damping_Ns_per_m_verified: false
      transition_mass_kg: 0
      transition_damping_Ns_per_m: 0
      transition_window_s: 0
      discretisation: "zoh"
      provenance: "fit admittance 2026-12-13 on this profile's plant and user box (paper's hand-tuned 8 kg / 4 N s/m replaced)"

control:
  period_s: 0.001
  period_s_source: "paper sec 3: 1000 Hz soft real time"
  period_s_verified: true

walking:
  speed_mode: "fixed"
  speed_mps: 0.4
  speed_mps_source: "paper sec 6: constant 400 mm/s in the flat-ground measurements"
  speed_mps_verified: true
  max_speed_mps: 0.5
  max_speed_mps_source: "paper sec 6: walking speed limited to 500 mm/s"
  max_speed_mps_verified: true
  user_mass_kg: 70
  user_mass_kg_source: "assumption: lumped mass of the dynamic speed estimator (a = f_x / m), an adult; to be tuned"
  user_mass_kg_verified: false
  speed_bias_deadband_N: 5.0       # settings of the walking algorithm (thresholds, debounce)
  speed_leak_per_s: 0.0
  swing_lift_force_N: 30.0
  stance_load_force_N: 60.0
  debounce_s: 0.02
  ground_contact_tolerance_m: 0.005
  toe_off_unload_force_N: 50.0
  toe_off_unload_force_N_source: "design choice: the real GRF never pulls up, so the paper's pull rule toe-offs late; 50 N of load left (of ~880 N) starts swing (forcebot replay: phase agreement 0.98 vs 0.97)"
  toe_off_unload_force_N_verified: false
  push_off_assist_vx_mps: 0.0      # push-off assist (window 0: off)
  push_off_assist_vz_mps: 0.0
  push_off_assist_window_s: 0.0
  swing_feedforward_gain: 1.0
  swing_feedforward_gain_source: "design choice (control/core/walking.hpp): the swing admittance's damping acts relative to the swing the last step implies; forcebot replay --time-scale 2.8: steady swing force p95 x 32 N (off: 52 N)"
  swing_feedforward_gain_verified: false

safety:
  max_actuator_speed_mps: 1.0
  max_actuator_speed_mps_source: "paper sec 6: maximum actuator speed 1000 mm/s"
  max_actuator_speed_mps_verified: true
  max_walking_speed_mps: 0.5
  max_walking_speed_mps_source: "paper sec 6: maximum walking speed 500 mm/s"
  max_walking_speed_mps_verified: true
  stop_decel_mps2: 5.0             # setting: braking distance from 1 m/s = 0.1 m
  estop_heartbeat_period_s: 0.1
  estop_heartbeat_period_s_source: "paper sec 2.4: wireless E-stop, two ESP32 with a 10 Hz heartbeat"
  estop_heartbeat_period_s_verified: true
  estop_missed_periods: 2          # setting: heartbeat lost for more than 2 periods -> stop
  sensor_timeout_s: 0.005          # setting: 5 missed 1 kHz readings
  sensor_max_force_N: 2000
  sensor_max_force_N_source: "setting below the ATI Mini58 range (Fx/Fy ~2800 N, recalled) and above a 90 kg user's ~1.3 kN single-foot peak"
  sensor_max_force_N_verified: false
  command_timeout_s: 0.01
  vr_heartbeat_timeout_s: 0.3
  vr_heartbeat_timeout_s_source: "assumption: three missed 10 Hz heartbeats of the VR side (forcebot-vr/1 heartbeat); the E-stop's rule of more than 2 periods plus one for a network hop"
  vr_heartbeat_timeout_s_verified: false

sensor:
  stiffness_N_per_m: 2.0e5
  stiffness_N_per_m_source: "estimate: soft damping layer under the PLA base (paper sec 2.3), ~4.5 mm under 90 kg; not measured"
  stiffness_N_per_m_verified: false
  damping_Ns_per_m: 500
  damping_Ns_per_m_source: "estimate: damping ratio ~0.3-0.5 of the layer with the platform mass; not measured"
  damping_Ns_per_m_verified: false
  noise_N: 0.5
  noise_N_source: "estimate: ATI Mini58 class resolution and strain-gauge noise; not measured"
  noise_N_verified: false
  quantisation_N: 0.05
  quantisation_N_source: "estimate: CAN F/T counts-per-force of the Mini58 class; not checked"
  quantisation_N_verified: false
  latency_cycles: 1                # one 1 kHz cycle from the sensor to the law

user:
  mass_kg: 90
  mass_kg_source: "paper sec 2.1: the 90 kg design user"
  mass_kg_verified: true
  leg_stiffness_N_per_m: 2000
  leg_stiffness_N_per_m_source: "assumption: swing-leg endpoint stiffness order of magnitude; not measured"
  leg_stiffness_N_per_m_verified: false
  leg_damping_Ns_per_m: 60
  leg_damping_Ns_per_m_source: "assumption: swing-leg endpoint damping order of magnitude; not measured"
  leg_damping_Ns_per_m_verified: false
  leg_stiffness_min_N_per_m: 500    # range "any user" must be stable for (fitting): settings
  leg_stiffness_max_N_per_m: 8000
  leg_damping_min_Ns_per_m: 20
  leg_damping_max_Ns_per_m: 200
  leg_mass_kg: 1.2
  leg_mass_kg_source: "assumption: foot plus part of the shank coupled to the platform in swing (foot ~1.4 % of body mass)"
  leg_mass_kg_verified: false

vr:
  # The token a VR link on an address other than 127.0.0.1 needs (control/vr/token.hpp): a file beside this profile
  # (or an absolute path), owner-only (chmod 600), the token on its first line. "": none; FORCEBOT_VR_TOKEN wins.
  # A setting: the shipped rig serves the VR link on loopback only, which needs no token.
  token_file: ""

# CAN bus layout (read by control/can; the profile loader keeps it verbatim): control/can/default_bus.yaml,
# which documents every key. One 1 Mbit/s bus per foot at 1 kHz; each drive sends statusword + position every
# cycle and velocity + limit switches every 10th SYNC; the ATI sensors are polled every 2nd cycle (500 Hz):
# worst-case load 70.0 % per bus (`forcebot can plan --profile data/rig/forcebot.yaml`). Drive directions,
# position offsets and sensor axes are assumptions until checked on the rig (see default_bus.yaml).
bus:
  load_limit: 0.8
  host_node_id: 0x7F
  host_heartbeat_period_s: 0.05
  host_heartbeat_timeout_s: 0.15
  buses:
    - name: right
      interface: can0
      bitrate_bps: 1000000
      cycle_s: 0.001
      sync: {id: 0x080, every_cycles: 1}
      estop: {id: 0x010, dlc: 1, period_s: 0.1, missed_periods: 2}
      drives:
        - name: right_x
          node_id: 1
          foot: right
          axis: x
          direction: 1
          position_offset_m: 0.0
          heartbeat_period_s: 0.1
          emcy_budget_hz: 10
          rpdo:
            - {number: 1, objects: [controlword, target_velocity], every_cycles: 1}
          tpdo:
            - {number: 1, objects: [statusword, position_actual], every_cycles: 1}
            - {number: 2, objects: [velocity_actual, digital_inputs], every_cycles: 10}
        - name: right_z
          node_id: 2
          foot: right
          axis: z
          direction: 1
          position_offset_m: 0.0
          heartbeat_period_s: 0.1
          emcy_budget_hz: 10
          rpdo:
            - {number: 1, objects: [controlword, target_velocity], every_cycles: 1}
          tpdo:
            - {number: 1, objects: [statusword, position_actual], every_cycles: 1}
            - {number: 2, objects: [velocity_actual, digital_inputs], every_cycles: 10}
      ati:
        - {name: right_ft, base_id: 0x11, foot: right, poll_every_cycles: 2, calibration: 0,
           rig_axes: [+x, +y, +z]}
    - name: left
      interface: can1
      bitrate_bps: 1000000
      cycle_s: 0.001
      sync: {id: 0x080, every_cycles: 1}
      drives:
        - name: left_x
          node_id: 3
          foot: left
          axis: x
          direction: 1
          position_offset_m: 0.0
          heartbeat_period_s: 0.1
          emcy_budget_hz: 10
          rpdo:
            - {number: 1, objects: [controlword, target_velocity], every_cycles: 1}
          tpdo:
            - {number: 1, objects: [statusword, position_actual], every_cycles: 1}
            - {number: 2, objects: [velocity_actual, digital_inputs], every_cycles: 10}
        - name: left_z
          node_id: 4
          foot: left
          axis: z
          direction: 1
          position_offset_m: 0.0
          heartbeat_period_s: 0.1
          emcy_budget_hz: 10
          rpdo:
            - {number: 1, objects: [controlword, target_velocity], every_cycles: 1}
          tpdo:
            - {number: 1, objects: [statusword, position_actual], every_cycles: 1}
            - {number: 2, objects: [velocity_actual, digital_inputs], every_cycles: 10}
      ati:
        - {name: left_ft, base_id: 0x12, foot: left, poll_every_cycles: 2, calibration: 0,
           rig_axes: [+x, +y, +z]}
