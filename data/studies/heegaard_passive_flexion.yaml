# Passive flexion 30-135 deg with a constant 40 N quadriceps force (after Heegaard et al. 1995, J Biomech
# 28:1265), on the built-in knee. Units as in model files: mm, degrees. Schema: docs/studies.md.
#
# Heegaard et al. flexed two cadaver knees passively from 30 to 135 deg under a constant 40 N quadriceps load and
# reported patellar kinematics, the patellar tendon / quadriceps force ratio (below 1 throughout, smallest near
# 90 deg) and the contact moving from the distal to the proximal patellar pole. The passive-flexion activity with
# time integration does not exist yet, so this study runs the quasi-static passive flexion sweep over the same
# range (activity type `sweep`; switch to the passive flexion when it lands). The built-in knee's quadriceps force
# is already 40 N; the study has a single case, the nominal.
name: Heegaard passive flexion 30-135 deg, 40 N quadriceps
description: >-
  Heegaard et al. 1995; the passive-flexion activity does not exist yet, so this runs the quasi-static sweep
  30-135 deg with the model's 40 N quadriceps force.
base_model: ../models/default.yaml

activity:
  type: sweep
  flexion_deg: {from: 30, to: 135, step: 1}

variations: []

outputs: [pt_quad_ratio, patellar_tendon_force_N, pf_contact_total_N, pf_contact_y_mm, patella_flexion_deg,
          patella_tilt_deg, patella_spin_deg, patella_shift_mm, boi]
