# trochlea built-in knee: a right total knee arthroplasty with the built-in parametric implant.
# Units: lengths mm, angles degrees, forces N, masses kg, moduli MPa, inertia kg*mm^2, gravity mm/s^2.
# Frames (DESIGN.md section 4): femur frame = ground, X anterior, Y superior, Z lateral; origin midway between
# the epicondyles. Landmarks and path points are in their own body's frame (mm); the tibia and patella frames
# are parallel to the femur frame when their angles are zero.
# The landmark positions are the project's own design for the built-in knee (not taken from any subject).
name: built-in TKA knee (right)
side: right
gravity_mm_per_s2: [0, -9810, 0]

bodies:
  tibia:
    mass_kg: 3.5
    com_mm: [0, -180, 0]
    inertia_kg_mm2: [45000, 3500, 45000]
    landmarks:
      tubercle: [32, -22, 4]
  patella:
    mass_kg: 0.035
    com_mm: [6, 0, 0]
    inertia_kg_mm2: [6, 4, 6]
    landmarks:
      superior_pole: [8, 21, 0]
      inferior_pole: [6, -21, 0]
      medial_edge: [2, 0, -22]
      lateral_edge: [2, 0, 22]
  femur:
    landmarks:
      medial_epicondyle: [0, 0, -40]
      lateral_epicondyle: [0, 0, 40]
      adductor_tubercle: [-6, 14, -38]
      schoettle_point: [-3, 8, -39]

# Tibia prescribed in this activity: flexion about femoral Z through the axis point (the transepicondylar axis); the insert's dishes touch the condyles.
tibia_path:
  axis:
    point_mm: [0, 0, 0]
    tibia_origin_at_zero_mm: [0, -20.2, 0]

# Reference pose: ligament reference strains are measured here; the patella pose is also the first guess.
reference_pose:
  flexion_deg: 0
  patella:
    flexion_deg: 0
    spin_deg: 0
    tilt_deg: 0
    position_mm: [48, 22, 0]

femoral_component:
  builtin:
    posterior_radius_mm: 20
    distal_radius_mm: 40
    flange_height_mm: 35
    width_mm: 64
    sulcus_angle_deg: 140
    lateral_facet_height_mm: 7
    medial_facet_height_mm: 5
    notch_width_mm: 18
  varus_valgus_deg: 0
  internal_external_deg: 0
  material: {youngs_modulus_MPa: 193000, poisson_ratio: 0.29}

tibial_insert:
  builtin: {}
  varus_valgus_deg: 0
  material: {youngs_modulus_MPa: 550, poisson_ratio: 0.46}

patellar_button:
  builtin:
    base_diameter_mm: 35
    dome_height_mm: 8
    base_thickness_mm: 2
  base_centre_mm: [0, 0, 0]
  thickness_mm: 0
  superior_inferior_mm: 0
  medial_lateral_mm: 0
  tilt_deg: 0
  spin_deg: 0
  flexion_deg: 0
  material: {youngs_modulus_MPa: 550, poisson_ratio: 0.46}

pf_contact:
  hunt_crossley_damping_s_per_m: 0.5
  use_mesh_curvature: true

quadriceps:
  force_N: 40
  insertion_mm: [8, 21, 0]          # on the patella (superior pole)
  toward_femur_point_mm: [20, 250, 0]
  wrap_cylinder:
    centre_mm: [3.5, 19.7, 0]
    axis: [0, 0, 1]
    radius_mm: 34

