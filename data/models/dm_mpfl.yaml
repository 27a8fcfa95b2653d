# The Grand Challenge DM TKA knee (its OpenSim model imported where it lies, ../shared/geometry/grand-challenge-dm/
# beside the repository, given relative to this file) with the landmarks `trochlea mpfl` needs (docs/mpfl.md).
# Nothing from the DM folder is copied here.
#
# The landmarks are this project's estimates from the DM contact meshes (femoral component and patellar button)
# placed in trochlea's frames after import (femur: the knee joint's parent frame, X anterior, Y superior, Z lateral;
# patella: the patellofemoral joint's child frame); mm. There are no bone meshes, so the bony landmarks are placed
# by rules, not picked on bone:
# - medial_epicondyle: on the medial condyle's flexion axis, i.e. at the centre (x 0.0, y -1.0 mm) of a circle fitted
#   in the sagittal plane to the femoral component's posterior medial condyle (vertices with -35 < z < -25 mm,
#   x < -2 mm, y > -20 mm; radius 20.6 mm), and 4 mm medial of the component's medial-most vertex (z -40.9 mm) for
#   the bone's prominence.
# - schoettle_point: 5 mm posterior and 6 mm proximal of that epicondyle, 1 mm lateral (on the bone surface),
#   between the epicondyle and the adductor tubercle, where the MPFL's femoral footprint lies.
# - adductor_tubercle: 10.6 mm proximal of the Schoettle point (the MPFL footprint's mean distance distal to the
#   tubercle's apex in Fujino et al. 2013, KSSTA), 1 mm posterior and 1 mm lateral.
# - patella: the bone's medial and lateral edges 5 mm beyond the button's medial-most and lateral-most vertices
#   (z -/+19.1 mm) and 4 mm anterior of its base, the poles 23 mm above and below its centre (button diameter 38 mm).
# For comparison (not used): DM.osim's own 15 mPFL bundles start at (18.8, 10.5, -44.1) mm on average in this frame,
# 24 mm anterior and 5.5 mm proximal of the Schoettle point estimated here (its superficial MCL bundles start near
# (13, 14, -46) mm, and its lateral knee skin marker sits at x 21 mm), and insert on the patella at about
# (5, 2, -26) mm. The femoral estimates above are therefore rough: with bone meshes, place them on the bone.
opensim:
  model: ../../../shared/geometry/grand-challenge-dm/DM.osim
landmarks:
  femur:
    medial_epicondyle: [0, -1, -45]
    schoettle_point: [-5, 5, -44]
    adductor_tubercle: [-6, 15.6, -43]
  patella:
    medial_edge: [3, 0, -24]
    lateral_edge: [3, 0, 24]
    superior_pole: [2, 23, 0]
    inferior_pole: [2, -23, 0]
