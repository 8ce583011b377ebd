# ForceBot motor catalog: servo motors the sizing sweep tries on each axis.
# Every number is {value, verified, source}: the value in the unit its key names (N·m, rpm, kg·m^2, W,
# N·m/A; max_inertia_ratio is load-to-rotor, dimensionless). verified: true means the source was read and
# gives this number; verified: false means an estimate, and the source says what it was estimated from.
# Torques and speeds are at 200-230 V supply, without brake. See README.md beside this file.
motors:
  # ---- Omron 1S (230 V, 3000 r/min). The paper's motor; the rest of the family is estimated. ----------------
  - id: omron_r88m_1l2k030t
    maker: Omron
    model: R88M-1L2K030T (the paper's R88M-1L2K030TS2)
    family: Omron 1S 230 V 3000 r/min
    rated_power_W:            {value: 2000,    verified: true,  source: "paper sec. 2.2: 'a 2,000-watt servo motor (Model R88M-1L2K030TS2 by Omron)'"}
    rated_torque_Nm:          {value: 6.37,    verified: true,  source: "paper sec. 2.2: '6.37 Nm rated torque'"}
    peak_torque_Nm:           {value: 19.1,    verified: true,  source: "paper sec. 2.2: '19.1 Nm momentary maximum torque'"}
    rated_speed_rpm:          {value: 3000,    verified: true,  source: "paper sec. 2.2: 'nominal rotation speed of 3,000 rev/min'"}
    max_speed_rpm:            {value: 5000,    verified: false, source: "inferred from paper Table 1: max rotation speed after gear 1,667 rpm at 3:1 and 500 rpm at 10:1 imply 5000 rpm at the motor; the paper never states 5000 rpm, the Omron datasheet was not read"}
    rotor_inertia_kgm2:       {value: 3.19e-4, verified: false, source: "estimate: Omron 1S datasheet not found; Yaskawa SGMSH-20A of identical rating (2 kW, 6.36/19.1 N·m, 3000/5000 rpm, 0.544 N·m/A) has 3.19e-4 (Sigma II manual 8.1.4, read)"}
    torque_constant_Nm_per_A: {value: 0.56,    verified: true,  source: "paper sec. 2.2: 'torque constant of 0.56 Nm/A'"}
    max_inertia_ratio:        {value: 10,      verified: false, source: "estimate: Omron 1S 'applicable load inertia' not read; 10x is the Yaskawa SGM7A-15A..25A guideline (5.2.4, read) for this class"}

  - id: omron_r88m_1m40030t
    maker: Omron
    model: R88M-1M40030T
    family: Omron 1S 230 V 3000 r/min
    notes: model code from the 1S naming scheme (40030 = 400 W, 3000 r/min), not checked against an Omron datasheet
    rated_power_W:            {value: 400,     verified: false, source: "estimate: model code 40030 = 400 W (naming as in the paper's 1L2K030 = 2 kW, 3000 r/min)"}
    rated_torque_Nm:          {value: 1.27,    verified: false, source: "estimate: rated power / rated speed = 400 W / (3000 rpm x 2pi/60) = 1.27 N·m"}
    peak_torque_Nm:           {value: 3.82,    verified: false, source: "estimate: 3 x rated, the momentary/rated ratio of the paper's 2 kW 1S motor (19.1/6.37)"}
    rated_speed_rpm:          {value: 3000,    verified: false, source: "estimate: model code 030 = 3000 r/min"}
    max_speed_rpm:            {value: 6000,    verified: false, source: "estimate: Yaskawa SGM7J of the same rating reaches 6000 rpm (4.2.2, read)"}
    rotor_inertia_kgm2:       {value: 0.486e-4, verified: false, source: "estimate: Yaskawa SGM7J-04A (400 W, 1.27 N·m) 0.486e-4 (4.2.2, read)"}
    torque_constant_Nm_per_A: {value: 0.544,   verified: false, source: "estimate: Yaskawa SGM7J-04A 0.544 N·m/A (4.2.2, read)"}
    max_inertia_ratio:        {value: 20,      verified: false, source: "estimate: typical 'applicable load inertia' of 400-750 W 3000 r/min servo motors; no Omron 1S figure read"}

  - id: omron_r88m_1m75030t
    maker: Omron
    model: R88M-1M75030T
    family: Omron 1S 230 V 3000 r/min
    notes: model code from the 1S naming scheme (75030 = 750 W, 3000 r/min), not checked against an Omron datasheet
    rated_power_W:            {value: 750,     verified: false, source: "estimate: model code 75030 = 750 W"}
    rated_torque_Nm:          {value: 2.39,    verified: false, source: "estimate: 750 W / (3000 rpm x 2pi/60) = 2.39 N·m"}
    peak_torque_Nm:           {value: 7.16,    verified: false, source: "estimate: 3 x rated (ratio of the paper's 2 kW 1S motor)"}
    rated_speed_rpm:          {value: 3000,    verified: false, source: "estimate: model code 030 = 3000 r/min"}
    max_speed_rpm:            {value: 6000,    verified: false, source: "estimate: Yaskawa SGM7J-08A of the same rating reaches 6000 rpm (4.2.2, read)"}
    rotor_inertia_kgm2:       {value: 1.59e-4, verified: false, source: "estimate: Yaskawa SGM7J-08A (750 W, 2.39 N·m) 1.59e-4 (4.2.2, read)"}
    torque_constant_Nm_per_A: {value: 0.584,   verified: false, source: "estimate: Yaskawa SGM7J-08A 0.584 N·m/A (4.2.2, read)"}
    max_inertia_ratio:        {value: 20,      verified: false, source: "estimate: typical 'applicable load inertia' of 400-750 W servo motors; no Omron 1S figure read"}

  - id: omron_r88m_1l1k030t
    maker: Omron
    model: R88M-1L1K030T
    family: Omron 1S 230 V 3000 r/min
    notes: model code from the 1S naming scheme (1K030 = 1 kW, 3000 r/min), not checked against an Omron datasheet
    rated_power_W:            {value: 1000,    verified: false, source: "estimate: model code 1K030 = 1 kW"}
    rated_torque_Nm:          {value: 3.18,    verified: false, source: "estimate: 1000 W / (3000 rpm x 2pi/60) = 3.18 N·m"}
    peak_torque_Nm:           {value: 9.55,    verified: false, source: "estimate: 3 x rated (ratio of the paper's 2 kW 1S motor)"}
    rated_speed_rpm:          {value: 3000,    verified: false, source: "estimate: model code 030 = 3000 r/min"}
    max_speed_rpm:            {value: 5000,    verified: false, source: "estimate: as the paper's 2 kW motor of the same 1L frame (5000 rpm)"}
    rotor_inertia_kgm2:       {value: 1.74e-4, verified: false, source: "estimate: Yaskawa SGMSH-10A (1 kW, 3.18/9.54 N·m, 5000 rpm) 1.74e-4 (Sigma II 8.1.4, read)"}
    torque_constant_Nm_per_A: {value: 0.636,   verified: false, source: "estimate: Yaskawa SGMSH-10A 0.636 N·m/A (Sigma II 8.1.4, read)"}
    max_inertia_ratio:        {value: 10,      verified: false, source: "estimate: as omron_r88m_1l2k030t"}

  - id: omron_r88m_1l1k530t
    maker: Omron
    model: R88M-1L1K530T
    family: Omron 1S 230 V 3000 r/min
    notes: model code from the 1S naming scheme (1K530 = 1.5 kW, 3000 r/min), not checked against an Omron datasheet
    rated_power_W:            {value: 1500,    verified: false, source: "estimate: model code 1K530 = 1.5 kW"}
    rated_torque_Nm:          {value: 4.77,    verified: false, source: "estimate: 1500 W / (3000 rpm x 2pi/60) = 4.77 N·m"}
    peak_torque_Nm:           {value: 14.3,    verified: false, source: "estimate: 3 x rated (ratio of the paper's 2 kW 1S motor)"}
    rated_speed_rpm:          {value: 3000,    verified: false, source: "estimate: model code 030 = 3000 r/min"}
    max_speed_rpm:            {value: 5000,    verified: false, source: "estimate: as the paper's 2 kW motor of the same 1L frame"}
    rotor_inertia_kgm2:       {value: 2.47e-4, verified: false, source: "estimate: Yaskawa SGMSH-15A (1.5 kW) 2.47e-4 (Sigma II 8.1.4, read)"}
    torque_constant_Nm_per_A: {value: 0.561,   verified: false, source: "estimate: Yaskawa SGMSH-15A 0.561 N·m/A (Sigma II 8.1.4, read)"}
    max_inertia_ratio:        {value: 10,      verified: false, source: "estimate: as omron_r88m_1l2k030t"}

  - id: omron_r88m_1l3k030t
    maker: Omron
    model: R88M-1L3K030T
    family: Omron 1S 230 V 3000 r/min
    notes: model code from the 1S naming scheme (3K030 = 3 kW, 3000 r/min), not checked against an Omron datasheet
    rated_power_W:            {value: 3000,    verified: false, source: "estimate: model code 3K030 = 3 kW"}
    rated_torque_Nm:          {value: 9.55,    verified: false, source: "estimate: 3000 W / (3000 rpm x 2pi/60) = 9.55 N·m"}
    peak_torque_Nm:           {value: 28.6,    verified: false, source: "estimate: 3 x rated (ratio of the paper's 2 kW 1S motor)"}
    rated_speed_rpm:          {value: 3000,    verified: false, source: "estimate: model code 030 = 3000 r/min"}
    max_speed_rpm:            {value: 5000,    verified: false, source: "estimate: as the paper's 2 kW motor of the same 1L frame"}
    rotor_inertia_kgm2:       {value: 7.00e-4, verified: false, source: "estimate: Yaskawa SGMSH-30A (3 kW, 9.8/29.4 N·m) 7.00e-4 (Sigma II 8.1.4, read)"}
    torque_constant_Nm_per_A: {value: 0.573,   verified: false, source: "estimate: Yaskawa SGMSH-30A 0.573 N·m/A (Sigma II 8.1.4, read)"}
    max_inertia_ratio:        {value: 5,       verified: false, source: "estimate: Yaskawa SGM7A-30A..70A guideline 5x (5.2.4, read) for this larger frame"}

  # ---- Yaskawa Sigma-7 SGM7J (low inertia, 200 V): ratings read ------------------------------------------
  - id: yaskawa_sgm7j_04a
    maker: Yaskawa
    model: SGM7J-04A
    family: Yaskawa Sigma-7 SGM7J 200 V
    rated_power_W:            {value: 400,      verified: true,  source: "Yaskawa Sigma-7 SGMMV/SGM7 product manual, 4.2.2 Ratings of Servomotors without Gears (SGM7J), manualshive.com/ru/manual/yaskawa/sgmmv/sgmmv_product-manual_907516-55.html"}
    rated_torque_Nm:          {value: 1.27,     verified: true,  source: "Yaskawa Sigma-7 product manual 4.2.2 (SGM7J-04A)"}
    peak_torque_Nm:           {value: 4.46,     verified: true,  source: "Yaskawa Sigma-7 product manual 4.2.2 (SGM7J-04A instantaneous maximum torque)"}
    rated_speed_rpm:          {value: 3000,     verified: true,  source: "Yaskawa Sigma-7 product manual 4.2.2 (SGM7J rated motor speed)"}
    max_speed_rpm:            {value: 6000,     verified: true,  source: "Yaskawa Sigma-7 product manual 4.2.2 (SGM7J maximum motor speed)"}
    rotor_inertia_kgm2:       {value: 0.486e-4, verified: true,  source: "Yaskawa Sigma-7 product manual 4.2.2 (SGM7J-04A motor moment of inertia 0.486 x 10^-4 kg·m^2)"}
    torque_constant_Nm_per_A: {value: 0.544,    verified: true,  source: "Yaskawa Sigma-7 product manual 4.2.2 (SGM7J-04A)"}
    max_inertia_ratio:        {value: 25,       verified: false, source: "estimate: the SGM7J allowable load moment of inertia ratio was not in the excerpt read; 25x assumed for a low-inertia 400 W motor"}

  - id: yaskawa_sgm7j_08a
    maker: Yaskawa
    model: SGM7J-08A
    family: Yaskawa Sigma-7 SGM7J 200 V
    rated_power_W:            {value: 750,      verified: true,  source: "Yaskawa Sigma-7 product manual 4.2.2 (SGM7J-08A), manualshive.com/ru/manual/yaskawa/sgmmv/sgmmv_product-manual_907516-55.html"}
    rated_torque_Nm:          {value: 2.39,     verified: true,  source: "Yaskawa Sigma-7 product manual 4.2.2 (SGM7J-08A)"}
    peak_torque_Nm:           {value: 8.36,     verified: true,  source: "Yaskawa Sigma-7 product manual 4.2.2 (SGM7J-08A instantaneous maximum torque)"}
    rated_speed_rpm:          {value: 3000,     verified: true,  source: "Yaskawa Sigma-7 product manual 4.2.2"}
    max_speed_rpm:            {value: 6000,     verified: true,  source: "Yaskawa Sigma-7 product manual 4.2.2"}
    rotor_inertia_kgm2:       {value: 1.59e-4,  verified: true,  source: "Yaskawa Sigma-7 product manual 4.2.2 (SGM7J-08A 1.59 x 10^-4 kg·m^2)"}
    torque_constant_Nm_per_A: {value: 0.584,    verified: true,  source: "Yaskawa Sigma-7 product manual 4.2.2 (SGM7J-08A)"}
    max_inertia_ratio:        {value: 15,       verified: false, source: "estimate: SGM7J ratio not in the excerpt read; 15x assumed for 750 W"}

  # ---- Yaskawa Sigma-7 SGM7A (low inertia, high speed, 200 V): ratings read ------------------------------
  - id: yaskawa_sgm7a_15a
    maker: Yaskawa
    model: SGM7A-15A
    family: Yaskawa Sigma-7 SGM7A 200 V
    rated_power_W:            {value: 1500,    verified: true,  source: "Yaskawa Sigma-7 product manual 5.2.4 Ratings of Servomotors without Gears for the SGM7A-15 to -70, manualshive.com/en/manual/yaskawa/sgmmv/907516?page=82"}
    rated_torque_Nm:          {value: 4.90,    verified: true,  source: "Yaskawa Sigma-7 product manual 5.2.4 (SGM7A-15A)"}
    peak_torque_Nm:           {value: 14.7,    verified: true,  source: "Yaskawa Sigma-7 product manual 5.2.4 (SGM7A-15A)"}
    rated_speed_rpm:          {value: 3000,    verified: true,  source: "Yaskawa Sigma-7 product manual 5.2.4"}
    max_speed_rpm:            {value: 6000,    verified: true,  source: "Yaskawa Sigma-7 product manual 5.2.4 (maximum motor speed 6000, footnote *9 not read)"}
    rotor_inertia_kgm2:       {value: 2.00e-4, verified: true,  source: "Yaskawa Sigma-7 product manual 5.2.4 (SGM7A-15A 2.00 x 10^-4 kg·m^2)"}
    torque_constant_Nm_per_A: {value: 0.590,   verified: true,  source: "Yaskawa Sigma-7 product manual 5.2.4 (SGM7A-15A)"}
    max_inertia_ratio:        {value: 10,      verified: false, source: "estimate from Yaskawa Sigma-7 product manual 5.2.4, which prints '10 times' and '5 times' (20/15 with external regenerative and DB resistors); assigning 10x to 15A..25A is my reading of a flattened table"}

  - id: yaskawa_sgm7a_20a
    maker: Yaskawa
    model: SGM7A-20A
    family: Yaskawa Sigma-7 SGM7A 200 V
    rated_power_W:            {value: 2000,    verified: true,  source: "Yaskawa Sigma-7 product manual 5.2.4 (SGM7A-20A), manualshive.com/en/manual/yaskawa/sgmmv/907516?page=82"}
    rated_torque_Nm:          {value: 6.36,    verified: true,  source: "Yaskawa Sigma-7 product manual 5.2.4 (SGM7A-20A)"}
    peak_torque_Nm:           {value: 19.1,    verified: true,  source: "Yaskawa Sigma-7 product manual 5.2.4 (SGM7A-20A)"}
    rated_speed_rpm:          {value: 3000,    verified: true,  source: "Yaskawa Sigma-7 product manual 5.2.4"}
    max_speed_rpm:            {value: 6000,    verified: true,  source: "Yaskawa Sigma-7 product manual 5.2.4 (footnote *9 not read)"}
    rotor_inertia_kgm2:       {value: 2.47e-4, verified: true,  source: "Yaskawa Sigma-7 product manual 5.2.4 (SGM7A-20A 2.47 x 10^-4 kg·m^2)"}
    torque_constant_Nm_per_A: {value: 0.561,   verified: true,  source: "Yaskawa Sigma-7 product manual 5.2.4 (SGM7A-20A)"}
    max_inertia_ratio:        {value: 10,      verified: false, source: "estimate from Yaskawa 5.2.4 '10 times' / '5 times'; 10x for 15A..25A is my reading of a flattened table"}

  - id: yaskawa_sgm7a_30a
    maker: Yaskawa
    model: SGM7A-30A
    family: Yaskawa Sigma-7 SGM7A 200 V
    rated_power_W:            {value: 3000,    verified: true,  source: "Yaskawa Sigma-7 product manual 5.2.4 (SGM7A-30A), manualshive.com/en/manual/yaskawa/sgmmv/907516?page=82"}
    rated_torque_Nm:          {value: 9.80,    verified: true,  source: "Yaskawa Sigma-7 product manual 5.2.4 (SGM7A-30A)"}
    peak_torque_Nm:           {value: 29.4,    verified: true,  source: "Yaskawa Sigma-7 product manual 5.2.4 (SGM7A-30A)"}
    rated_speed_rpm:          {value: 3000,    verified: true,  source: "Yaskawa Sigma-7 product manual 5.2.4"}
    max_speed_rpm:            {value: 6000,    verified: true,  source: "Yaskawa Sigma-7 product manual 5.2.4 (footnote *9 not read)"}
    rotor_inertia_kgm2:       {value: 7.00e-4, verified: true,  source: "Yaskawa Sigma-7 product manual 5.2.4 (SGM7A-30A 7.00 x 10^-4 kg·m^2)"}
    torque_constant_Nm_per_A: {value: 0.582,   verified: true,  source: "Yaskawa Sigma-7 product manual 5.2.4 (SGM7A-30A)"}
    max_inertia_ratio:        {value: 5,       verified: false, source: "estimate from Yaskawa 5.2.4 '10 times' / '5 times'; 5x for 30A..70A is my reading of a flattened table"}

  # ---- Yaskawa Sigma-7 SGM7G (medium inertia, 1500 r/min, 200 V): ratings read ---------------------------
  - id: yaskawa_sgm7g_13a
    maker: Yaskawa
    model: SGM7G-13A
    family: Yaskawa Sigma-7 SGM7G 200 V
    rated_power_W:            {value: 1300,    verified: true,  source: "Yaskawa Sigma-7 product manual 7.2.2 Servomotor Ratings of the SGM7G-03 to -20, manualshive.com/ru/manual/yaskawa/sgmmv/907516?page=134"}
    rated_torque_Nm:          {value: 8.34,    verified: true,  source: "Yaskawa Sigma-7 product manual 7.2.2 (SGM7G-13A)"}
    peak_torque_Nm:           {value: 23.3,    verified: true,  source: "Yaskawa Sigma-7 product manual 7.2.2 (SGM7G-13A)"}
    rated_speed_rpm:          {value: 1500,    verified: true,  source: "Yaskawa Sigma-7 product manual 7.2.2"}
    max_speed_rpm:            {value: 3000,    verified: true,  source: "Yaskawa Sigma-7 product manual 7.2.2"}
    rotor_inertia_kgm2:       {value: 19.9e-4, verified: true,  source: "Yaskawa Sigma-7 product manual 7.2.2 (SGM7G-13A 19.9 x 10^-4 kg·m^2, no brake)"}
    torque_constant_Nm_per_A: {value: 0.891,   verified: true,  source: "Yaskawa Sigma-7 product manual 7.2.2 (SGM7G-13A)"}
    max_inertia_ratio:        {value: 10,      verified: false, source: "estimate: SGM7G ratio not in the excerpt read; 10x assumed"}

  - id: yaskawa_sgm7g_20a
    maker: Yaskawa
    model: SGM7G-20A
    family: Yaskawa Sigma-7 SGM7G 200 V
    rated_power_W:            {value: 1800,    verified: true,  source: "Yaskawa Sigma-7 product manual 7.2.2 (SGM7G-20A), manualshive.com/ru/manual/yaskawa/sgmmv/907516?page=134"}
    rated_torque_Nm:          {value: 11.5,    verified: true,  source: "Yaskawa Sigma-7 product manual 7.2.2 (SGM7G-20A)"}
    peak_torque_Nm:           {value: 28.7,    verified: true,  source: "Yaskawa Sigma-7 product manual 7.2.2 (SGM7G-20A)"}
    rated_speed_rpm:          {value: 1500,    verified: true,  source: "Yaskawa Sigma-7 product manual 7.2.2"}
    max_speed_rpm:            {value: 3000,    verified: true,  source: "Yaskawa Sigma-7 product manual 7.2.2"}
    rotor_inertia_kgm2:       {value: 26.0e-4, verified: true,  source: "Yaskawa Sigma-7 product manual 7.2.2 (SGM7G-20A 26.0 x 10^-4 kg·m^2, no brake)"}
    torque_constant_Nm_per_A: {value: 0.748,   verified: true,  source: "Yaskawa Sigma-7 product manual 7.2.2 (SGM7G-20A)"}
    max_inertia_ratio:        {value: 10,      verified: false, source: "estimate: SGM7G ratio not in the excerpt read; 10x assumed"}

  # ---- Yaskawa Sigma II SGMSH (low inertia, 200 V; older line, a near twin of the paper's motor) ----------
  - id: yaskawa_sgmsh_20a
    maker: Yaskawa
    model: SGMSH-20A
    family: Yaskawa Sigma II SGMSH 200 V
    rated_power_W:            {value: 2000,    verified: true,  source: "Yaskawa Sigma II User's Manual 8.1.4 SGMSH Standard Servomotor Ratings, manualarchiveguide.com/manuals/YASKAWA-SGMAH-User-Manual-4781235?page=341"}
    rated_torque_Nm:          {value: 6.36,    verified: true,  source: "Yaskawa Sigma II User's Manual 8.1.4 (SGMSH-20AA)"}
    peak_torque_Nm:           {value: 19.1,    verified: true,  source: "Yaskawa Sigma II User's Manual 8.1.4 (SGMSH-20AA instantaneous peak torque)"}
    rated_speed_rpm:          {value: 3000,    verified: true,  source: "Yaskawa Sigma II User's Manual 8.1.4"}
    max_speed_rpm:            {value: 5000,    verified: true,  source: "Yaskawa Sigma II User's Manual 8.1.4"}
    rotor_inertia_kgm2:       {value: 3.19e-4, verified: true,  source: "Yaskawa Sigma II User's Manual 8.1.4 (SGMSH-20AA 3.19 x 10^-4 kg·m^2)"}
    torque_constant_Nm_per_A: {value: 0.544,   verified: true,  source: "Yaskawa Sigma II User's Manual 8.1.4 (SGMSH-20AA)"}
    max_inertia_ratio:        {value: 5,       verified: false, source: "estimate: SGMSH allowable load inertia not in the excerpt read; 5x assumed (older low-inertia line)"}
