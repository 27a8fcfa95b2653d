# Dome size and patellofemoral collateral ligament pre-strain (after the customised-TKR study, "Influence of
# patellar implantation", explicit FE in ANSYS), on the built-in knee. Units as in model files: mm, degrees.
# Schema: docs/studies.md.
#
# The paper ran a squat with OpenSim muscle forces and compared three dome sizes and four PF collateral ligament
# (PFCL) pre-strains. The squat does not exist yet, so this study runs the quasi-static passive flexion sweep
# 0-90 deg with the model file's constant quadriceps force (activity type `sweep`; switch to the squat when it
# lands). Compare trends, not magnitudes.
#
# Dome sizes (patellar_button.builtin): small is the paper's, 15 mm base radius (30 mm diameter) and 8 mm depth.
# The paper says only that the medium and large domes are scaled up from the small one, without their sizes; we
# scale the whole dome geometrically (depth in proportion to the radius, so the dome's sphere keeps its shape):
# medium 17.5 mm radius (35 mm diameter, the built-in button's size and a common catalogue size) and 9.33 mm deep;
# large 20 mm radius (40 mm diameter) and 10.67 mm deep. The nominal is the built-in button (35 mm, 8 mm deep).
#
# PFCL pre-strain: the paper's PFCL is one spring per side (2000 N/m); the built-in knee has three MPFL and three
# LPFL Blankevoort bundles, so each case sets the reference strain (the strain at the reference pose, 0 deg) of
# all six bundles to 0.1, 0.05, 0.01 or 0.001, keeping the built-in stiffness. The nominal keeps the built-in
# strains (MPFL 0.02/0.01/0.01, LPFL 0.01).
#
# Cases: the nominal; small, medium, large domes; four pre-strains: 8 cases.
name: Customised TKR dome size and PFCL pre-strain
description: >-
  The paper used a squat; the squat does not exist yet, so this runs the quasi-static passive flexion sweep
  0-90 deg. Medium and large domes are geometric scalings of the small one (our choice).
base_model: ../models/default.yaml

activity:
  type: sweep
  flexion_deg: {from: 0, to: 90, step: 1}

variations:
  - case:
      name: dome_small
      set: {patellar_button.builtin.base_diameter_mm: 30, patellar_button.builtin.dome_height_mm: 8}
  - case:
      name: dome_medium
      set: {patellar_button.builtin.base_diameter_mm: 35, patellar_button.builtin.dome_height_mm: 9.333}
  - case:
      name: dome_large
      set: {patellar_button.builtin.base_diameter_mm: 40, patellar_button.builtin.dome_height_mm: 10.667}
  - ofat:
      name: pfcl_prestrain
      paths:
        - ligaments[MPFL_proximal].reference_strain
        - ligaments[MPFL_central].reference_strain
        - ligaments[MPFL_distal].reference_strain
        - ligaments[LPFL_proximal].reference_strain
        - ligaments[LPFL_central].reference_strain
        - ligaments[LPFL_distal].reference_strain
      values: [0.1, 0.05, 0.01, 0.001]

outputs: [pf_contact_total_N, pf_contact_medial_N, pf_contact_lateral_N, patella_shift_mm, patella_tilt_deg,
          patella_spin_deg, patella_flexion_deg, boi, patellar_tendon_force_N, MPFL_central_force_N,
          LPFL_central_force_N]
