# Manifest of the shipped motion-capture trials: the facts design/mocap's LoadTrial cannot read from
# the files themselves. Paths are relative to this folder. Provenance, licences and the reference
# figures are in SOURCE.md beside this file; each value below says where in it (or upstream) it is from.
# Read by design/mocap/manifest.cpp (keys: name, markers, grf, subject_mass_kg, subject_mass_source,
# subject_height_m, treadmill, treadmill_source, foot_markers{right_heel,right_toe,left_heel,left_toe},
# pelvis_markers), and by `forcebot size --manifest` for population sizing (design/size_run/population.cpp:
# the population: map below, then every trial at every design-user mass).
population:
  # The design users the rig is sized for: a light, the paper's (90 kg) and a heavy user.
  design_masses_kg: [60, 90, 120]
  percentile: 95
trials:
  - name: subject01_walk1
    markers: opensim_gait2392_subject01/subject01_walk1.trc
    grf: opensim_gait2392_subject01/subject01_walk1_grf.mot
    subject_mass_kg: 72.6
    subject_mass_source: "opensim-models Pipelines/Gait2392_Simbody/subject01_Setup_Scale.xml (SOURCE.md section 1)"
    subject_height_m: 1.803
    treadmill: true
    treadmill_source: "SOURCE.md section 1: pelvis stays in place (drift -0.010 m/s), stance feet move backwards at 1.13 m/s, GRF under each foot for the whole trial"
    foot_markers: {right_heel: R.Heel, right_toe: R.Toe.Tip, left_heel: L.Heel, left_toe: L.Toe.Tip}
    pelvis_markers: [R.ASIS, L.ASIS, V.Sacral]

  - name: rajagopal2016_motion_capture_walk
    markers: opensim_rajagopal2016_walk/motion_capture_walk.trc
    grf: opensim_rajagopal2016_walk/grf_walk.mot
    subject_mass_kg: 85.07
    subject_mass_source: "opensim-models Pipelines/Rajagopal/Scale/scale_setup_walk_scaleOnly.xml, <mass>85.0668</mass> (SOURCE.md section 2)"
    subject_height_m: 1.829
    treadmill: false
    treadmill_source: "SOURCE.md section 2: overground, pelvis speed 1.258 m/s; force plates cover only some stances"
    foot_markers: {right_heel: R.Heel, right_toe: R.Toe, left_heel: L.Heel, left_toe: L.Toe}
    pelvis_markers: [R.ASIS, L.ASIS, R.PSIS, L.PSIS, S2]

  - name: addbiomech_subject4_walking1
    markers: addbiomech_subject4/walking1.trc
    grf: addbiomech_subject4/walking1_grf.mot
    subject_mass_kg: 62.6
    subject_mass_source: "keenon/nimblephysics data/grf/Subject4/Models/rescaling_setup.xml (SOURCE.md section 3)"
    subject_height_m: 1.68
    treadmill: false
    treadmill_source: "SOURCE.md section 3: overground, pelvis speed 1.273 m/s"
    foot_markers: {right_heel: r_calc, right_toe: r_toe, left_heel: L_calc, left_toe: L_toe}
    pelvis_markers: [r.ASIS, L.ASIS, r.PSIS, L.PSIS]