# Stiffness: Blankevoort bundles in N per unit strain. MPFL/LPFL stiffness after Kebbach et al. 2020.
ligaments:
  - {name: PT_medial,  group: patellar_tendon, law: blankevoort, stiffness_N: 30000, reference_strain: 0.01,
     path: [{body: patella, point_mm: [5, -20, -8]}, {body: tibia, point_mm: [32, -22, -4]}]}
  - {name: PT_central, group: patellar_tendon, law: blankevoort, stiffness_N: 30000, reference_strain: 0.01,
     path: [{body: patella, point_mm: [5, -21, 0]}, {body: tibia, point_mm: [32, -22, 4]}]}
  - {name: PT_lateral, group: patellar_tendon, law: blankevoort, stiffness_N: 30000, reference_strain: 0.01,
     path: [{body: patella, point_mm: [5, -20, 8]}, {body: tibia, point_mm: [32, -22, 12]}]}
  - {name: MPFL_proximal, group: MPFL, law: blankevoort, stiffness_N: 2500, reference_strain: 0.02,
     path: [{body: femur, point_mm: [-3, 8, -39]}, {body: patella, point_mm: [2, 8, -21]}]}
  - {name: MPFL_central, group: MPFL, law: blankevoort, stiffness_N: 2500, reference_strain: 0.01,
     path: [{body: femur, point_mm: [-3, 8, -39]}, {body: patella, point_mm: [2, 4, -22]}]}
  - {name: MPFL_distal, group: MPFL, law: blankevoort, stiffness_N: 2500, reference_strain: 0.01,
     path: [{body: femur, point_mm: [-3, 8, -39]}, {body: patella, point_mm: [2, 0, -22]}]}
  - {name: LPFL_proximal, group: LPFL, law: blankevoort, stiffness_N: 2000, reference_strain: 0.01,
     path: [{body: femur, point_mm: [0, 4, 39]}, {body: patella, point_mm: [2, 6, 21]}]}
  - {name: LPFL_central, group: LPFL, law: blankevoort, stiffness_N: 2000, reference_strain: 0.01,
     path: [{body: femur, point_mm: [0, 4, 39]}, {body: patella, point_mm: [2, 2, 22]}]}
  - {name: LPFL_distal, group: LPFL, law: blankevoort, stiffness_N: 2000, reference_strain: 0.01,
     path: [{body: femur, point_mm: [0, 4, 39]}, {body: patella, point_mm: [2, -2, 21]}]}

  # Tibiofemoral ligaments of the built-in knee (a cruciate-retaining TKA: no ACL). Stiffness (N per unit strain)
  # and reference strain at the reference pose (upright, 0 deg) from Kebbach et al. 2020 (Materials 13:2365,
  # ../shared/reference/ligaments_kebbach2020.csv); the attachment points are the project's own design on the
  # built-in geometry (femur frame: origin midway between the epicondyles; tibia frame: the insert's dish centres
  # at y = 0). Kebbach list no separate deep MCL: the posterior MCL bundle is the deepest here.
  - {name: PCL_anterior, group: PCL, law: blankevoort, stiffness_N: 3000, reference_strain: -0.10,
     path: [{body: femur, point_mm: [2, -4, -8]}, {body: tibia, point_mm: [-20, -6, -1]}]}
  - {name: PCL_posterior, group: PCL, law: blankevoort, stiffness_N: 1500, reference_strain: -0.03,
     path: [{body: femur, point_mm: [-6, -2, -10]}, {body: tibia, point_mm: [-22, -10, 0]}]}
  - {name: MCL_anterior, group: MCL, law: blankevoort, stiffness_N: 1500, reference_strain: 0.04,
     path: [{body: femur, point_mm: [2, 3, -40]}, {body: tibia, point_mm: [10, -50, -28]}]}
  - {name: MCL_central, group: MCL, law: blankevoort, stiffness_N: 1500, reference_strain: 0.04,
     path: [{body: femur, point_mm: [0, 2, -41]}, {body: tibia, point_mm: [4, -52, -30]}]}
  - {name: MCL_posterior, group: MCL, law: blankevoort, stiffness_N: 1500, reference_strain: 0.02,
     path: [{body: femur, point_mm: [-3, 2, -40]}, {body: tibia, point_mm: [-4, -48, -31]}]}
  - {name: LCL_anterior, group: LCL, law: blankevoort, stiffness_N: 2250, reference_strain: -0.25,
     path: [{body: femur, point_mm: [2, 2, 40]}, {body: tibia, point_mm: [-2, -42, 38]}]}
  - {name: LCL_posterior, group: LCL, law: blankevoort, stiffness_N: 2250, reference_strain: 0.08,
     path: [{body: femur, point_mm: [-2, 2, 40]}, {body: tibia, point_mm: [-8, -42, 38]}]}
  - {name: OPL_proximal, group: OPL, law: blankevoort, stiffness_N: 1250, reference_strain: 0.06,
     path: [{body: femur, point_mm: [-18, 20, -10]}, {body: tibia, point_mm: [-24, -10, -14]}]}
  - {name: OPL_distal, group: OPL, law: blankevoort, stiffness_N: 1500, reference_strain: 0.04,
     path: [{body: femur, point_mm: [-18, 16, -14]}, {body: tibia, point_mm: [-24, -14, -18]}]}
  - {name: pCAP_lateral, group: pCAP, law: blankevoort, stiffness_N: 2500, reference_strain: 0.05,
     path: [{body: femur, point_mm: [-18, 18, 22]}, {body: tibia, point_mm: [-24, -8, 22]}]}
  - {name: pCAP_medial, group: pCAP, law: blankevoort, stiffness_N: 2500, reference_strain: 0.05,
     path: [{body: femur, point_mm: [-18, 18, -22]}, {body: tibia, point_mm: [-24, -8, -22]}]}
  - {name: APL, group: APL, law: blankevoort, stiffness_N: 1500, reference_strain: 0.04,
     path: [{body: femur, point_mm: [-14, 14, 28]}, {body: tibia, point_mm: [-22, -14, 34]}]}

