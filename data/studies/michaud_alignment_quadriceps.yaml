# Component malalignment and quadriceps direction (after Michaud et al., TKA patellar tracking), on the built-in knee.
# Units as in model files: mm, degrees. Schema: docs/studies.md.
#
# Michaud et al. drove a seated extension 80 -> 10 -> 80 deg with a quadriceps actuator and reported the bisect
# offset index, patellar tilt and PF contact (total, medial, lateral) for: femoral varus/valgus 3 deg, tibial
# varus/valgus 3 deg, femoral internal/external rotation 4 deg, and three quadriceps directions (QTAx 0 deg, the
# reference; QTAx 43 deg, malaligned; toward the ASIS). This study runs the same protocol, trochlea's
# `seated-extension` activity (femur horizontal, tibia free under gravity, quadriceps force tracking flexion
# 80 -> 10 -> 80 deg at 20 deg/s), on the built-in knee. Curves are against time (s) over the cycle; compare trends
# and signs, not magnitudes.
#
# Quadriceps directions (the model's `quadriceps.toward_femur_point_mm`, a femur-frame point the tendon runs toward;
# no new model parameter is needed). The built-in knee's line, from the patellar insertion at the reference pose
# ([56, 43, 0] mm in the femur frame) toward [20, 250, 0], lies in the sagittal plane, inclined 9.9 deg posteriorly:
# this is QTAx 0 (the nominal). We read QTAx as the tendon's angle from the femoral long axis (Y) in the frontal
# plane, lateral positive, keeping the sagittal inclination: QTAx 43 runs toward [56 - 36, 43 + 207 cos 43,
# 207 sin 43] = [20, 194.39, 141.17]. The ASIS case runs toward an estimated anterior superior iliac spine of the
# built-in knee's (virtual) subject, [60, 450, 90] mm: 450 mm proximal, 90 mm lateral (a frontal-plane angle of
# 12.5 deg from the insertion, about a normal Q angle). Both are this project's assumptions for the built-in knee,
# not Michaud's subject geometry, which is not available.
#
# Cases: the nominal; femoral varus/valgus +-3 deg (+ valgus); tibial varus/valgus +-3 deg; femoral
# internal/external rotation +-4 deg (+ external); the QTAx 43 and ASIS quadriceps directions: 9 cases.
#
# The tibia is free (12 DOF with the patella), so the tibial varus/valgus of the insert moves the tibia and the
# patellar tendon's insertion through the tibiofemoral contact.
name: Michaud component malalignment and quadriceps direction
description: >-
  Michaud et al.'s seated extension 80-10-80 deg at 20 deg/s, quadriceps force tracking the flexion, on the
  built-in knee with the tibia free.
base_model: ../models/default.yaml

activity:
  type: seated-extension
  flexion_deg: {from: 80, to: 10}
  speed_deg_per_s: 20
  stop_on_lift_off: false   # malaligned components unload a condyle (read tf_contact_medial/lateral_N)

variations:
  - ofat: {path: femoral_component.varus_valgus_deg, delta: 3}
  - ofat: {path: tibial_insert.varus_valgus_deg, delta: 3}
  - ofat: {path: femoral_component.internal_external_deg, delta: 4}
  - case:
      name: quadriceps_QTAx43
      set: {quadriceps.toward_femur_point_mm: [20, 194.39, 141.17]}
  - case:
      name: quadriceps_ASIS
      set: {quadriceps.toward_femur_point_mm: [60, 450, 90]}

outputs: [tf_contact_medial_N, tf_contact_lateral_N, boi, patella_tilt_deg, patella_shift_mm, patella_spin_deg, pf_contact_total_N, pf_contact_medial_N,
          pf_contact_lateral_N, patellar_tendon_force_N, MPFL_central_force_N, LPFL_central_force_N]
