# ForceBot gearbox catalog: gearheads the sizing sweep tries between motor and linear stage.
# Each gearbox lists its ratios; each number is {value, verified, source} (see motors.yaml and README.md).
# Inertia is referred to the input (motor) shaft; torque limits are at the output shaft:
#   rated_output_torque_Nm = nominal (continuous) output torque T2N, compared with the RMS output torque;
#   peak_output_torque_Nm  = maximum acceleration torque T2B, compared with the peak output torque.
# .inf means "no limit" (only the direct pseudo-gearbox uses it).
gearboxes:
  - id: direct
    maker: none
    model: direct drive (motor coupled to the stage's input shaft)
    kind: none
    ratios:
      - ratio:                  {value: 1,    verified: true, source: "definition: no gearbox"}
        efficiency:             {value: 1,    verified: true, source: "definition: no gearbox (coupling losses neglected)"}
        input_inertia_kgm2:     {value: 0,    verified: true, source: "definition: no gearbox (coupling inertia neglected)"}
        rated_output_torque_Nm: {value: .inf, verified: true, source: "definition: no gearbox limit"}
        peak_output_torque_Nm:  {value: .inf, verified: true, source: "definition: no gearbox limit"}
        max_input_speed_rpm:    {value: .inf, verified: true, source: "definition: no gearbox limit"}

  # ---- Parker Bayside Stealth PV90 (the paper's X-axis gearhead). Parker's datasheet was not found: apart
  # from the paper's 3:1, every number is taken from the Neugart NPT035 of the same 90 mm class (below, read).
  - id: parker_pv90
    maker: Parker (Bayside)
    model: Stealth PV90 inline helical planetary, 1 stage
    kind: inline planetary
    notes: values other than the 3:1 ratio are estimates copied from beckhoff_ag3400_npt035_mf (24 mm input hub)
    ratios:
      - ratio:                  {value: 3,      verified: true,  source: "paper sec. 2.2: 'the X-axis motor is paired with a 3:1 gear reduction' (PV90)"}
        efficiency:             {value: 0.97,   verified: false, source: "estimate: 1-stage precision planetary; Neugart NPT035 97 % (Beckhoff AG3400 docs, read)"}
        input_inertia_kgm2:     {value: 4.0e-4, verified: false, source: "estimate: Neugart NPT035 i=3, 24 mm hub, 4 kgcm² (Beckhoff AG3400 docs, read)"}
        rated_output_torque_Nm: {value: 102,    verified: false, source: "estimate: Neugart NPT035 i=3 T2N 102 N·m"}
        peak_output_torque_Nm:  {value: 200,    verified: false, source: "estimate: Neugart NPT035 i=3 T2B 200 N·m"}
        max_input_speed_rpm:    {value: 6000,   verified: false, source: "estimate: Neugart NPT035 n1Max 6000 rpm"}
      - ratio:                  {value: 4,      verified: false, source: "estimate: standard 1-stage planetary ratio; PV90 catalogue not read"}
        efficiency:             {value: 0.97,   verified: false, source: "estimate: Neugart NPT035 97 %"}
        input_inertia_kgm2:     {value: 2.8e-4, verified: false, source: "estimate: Neugart NPT035 i=4, 24 mm hub, 2.8 kgcm²"}
        rated_output_torque_Nm: {value: 130,    verified: false, source: "estimate: Neugart NPT035 i=4 T2N 130 N·m"}
        peak_output_torque_Nm:  {value: 255,    verified: false, source: "estimate: Neugart NPT035 i=4 T2B 255 N·m"}
        max_input_speed_rpm:    {value: 6000,   verified: false, source: "estimate: Neugart NPT035 n1Max 6000 rpm"}
      - ratio:                  {value: 5,      verified: false, source: "estimate: standard 1-stage planetary ratio; PV90 catalogue not read"}
        efficiency:             {value: 0.97,   verified: false, source: "estimate: Neugart NPT035 97 %"}
        input_inertia_kgm2:     {value: 2.4e-4, verified: false, source: "estimate: Neugart NPT035 i=5, 24 mm hub, 2.4 kgcm²"}
        rated_output_torque_Nm: {value: 125,    verified: false, source: "estimate: Neugart NPT035 i=5 T2N 125 N·m"}
        peak_output_torque_Nm:  {value: 250,    verified: false, source: "estimate: Neugart NPT035 i=5 T2B 250 N·m"}
        max_input_speed_rpm:    {value: 6000,   verified: false, source: "estimate: Neugart NPT035 n1Max 6000 rpm"}
      - ratio:                  {value: 7,      verified: false, source: "estimate: standard 1-stage planetary ratio; PV90 catalogue not read"}
        efficiency:             {value: 0.97,   verified: false, source: "estimate: Neugart NPT035 97 %"}
        input_inertia_kgm2:     {value: 1.9e-4, verified: false, source: "estimate: Neugart NPT035 i=7, 24 mm hub, 1.9 kgcm²"}
        rated_output_torque_Nm: {value: 125,    verified: false, source: "estimate: Neugart NPT035 i=7 T2N 125 N·m"}
        peak_output_torque_Nm:  {value: 250,    verified: false, source: "estimate: Neugart NPT035 i=7 T2B 250 N·m"}
        max_input_speed_rpm:    {value: 6000,   verified: false, source: "estimate: Neugart NPT035 n1Max 6000 rpm"}
      - ratio:                  {value: 10,     verified: false, source: "estimate: standard 1-stage planetary ratio; PV90 catalogue not read"}
        efficiency:             {value: 0.97,   verified: false, source: "estimate: Neugart NPT035 97 %"}
        input_inertia_kgm2:     {value: 1.7e-4, verified: false, source: "estimate: Neugart NPT035 i=10, 24 mm hub, 1.7 kgcm²"}
        rated_output_torque_Nm: {value: 110,    verified: false, source: "estimate: Neugart NPT035 i=10 T2N 110 N·m"}
        peak_output_torque_Nm:  {value: 220,    verified: false, source: "estimate: Neugart NPT035 i=10 T2B 220 N·m"}
        max_input_speed_rpm:    {value: 6000,   verified: false, source: "estimate: Neugart NPT035 n1Max 6000 rpm"}

  # ---- Parker Bayside Stealth RX90 (the paper's Z-axis gearhead, right angle). Datasheet not found: the
  # paper's 10:1 is the only number read; the rest is the inline 90 mm class with a right-angle penalty.
  - id: parker_rx90
    maker: Parker (Bayside)
    model: Stealth RX90 right-angle helical planetary
    kind: right-angle planetary
    notes: right-angle penalty assumed on the NPT035 analog - efficiency 0.94 (an extra bevel mesh), input inertia x1.5, max input speed 5000 rpm
    ratios:
      - ratio:                  {value: 3,      verified: false, source: "estimate: standard ratio; RX90 catalogue not read"}
        efficiency:             {value: 0.94,   verified: false, source: "estimate: 97 % planetary stage x ~97 % right-angle mesh"}
        input_inertia_kgm2:     {value: 6.0e-4, verified: false, source: "estimate: 1.5 x Neugart NPT035 i=3 (4 kgcm²)"}
        rated_output_torque_Nm: {value: 102,    verified: false, source: "estimate: Neugart NPT035 i=3 T2N 102 N·m"}
        peak_output_torque_Nm:  {value: 200,    verified: false, source: "estimate: Neugart NPT035 i=3 T2B 200 N·m"}
        max_input_speed_rpm:    {value: 5000,   verified: false, source: "estimate: right-angle heads run slower than inline ones (6000 rpm)"}
      - ratio:                  {value: 4,      verified: false, source: "estimate: standard ratio; RX90 catalogue not read"}
        efficiency:             {value: 0.94,   verified: false, source: "estimate: 97 % planetary stage x ~97 % right-angle mesh"}
        input_inertia_kgm2:     {value: 4.2e-4, verified: false, source: "estimate: 1.5 x Neugart NPT035 i=4 (2.8 kgcm²)"}
        rated_output_torque_Nm: {value: 130,    verified: false, source: "estimate: Neugart NPT035 i=4 T2N 130 N·m"}
        peak_output_torque_Nm:  {value: 255,    verified: false, source: "estimate: Neugart NPT035 i=4 T2B 255 N·m"}
        max_input_speed_rpm:    {value: 5000,   verified: false, source: "estimate: right-angle heads run slower than inline ones"}
      - ratio:                  {value: 5,      verified: false, source: "estimate: standard ratio; RX90 catalogue not read"}
        efficiency:             {value: 0.94,   verified: false, source: "estimate: 97 % planetary stage x ~97 % right-angle mesh"}
        input_inertia_kgm2:     {value: 3.6e-4, verified: false, source: "estimate: 1.5 x Neugart NPT035 i=5 (2.4 kgcm²)"}
        rated_output_torque_Nm: {value: 125,    verified: false, source: "estimate: Neugart NPT035 i=5 T2N 125 N·m"}
        peak_output_torque_Nm:  {value: 250,    verified: false, source: "estimate: Neugart NPT035 i=5 T2B 250 N·m"}
        max_input_speed_rpm:    {value: 5000,   verified: false, source: "estimate: right-angle heads run slower than inline ones"}
      - ratio:                  {value: 7,      verified: false, source: "estimate: standard ratio; RX90 catalogue not read"}
        efficiency:             {value: 0.94,   verified: false, source: "estimate: 97 % planetary stage x ~97 % right-angle mesh"}
        input_inertia_kgm2:     {value: 2.85e-4, verified: false, source: "estimate: 1.5 x Neugart NPT035 i=7 (1.9 kgcm²)"}
        rated_output_torque_Nm: {value: 125,    verified: false, source: "estimate: Neugart NPT035 i=7 T2N 125 N·m"}
        peak_output_torque_Nm:  {value: 250,    verified: false, source: "estimate: Neugart NPT035 i=7 T2B 250 N·m"}
        max_input_speed_rpm:    {value: 5000,   verified: false, source: "estimate: right-angle heads run slower than inline ones"}
      - ratio:                  {value: 10,     verified: true,  source: "paper sec. 2.2: 'the Z-axis motor uses a 10:1 gear reduction ratio' (RX90)"}
        efficiency:             {value: 0.94,   verified: false, source: "estimate: 97 % planetary stage x ~97 % right-angle mesh"}
        input_inertia_kgm2:     {value: 2.55e-4, verified: false, source: "estimate: 1.5 x Neugart NPT035 i=10 (1.7 kgcm²)"}
        rated_output_torque_Nm: {value: 110,    verified: false, source: "estimate: Neugart NPT035 i=10 T2N 110 N·m"}
        peak_output_torque_Nm:  {value: 220,    verified: false, source: "estimate: Neugart NPT035 i=10 T2B 220 N·m"}
        max_input_speed_rpm:    {value: 5000,   verified: false, source: "estimate: right-angle heads run slower than inline ones"}

  # ---- Neugart NPT035 as sold by Beckhoff (AG3400, MF version): read ----------------------------------------
  - id: beckhoff_ag3400_npt035_mf
    maker: Beckhoff (Neugart)
    model: AG3400 NPT035 MF, 1 stage, 24 mm clamping hub (G)
    kind: inline planetary
    notes: "source for every number: Beckhoff AG3400 documentation, NPT035 MF mechanical data, infosys.beckhoff.com/content/1033/ag3400_ba/9197685643.html"
    ratios:
      - ratio:                  {value: 3,      verified: true, source: "Beckhoff AG3400 NPT035 MF mechanical data (ratios 3, 4, 5, 7, 8, 10)"}
        efficiency:             {value: 0.97,   verified: true, source: "Beckhoff AG3400 NPT035 MF: efficiency under full load 97 %"}
        input_inertia_kgm2:     {value: 4.0e-4, verified: true, source: "Beckhoff AG3400 NPT035 MF: J1 4 kgcm² (hub G = 24 mm)"}
        rated_output_torque_Nm: {value: 102,    verified: true, source: "Beckhoff AG3400 NPT035 MF: T2N 102 N·m"}
        peak_output_torque_Nm:  {value: 200,    verified: true, source: "Beckhoff AG3400 NPT035 MF: T2B 200 N·m (max 1000 cycles/h)"}
        max_input_speed_rpm:    {value: 6000,   verified: true, source: "Beckhoff AG3400 NPT035 MF: n1Max 6000 rpm"}
      - ratio:                  {value: 4,      verified: true, source: "Beckhoff AG3400 NPT035 MF mechanical data"}
        efficiency:             {value: 0.97,   verified: true, source: "Beckhoff AG3400 NPT035 MF: 97 %"}
        input_inertia_kgm2:     {value: 2.8e-4, verified: true, source: "Beckhoff AG3400 NPT035 MF: J1 2.8 kgcm² (G = 24 mm)"}
        rated_output_torque_Nm: {value: 130,    verified: true, source: "Beckhoff AG3400 NPT035 MF: T2N 130 N·m"}
        peak_output_torque_Nm:  {value: 255,    verified: true, source: "Beckhoff AG3400 NPT035 MF: T2B 255 N·m"}
        max_input_speed_rpm:    {value: 6000,   verified: true, source: "Beckhoff AG3400 NPT035 MF: n1Max 6000 rpm"}
      - ratio:                  {value: 5,      verified: true, source: "Beckhoff AG3400 NPT035 MF mechanical data"}
        efficiency:             {value: 0.97,   verified: true, source: "Beckhoff AG3400 NPT035 MF: 97 %"}
        input_inertia_kgm2:     {value: 2.4e-4, verified: true, source: "Beckhoff AG3400 NPT035 MF: J1 2.4 kgcm² (G = 24 mm)"}
        rated_output_torque_Nm: {value: 125,    verified: true, source: "Beckhoff AG3400 NPT035 MF: T2N 125 N·m"}
        peak_output_torque_Nm:  {value: 250,    verified: true, source: "Beckhoff AG3400 NPT035 MF: T2B 250 N·m"}
        max_input_speed_rpm:    {value: 6000,   verified: true, source: "Beckhoff AG3400 NPT035 MF: n1Max 6000 rpm"}
      - ratio:                  {value: 7,      verified: true, source: "Beckhoff AG3400 NPT035 MF mechanical data"}
        efficiency:             {value: 0.97,   verified: true, source: "Beckhoff AG3400 NPT035 MF: 97 %"}
        input_inertia_kgm2:     {value: 1.9e-4, verified: true, source: "Beckhoff AG3400 NPT035 MF: J1 1.9 kgcm² (G = 24 mm)"}
        rated_output_torque_Nm: {value: 125,    verified: true, source: "Beckhoff AG3400 NPT035 MF: T2N 125 N·m"}
        peak_output_torque_Nm:  {value: 250,    verified: true, source: "Beckhoff AG3400 NPT035 MF: T2B 250 N·m"}
        max_input_speed_rpm:    {value: 6000,   verified: true, source: "Beckhoff AG3400 NPT035 MF: n1Max 6000 rpm"}
      - ratio:                  {value: 8,      verified: true, source: "Beckhoff AG3400 NPT035 MF mechanical data"}
        efficiency:             {value: 0.97,   verified: true, source: "Beckhoff AG3400 NPT035 MF: 97 %"}
        input_inertia_kgm2:     {value: 1.8e-4, verified: true, source: "Beckhoff AG3400 NPT035 MF: J1 1.8 kgcm² (G = 24 mm)"}
        rated_output_torque_Nm: {value: 110,    verified: true, source: "Beckhoff AG3400 NPT035 MF: T2N 110 N·m"}
        peak_output_torque_Nm:  {value: 220,    verified: true, source: "Beckhoff AG3400 NPT035 MF: T2B 220 N·m"}
        max_input_speed_rpm:    {value: 6000,   verified: true, source: "Beckhoff AG3400 NPT035 MF: n1Max 6000 rpm"}
      - ratio:                  {value: 10,     verified: true, source: "Beckhoff AG3400 NPT035 MF mechanical data"}
        efficiency:             {value: 0.97,   verified: true, source: "Beckhoff AG3400 NPT035 MF: 97 %"}
        input_inertia_kgm2:     {value: 1.7e-4, verified: true, source: "Beckhoff AG3400 NPT035 MF: J1 1.7 kgcm² (G = 24 mm)"}
        rated_output_torque_Nm: {value: 110,    verified: true, source: "Beckhoff AG3400 NPT035 MF: T2N 110 N·m"}
        peak_output_torque_Nm:  {value: 220,    verified: true, source: "Beckhoff AG3400 NPT035 MF: T2B 220 N·m"}
        max_input_speed_rpm:    {value: 6000,   verified: true, source: "Beckhoff AG3400 NPT035 MF: n1Max 6000 rpm"}

  # ---- Neugart PLE080 as sold by Beckhoff (AG2250): read; the source gives efficiency and inertia as ranges
  # over the ratios, the conservative end is used for every ratio (so those two are verified: false). -------------------------------------------
  - id: beckhoff_ag2250_ple080
    maker: Beckhoff (Neugart)
    model: AG2250 PLE080, 1 stage
    kind: inline planetary
    notes: "source for every number: Beckhoff AG2250 documentation, PLE080 technical data, infosys.beckhoff.com/content/1033/ag2250_ba/8411886091.html"
    ratios:
      - ratio:                  {value: 3,        verified: true, source: "Beckhoff AG2250 PLE080 technical data (ratios 3, 4, 5, 7, 8, 10)"}
        efficiency:             {value: 0.96,     verified: false, source: "chosen from a range: Beckhoff AG2250 PLE080 gives 98 to 96 % under full load across the ratios, not per ratio; the low end used"}
        input_inertia_kgm2:     {value: 0.654e-4, verified: false, source: "chosen from a range: Beckhoff AG2250 PLE080 gives J1 0.359 to 0.654 kgcm² across the ratios, not per ratio; the high end used"}
        rated_output_torque_Nm: {value: 85,       verified: true, source: "Beckhoff AG2250 PLE080: T2N 85 N·m"}
        peak_output_torque_Nm:  {value: 136,      verified: true, source: "Beckhoff AG2250 PLE080: T2B 136 N·m"}
        max_input_speed_rpm:    {value: 7000,     verified: true, source: "Beckhoff AG2250 PLE080: n1Limit 7000 rpm"}
      - ratio:                  {value: 4,        verified: true, source: "Beckhoff AG2250 PLE080 technical data"}
        efficiency:             {value: 0.96,     verified: false, source: "chosen from a range: Beckhoff AG2250 PLE080 gives 98 to 96 % across the ratios, not per ratio; the low end used"}
        input_inertia_kgm2:     {value: 0.654e-4, verified: false, source: "chosen from a range: Beckhoff AG2250 PLE080 gives 0.359 to 0.654 kgcm² across the ratios, not per ratio; the high end used"}
        rated_output_torque_Nm: {value: 115,      verified: true, source: "Beckhoff AG2250 PLE080: T2N 115 N·m"}
        peak_output_torque_Nm:  {value: 184,      verified: true, source: "Beckhoff AG2250 PLE080: T2B 184 N·m"}
        max_input_speed_rpm:    {value: 7000,     verified: true, source: "Beckhoff AG2250 PLE080: n1Limit 7000 rpm"}
      - ratio:                  {value: 5,        verified: true, source: "Beckhoff AG2250 PLE080 technical data"}
        efficiency:             {value: 0.96,     verified: false, source: "chosen from a range: Beckhoff AG2250 PLE080 gives 98 to 96 % across the ratios, not per ratio; the low end used"}
        input_inertia_kgm2:     {value: 0.654e-4, verified: false, source: "chosen from a range: Beckhoff AG2250 PLE080 gives 0.359 to 0.654 kgcm² across the ratios, not per ratio; the high end used"}
        rated_output_torque_Nm: {value: 110,      verified: true, source: "Beckhoff AG2250 PLE080: T2N 110 N·m"}
        peak_output_torque_Nm:  {value: 176,      verified: true, source: "Beckhoff AG2250 PLE080: T2B 176 N·m"}
        max_input_speed_rpm:    {value: 7000,     verified: true, source: "Beckhoff AG2250 PLE080: n1Limit 7000 rpm"}
      - ratio:                  {value: 7,        verified: true, source: "Beckhoff AG2250 PLE080 technical data"}
        efficiency:             {value: 0.96,     verified: false, source: "chosen from a range: Beckhoff AG2250 PLE080 gives 98 to 96 % across the ratios, not per ratio; the low end used"}
        input_inertia_kgm2:     {value: 0.654e-4, verified: false, source: "chosen from a range: Beckhoff AG2250 PLE080 gives 0.359 to 0.654 kgcm² across the ratios, not per ratio; the high end used"}
        rated_output_torque_Nm: {value: 65,       verified: true, source: "Beckhoff AG2250 PLE080: T2N 65 N·m"}
        peak_output_torque_Nm:  {value: 104,      verified: true, source: "Beckhoff AG2250 PLE080: T2B 104 N·m"}
        max_input_speed_rpm:    {value: 7000,     verified: true, source: "Beckhoff AG2250 PLE080: n1Limit 7000 rpm"}
      - ratio:                  {value: 8,        verified: true, source: "Beckhoff AG2250 PLE080 technical data"}
        efficiency:             {value: 0.96,     verified: false, source: "chosen from a range: Beckhoff AG2250 PLE080 gives 98 to 96 % across the ratios, not per ratio; the low end used"}
        input_inertia_kgm2:     {value: 0.654e-4, verified: false, source: "chosen from a range: Beckhoff AG2250 PLE080 gives 0.359 to 0.654 kgcm² across the ratios, not per ratio; the high end used"}
        rated_output_torque_Nm: {value: 50,       verified: true, source: "Beckhoff AG2250 PLE080: T2N 50 N·m"}
        peak_output_torque_Nm:  {value: 80,       verified: true, source: "Beckhoff AG2250 PLE080: T2B 80 N·m"}
        max_input_speed_rpm:    {value: 7000,     verified: true, source: "Beckhoff AG2250 PLE080: n1Limit 7000 rpm"}
      - ratio:                  {value: 10,       verified: true, source: "Beckhoff AG2250 PLE080 technical data"}
        efficiency:             {value: 0.96,     verified: false, source: "chosen from a range: Beckhoff AG2250 PLE080 gives 98 to 96 % across the ratios, not per ratio; the low end used"}
        input_inertia_kgm2:     {value: 0.654e-4, verified: false, source: "chosen from a range: Beckhoff AG2250 PLE080 gives 0.359 to 0.654 kgcm² across the ratios, not per ratio; the high end used"}
        rated_output_torque_Nm: {value: 38,       verified: true, source: "Beckhoff AG2250 PLE080: T2N 38 N·m"}
        peak_output_torque_Nm:  {value: 61,       verified: true, source: "Beckhoff AG2250 PLE080: T2B 61 N·m"}
        max_input_speed_rpm:    {value: 7000,     verified: true, source: "Beckhoff AG2250 PLE080: n1Limit 7000 rpm"}