# Tibiofemoral contact: elastic foundation between the femoral component and the insert (DESIGN.md section 6).
# Layer values of the Grand Challenge DM TKA model (E 46.3 MPa, nu 0.46, 5 mm each side), used here for want of
# values for the built-in parts.
tf_contact:
  youngs_modulus_MPa: 46.3
  poisson_ratio: 0.46
  femoral_thickness_mm: 5
  insert_thickness_mm: 5
  max_proximity_mm: 5
  law: linear
  hunt_crossley_damping_s_per_m: 20   # Hunt-Crossley; ~ restitution 0.7 at 2 cm/s (engine/ModelDescription.h)

activity:
  type: sweep
  flexion_deg: {from: 0, to: 120, step: 1}

# Hill-type quadriceps bundles (forces/HillMuscle.h), used by the squat activity (the sweep loads the patella with
# the `quadriceps` line above).
# F_max, optimal fibre length, tendon slack length and pennation: Rajagopal et al. 2016 (IEEE Trans Biomed Eng
# 63:2068; the OpenSim model Rajagopal2015.osim: recfem_r, vasint_r, vaslat_r, vasmed_r). That model has one vastus
# medialis: its F_max is split equally between the longus and obliquus bundles here (the project's choice), which keep
# its other parameters. Paths are the project's own design on this knee. At the patella every line of action lies
# 10 deg posterior of +Y in the sagittal plane; in the frontal plane rectus femoris runs 3 deg and vastus
# intermedius 6 deg lateral (along the femoral shaft), and femoral via points set the pull of the others: vastus
# lateralis 14 deg lateral, medialis longus 15 deg medial, obliquus 49 deg medial (roughly the fibre angles reported
# by Lieb & Perry 1968), their proximal segments along the shaft. Each origin sits at the distance that puts the
# fibre at 0.75 optimal lengths in the reference pose (full extension). Wrapping: every bundle wraps over the
# quadriceps section's cylinder (`wrap: quadriceps`, the femoral component's anterior-distal surface) where a
# straight segment would pass through it in flexion; no bundle wraps in the reference pose.
muscles:
  - {name: rectus_femoris, max_isometric_force_N: 2191.7, optimal_fibre_length_mm: 75.9, tendon_slack_length_mm: 448.5,
     pennation_deg: 12.43, wrap: quadriceps,
     path: [{body: femur, point_mm: [-31.2, 537.7, 25.9]}, {body: patella, point_mm: [8, 21, 0]}]}
  - {name: vastus_intermedius, max_isometric_force_N: 1697.4, optimal_fibre_length_mm: 99.3,
     tendon_slack_length_mm: 202.2, pennation_deg: 3.62, wrap: quadriceps,
     path: [{body: femur, point_mm: [6.3, 313.8, 28.5]}, {body: patella, point_mm: [6, 21, 0]}]}
  - {name: vastus_lateralis, max_isometric_force_N: 5148.8, optimal_fibre_length_mm: 99.4,
     tendon_slack_length_mm: 220.6, pennation_deg: 14.49, wrap: quadriceps,
     path: [{body: femur, point_mm: [4, 324.8, 46.7]}, {body: femur, point_mm: [45.6, 88.8, 21.9]},
            {body: patella, point_mm: [6, 19, 10]}]}
  - {name: vastus_medialis_longus, max_isometric_force_N: 1373.9, optimal_fibre_length_mm: 96.8,
     tendon_slack_length_mm: 199.9, pennation_deg: 24.19, wrap: quadriceps,
     path: [{body: femur, point_mm: [9.2, 295, 0.9]}, {body: femur, point_mm: [45.6, 88.6, -20.8]},
            {body: patella, point_mm: [6, 19, -8]}]}
  - {name: vastus_medialis_obliquus, max_isometric_force_N: 1373.9, optimal_fibre_length_mm: 96.8,
     tendon_slack_length_mm: 199.9, pennation_deg: 24.19, wrap: quadriceps,
     path: [{body: femur, point_mm: [9, 277.9, -22]}, {body: femur, point_mm: [48, 56.8, -45.2]},
            {body: patella, point_mm: [4, 12, -19]}]}
