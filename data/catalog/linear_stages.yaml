# ForceBot linear stages: the belt actuators the gearboxes drive, with their own limits. Not swept: the rig
# profile names the stage of each axis (axes.<x|z>.drivetrain.stage) and the sizing checks every candidate
# against it (rules stage_force, stage_drive_torque, stage_speed, stage_accel; design/sizing/sizing.hpp).
# Every number is {value, verified, source} as in motors.yaml; verified: true only where the page cited was
# read and states that number. Rows of a speed- or stroke-dependent limit apply up to and including their
# up_to_speed_mps / up_to_stroke_m; between two rows the sizing takes the next row (the lower limit), above
# the last row the last row. See README.md beside this file.
linear_stages:
  # ---- Parker Origa OSP-E32BHD (the paper's Z axis, sec. 2.2): catalogue PDE2600PNUK, "Origa OSP-E Electric
  # Linear Actuators", page 310 ("Sizing Performance", tables T1 and T2), read as a text extraction of the
  # page. Page 310 gives 10 m/s and 40 m/s^2 for its BHD guide variant; the catalogue's other BHD guide page
  # (306) was not read here, so which guide the paper's rig has, and that page's figures, are not checked.
  - id: parker_ospe32_bhd
    maker: Parker (Origa)
    model: OSP-E32BHD toothed-belt actuator with integrated guide
    guide: "the variant of catalogue PDE2600PNUK page 310 (10 m/s, 40 m/s^2); the rig's guide variant is not stated in the paper"
    travel_per_rev_m:  {value: 0.240, verified: true, source: "Parker PDE2600PNUK p. 310, table T1: linear motion per revolution of the drive shaft 240 mm (OSP-E32BHD)"}
    no_load_torque_Nm: {value: 2.2,   verified: true, source: "Parker PDE2600PNUK p. 310, table T1: no-load torque 2.2 N·m (OSP-E25/32/50BHD: 1.2/2.2/3.2)"}
    max_speed_mps:     {value: 10,    verified: true, source: "Parker PDE2600PNUK p. 310, table T1: max. speed 10 m/s (max. drive shaft speed 2500 min^-1 at 240 mm/rev)"}
    max_accel_mps2:    {value: 40,    verified: true, source: "Parker PDE2600PNUK p. 310, table T1: max. acceleration/deceleration 40 m/s^2"}
    max_action_force_N:
      - {up_to_speed_mps: 1,  value: 1870, verified: true, source: "Parker PDE2600PNUK p. 310, table T1: max. effective action force F_A at < 1 m/s 1870 N"}
      - {up_to_speed_mps: 3,  value: 1560, verified: true, source: "Parker PDE2600PNUK p. 310, table T1: F_A at 1-3 m/s 1560 N"}
      - {up_to_speed_mps: 10, value: 1030, verified: true, source: "Parker PDE2600PNUK p. 310, table T1: F_A at > 3-10 m/s 1030 N"}
    max_drive_torque_Nm:
      # Table T2, "maximum permissible torque on drive shaft": the lower of the speed and the stroke value.
      # Rows 3, 4, 7 and 8 m/s: the extraction merges the two speeds of each pair and their two torques;
      # they are assigned in order (falling with speed) and so not marked verified.
      by_speed:
        - {up_to_speed_mps: 1,  value: 71, verified: true,  source: "Parker PDE2600PNUK p. 310, table T2: OSP-E32BHD 1 m/s 71 N·m (taken for every speed up to 1 m/s: the table starts there)"}
        - {up_to_speed_mps: 2,  value: 65, verified: true,  source: "Parker PDE2600PNUK p. 310, table T2: 2 m/s 65 N·m"}
        - {up_to_speed_mps: 3,  value: 59, verified: false, source: "uncertain reading of Parker PDE2600PNUK p. 310, table T2, 3 m/s: the extraction reads '3 4 59' then '56' for the 3 and 4 m/s rows; 59 assigned to 3 m/s"}
        - {up_to_speed_mps: 4,  value: 56, verified: false, source: "uncertain reading of Parker PDE2600PNUK p. 310, table T2, 4 m/s: 56 assigned as above"}
        - {up_to_speed_mps: 5,  value: 52, verified: true,  source: "Parker PDE2600PNUK p. 310, table T2: 5 m/s 52 N·m"}
        - {up_to_speed_mps: 6,  value: 50, verified: true,  source: "Parker PDE2600PNUK p. 310, table T2: 6 m/s 50 N·m"}
        - {up_to_speed_mps: 7,  value: 47, verified: false, source: "uncertain reading of Parker PDE2600PNUK p. 310, table T2, 7 m/s: the extraction reads '7 8 47' then '46'; 47 assigned to 7 m/s"}
        - {up_to_speed_mps: 8,  value: 46, verified: false, source: "uncertain reading of Parker PDE2600PNUK p. 310, table T2, 8 m/s: 46 assigned as above"}
        - {up_to_speed_mps: 9,  value: 44, verified: true,  source: "Parker PDE2600PNUK p. 310, table T2: 9 m/s 44 N·m"}
        - {up_to_speed_mps: 10, value: 39, verified: true,  source: "Parker PDE2600PNUK p. 310, table T2: 10 m/s 39 N·m"}
      by_stroke:
        - {up_to_stroke_m: 1, value: 71, verified: true, source: "Parker PDE2600PNUK p. 310, table T2: OSP-E32BHD stroke 1 m 71 N·m (taken for every stroke up to 1 m)"}
        - {up_to_stroke_m: 2, value: 71, verified: true, source: "Parker PDE2600PNUK p. 310, table T2: stroke 2 m 71 N·m"}
        - {up_to_stroke_m: 3, value: 60, verified: true, source: "Parker PDE2600PNUK p. 310, table T2: stroke 3 m 60 N·m"}
        - {up_to_stroke_m: 4, value: 47, verified: false, source: "uncertain reading of Parker PDE2600PNUK p. 310, table T2, stroke 4 m: the extraction's '4 4 47' read as 47 N·m"}
        - {up_to_stroke_m: 5, value: 38, verified: true, source: "Parker PDE2600PNUK p. 310, table T2: stroke 5 m 38 N·m"}
        - {up_to_stroke_m: 6, value: 32, verified: true, source: "Parker PDE2600PNUK p. 310, table T2: stroke 6 m 32 N·m"}
        - {up_to_stroke_m: 7, value: 28, verified: true, source: "Parker PDE2600PNUK p. 310, table T2: stroke 7 m 28 N·m"}

  # ---- Parker HMRB-18 (the paper's X axis, sec. 2.2): its catalogue pages were not found, so every figure
  # is an estimate. Travel per revolution as the rig profile (derived from the paper's Table 1); the force
  # rows are the OSP-E32BHD's of p. 310 as a stand-in for a belt module of this class, and the torque rows
  # are those forces at this stage's 0.1288 m/rev (T = F p / 2 pi), so the two rules agree until a real
  # HMRB-18 page replaces them.
  - id: parker_hmrb18
    maker: Parker
    model: HMRB-18 belt-driven linear module with ball bearing guide
    guide: "recirculating ball bearing (the HMRB designation); not checked in a catalogue"
    travel_per_rev_m:  {value: 0.1288, verified: false, source: "derived from paper Table 1: 2 pi x 19.11 N·m / 932.2 N (rated torque and force after gear), as axes.x.drivetrain.travel_per_rev_m of data/rig/forcebot.yaml"}
    no_load_torque_Nm: {value: 1.02,   verified: false, source: "estimate: the rig profile's X Coulomb friction 50 N at 0.1288 m/rev (50 x 0.1288 / 2 pi); HMRB-18 catalogue not found"}
    max_speed_mps:     {value: 5,      verified: false, source: "estimate: a belt module of this size; HMRB-18 catalogue not found"}
    max_accel_mps2:    {value: 40,     verified: false, source: "estimate: the OSP-E32BHD's 40 m/s^2 (PDE2600PNUK p. 310) as a stand-in; HMRB-18 catalogue not found"}
    max_action_force_N:
      - {up_to_speed_mps: 1, value: 1870, verified: false, source: "estimate: the OSP-E32BHD's < 1 m/s row (PDE2600PNUK p. 310) as a stand-in"}
      - {up_to_speed_mps: 3, value: 1560, verified: false, source: "estimate: the OSP-E32BHD's 1-3 m/s row as a stand-in"}
      - {up_to_speed_mps: 5, value: 1030, verified: false, source: "estimate: the OSP-E32BHD's > 3 m/s row as a stand-in, up to this stage's assumed 5 m/s"}
    max_drive_torque_Nm:
      by_speed:
        - {up_to_speed_mps: 1, value: 38.3, verified: false, source: "estimate: the stand-in force 1870 N at 0.1288 m/rev (1870 x 0.1288 / 2 pi)"}
        - {up_to_speed_mps: 3, value: 32.0, verified: false, source: "estimate: the stand-in force 1560 N at 0.1288 m/rev"}
        - {up_to_speed_mps: 5, value: 21.1, verified: false, source: "estimate: the stand-in force 1030 N at 0.1288 m/rev"}
