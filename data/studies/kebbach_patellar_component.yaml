# Patellar component thickness and position (after Kebbach et al. 2020, Materials 13:2365), on the built-in knee.
# Units as in model files: mm, degrees. Schema: docs/studies.md.
#
# Kebbach et al. simulated a dynamic squat (0-90 deg) in a musculoskeletal model. The squat is not available yet,
# so this study runs the quasi-static passive flexion sweep 0-90 deg of the built-in knee (constant quadriceps
# force from the model file): compare trends and signs with the paper, not magnitudes.
#
# Cases: the nominal; thickness +-2 mm, superior-inferior +-3 mm, medial-lateral +-3 mm, tilt, spin and flexion
# +-5 deg one at a time (12); +2 mm thickness combined with each of the five positioning factors (10): 23 cases.
name: Kebbach 2020 patellar component thickness and positioning
description: >-
  Kebbach et al. 2020 used a squat; the squat is not available yet, so this runs the quasi-static passive
  flexion sweep 0-90 deg.
base_model: ../models/default.yaml

activity:
  type: sweep
  flexion_deg: {from: 0, to: 90, step: 1}

variations:
  - ofat: {path: patellar_button.thickness_mm, delta: 2}
  - ofat: {path: patellar_button.superior_inferior_mm, delta: 3}
  - ofat: {path: patellar_button.medial_lateral_mm, delta: 3}
  - ofat: {path: patellar_button.tilt_deg, delta: 5}
  - ofat: {path: patellar_button.spin_deg, delta: 5}
  - ofat: {path: patellar_button.flexion_deg, delta: 5}
  - couple:
      hold: {path: patellar_button.thickness_mm, offset: 2}
      vary:
        - {path: patellar_button.superior_inferior_mm, delta: 3}
        - {path: patellar_button.medial_lateral_mm, delta: 3}
        - {path: patellar_button.tilt_deg, delta: 5}
        - {path: patellar_button.spin_deg, delta: 5}
        - {path: patellar_button.flexion_deg, delta: 5}

# The default outputs (docs/studies.md) and the central MPFL and LPFL bundles' forces (Kebbach: MPFL 3 x 2500 N,
# LPFL 3 x 2000 N per unit strain).
outputs: [pf_contact_total_N, pf_contact_medial_N, pf_contact_lateral_N, patella_shift_mm, patella_tilt_deg,
          patella_spin_deg, boi, patellar_tendon_force_N, MPFL_central_force_N, LPFL_central_force_N]
