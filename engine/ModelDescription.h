// The validated knee model in SI units (m, rad, N, kg, s, Pa): what a model file says, after parsing and checking.
// Frames (right knee): X anterior, Y superior, Z lateral; the femur frame F is ground. See DESIGN.md section 4.
#pragma once

#include <SimTKcommon.h>

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace trochlea {

using SimTK::Vec3;

enum class Side { Right, Left };
enum class BodyId { Femur, Tibia, Patella };
const char* bodyName(BodyId b);

// Mass properties of a rigid body, in its own body frame: mass (kg), centre of mass (m), principal central
// moments of inertia about the body axes (kg m^2).
struct MassProperties {
    double mass_kg = 0;
    Vec3 p_BCom{0};
    Vec3 inertia_Bcom_kgm2{0};
};

// Patellar pose relative to the femur, clinical angles (rad): flexion, spin (+ lateral: distal pole moves
// laterally), tilt (+ lateral: lateral facet moves posteriorly), a body-fixed Z-X-Y sequence; and the position of
// the patellar origin in the femur frame (m). knee/ maps these to the mobilizer's coordinates.
struct PatellaPose {
    double flexion = 0, spin = 0, tilt = 0;
    Vec3 p_FP{0};
};

// Tibiofemoral pose (Grood & Suntay): flexion about femoral Z, adduction about the floating axis, internal
// rotation about tibial Y (rad); translation of the tibial origin in the femur frame (m).
struct TibiaPose {
    double flexion = 0, adduction = 0, internal_rotation = 0;
    Vec3 p_FT{0};
};

// How the prescribed tibia moves with flexion in the foundation's sweep.
struct TibiaPath {
    enum class Kind { Axis, Table };
    Kind kind = Kind::Axis;
    // Axis: rotation by the flexion angle about femoral Z through p_F_axis; the tibial origin is at
    // p_FT_at_zero when flexion is 0.
    Vec3 p_F_axis{0};
    Vec3 p_FT_at_zero{0};
    // Table: rows sorted by flexion, linearly interpolated, flexion outside the table is an error.
    std::vector<TibiaPose> rows;
};

// Where a mesh comes from and how it is placed in its body: a built-in part or a file, the file's length unit,
// and the placing frame M of the mesh in the body frame B (before the implant placement offsets).
struct MeshSource {
    enum class Kind { Builtin, File };
    Kind kind = Kind::Builtin;
    std::string path;          // File: absolute path
    double unit_to_m = 1e-3;   // File: 1 for metres, 1e-3 for millimetres
    SimTK::Transform X_BM;     // placing frame of the mesh in its body
};

// Built-in parametric femoral component (articular surface only), lengths in m, angles in rad.
struct FemoralComponentParams {
    double posterior_radius = 0.020;        // sagittal radius of the posterior condyles, centred on the femoral origin
    double distal_radius = 0.040;           // sagittal radius of the distal condyles
    double distal_posterior_transition = SimTK::convertDegreesToRadians(10.0);  // from -Y toward -X
    double posterior_arc_end = SimTK::convertDegreesToRadians(135.0);          // from -Y toward -X, proximal end
    double flange_height = 0.035;           // straight anterior flange above the anterior end of the distal arc
    double width = 0.064;                   // medial-lateral width
    double sulcus_angle = SimTK::convertDegreesToRadians(140.0);
    double lateral_facet_height = 0.007;    // lateral facet crest above the sulcus
    double medial_facet_height = 0.005;     // medial facet crest above the sulcus
    double sulcus_ml_offset = 0.0;          // sulcus position along Z (+ lateral)
    double condyle_ml_offset = 0.020;       // condyle centres at +/- this along Z
    double condyle_coronal_radius = 0.025;  // coronal radius of each condyle
    double notch_width = 0.018;             // intercondylar notch width (a gap in the surface)
    int sagittal_divisions = 200;
    int ml_divisions = 64;
};

// Built-in tibial insert (articular surface): two dished compartments, lengths in m.
struct TibialInsertParams {
    double compartment_ml_offset = 0.022;   // compartment centres at +/- this along Z
    double sagittal_dish_radius = 0.070;
    double coronal_dish_radius = 0.035;
    double width = 0.072;                   // medial-lateral
    double depth = 0.048;                   // anterior-posterior
    int divisions = 48;
};

// Built-in dome patellar button: a spherical cap on a short cylinder; the articular side faces -X of the patella.
struct DomeButtonParams {
    double base_diameter = 0.035;
    double dome_height = 0.008;
    double base_thickness = 0.002;          // cylinder between the resection plane and the dome's base
    int divisions = 48;
    double sphereRadius() const {           // R = (a^2 + h^2) / (2h), a the base radius
        const double a = 0.5 * base_diameter;
        return (a * a + dome_height * dome_height) / (2 * dome_height);
    }
};

// Placement of the femoral component relative to the femur, about the femoral origin (rad, m).
struct FemoralPlacement {
    double varus_valgus = 0;       // + valgus, about femoral X
    double internal_external = 0;  // + external, about femoral Y
    Vec3 offset{0};                // translation in the femur frame
};

// Placement of the tibial insert relative to the tibia, about the tibial origin (rad).
struct TibialPlacement {
    double varus_valgus = 0;       // + valgus, about tibial X
    double posterior_slope = 0;    // + posterior slope, about tibial Z
};

// Placement of the patellar button relative to the patella, about the centre of the button's base (rad, m).
struct PatellarPlacement {
    double thickness = 0;          // + thicker: the apex moves along -X (posterior, toward the femur)
    double superior_inferior = 0;  // + superior, along patellar Y
    double medial_lateral = 0;     // + lateral, along patellar Z (mirrored for a left knee)
    double tilt = 0;               // about patellar Y, + lateral tilt
    double spin = 0;               // about patellar X, + lateral spin
    double flexion = 0;            // about patellar Z, + flexion
};

struct Material {
    double youngs_modulus_pa = 0;
    double poisson_ratio = 0;
};

struct FemoralComponent {
    std::optional<FemoralComponentParams> builtin;  // set when the built-in part is used
    MeshSource mesh;                                // Builtin or File
    FemoralPlacement placement;
    Material material{193e9, 0.29};                 // CoCr
    std::vector<Vec3> trochlear_sulcus_M;           // sulcus polyline in the mesh frame (m); built-in: generated
};

struct TibialInsert {
    std::optional<TibialInsertParams> builtin;
    MeshSource mesh;
    TibialPlacement placement;
    Material material{550e6, 0.46};                 // UHMWPE
};

struct PatellarButton {
    std::optional<DomeButtonParams> builtin;
    MeshSource mesh;                                // File: the sphere is fitted to its articular surface
    PatellarPlacement placement;
    Material material{550e6, 0.46};
    Vec3 p_B_base_centre{0};                        // centre of the button's base in the patella frame (m)
};

struct PathPoint {
    BodyId body = BodyId::Femur;
    Vec3 station_B{0};  // m, in the body frame
};

// An analytic cylinder fixed in a body that a bundle's path segments wrap over (forces/CylinderWrap.h: each segment
// the shorter way around, only while its straight line would cut it): a point on the axis and the axis direction
// in the body frame, and the radius (m).
struct BundleWrapCylinder {
    BodyId body = BodyId::Tibia;
    Vec3 centre_B{0};
    Vec3 axis_B{0, 0, 1};   // unit
    double radius = 0;
};

// A ligament bundle or tendon line: Blankevoort 1991 or a tension-only linear spring-damper, along a path of
// points (origin, via points, insertion) fixed in bodies.
struct BundleDescription {
    enum class Law { Blankevoort, SpringDamper };
    std::string name;
    std::string group;                    // e.g. "MPFL", "LPFL", "patellar_tendon"
    Law law = Law::Blankevoort;
    std::vector<PathPoint> path;          // at least two points
    double stiffness = 0;                 // Blankevoort: N per unit strain; SpringDamper: N/m
    std::optional<double> slack_length_m;     // given directly, or
    std::optional<double> reference_strain;   // strain in the model's reference pose: l0 = l_ref / (1 + eps_ref)
    double transition_strain = 0.06;      // Blankevoort only
    double damping = 0.003;               // Blankevoort: N s (per unit strain rate); SpringDamper: N s/m
    std::vector<std::string> wrap_surfaces;  // names in ModelDescription::wrap_surfaces (not yet used by forces)
    std::optional<BundleWrapCylinder> wrap_cylinder;  // the model file's `wrap:` (every segment may wrap)
};

// A cylinder fixed in the femur that a muscle's path wraps over (CylinderWrap.h): centre and axis in the femur
// frame, radius in m.
struct FemoralWrapCylinder {
    Vec3 centre_F{0};
    Vec3 axis_F{0, 0, 1};
    double radius = 0;
    Vec3 side_F{0};  // zero: the shorter way around; else the side it wraps on (OpenSim quadrant, CylinderWrap.h)
};

// A Hill-type muscle crossing the knee, with OpenSim's parameters (Millard 2012 or Thelen 2003), its path in the
// trochlea body frames and the wrap surfaces it uses. From the OpenSim importer or a model file's `muscles:`
// section (type "HillMuscle"); forces/HillMuscle.h is its force element (the squat drives it; knee/Squat.h).
struct MuscleDescription {
    std::string name;
    std::string type;                     // e.g. "Millard2012EquilibriumMuscle"
    std::vector<PathPoint> path;
    std::vector<std::string> wrap_surfaces;
    double max_isometric_force = 0;       // N
    double optimal_fiber_length = 0;      // m
    double tendon_slack_length = 0;       // m
    double pennation_angle_at_optimal = 0;  // rad
    std::optional<FemoralWrapCylinder> wrap_cylinder;  // model file `wrap`: every segment may wrap over it
};

// The direction of the quadriceps bundles' resultant pull on the patella, set three ways as in Michaud et al.
// (forces/MuscleLineOfAction.h): the bundles' own paths (Anatomy), a quadriceps tendon angle QTAx (rad, the
// resultant's angle from the femoral +Y axis in the frontal Y-Z plane, lateral positive), or toward a femoral
// point (e.g. the ASIS, m in the femur frame).
struct MuscleLineOfAction {
    enum class Kind { Anatomy, Qtax, TowardPoint };
    Kind kind = Kind::Anatomy;
    double qtax = 0;       // rad
    Vec3 point_F{0};       // m
};

// An analytic wrap surface fixed in a body: an ellipsoid (radii along W's axes) or a cylinder (axis W's Z, centred
// at W's origin). quadrant as in OpenSim ("all", "x", "-y", ...). Lengths m.
struct WrapSurfaceDescription {
    enum class Kind { Ellipsoid, Cylinder };
    std::string name;
    Kind kind = Kind::Ellipsoid;
    BodyId body = BodyId::Femur;
    SimTK::Transform X_BW;
    Vec3 radii{0};                        // Ellipsoid
    double radius = 0, length = 0;        // Cylinder
    std::string quadrant = "all";
    std::vector<std::string> used_by;     // bundle and muscle names
};

// One side of an elastic-foundation contact pair: a mesh placed in a body, its layer's material and thickness.
struct ContactSurfaceDescription {
    std::string name;
    BodyId body = BodyId::Femur;
    MeshSource mesh;                      // Kind::File
    Material material;
    double thickness = 0;                 // m
    std::size_t triangles = 0;            // as counted in the file (0 when the format is not read)
};

// A mesh-to-mesh elastic-foundation contact (Smith et al. 2018; DESIGN.md section 6): rays from the casting mesh
// into the target within [min, max] proximity (m); linear or nonlinear pressure-depth law; lumped thickness.
struct ContactPairDescription {
    std::string name;
    ContactSurfaceDescription casting, target;
    double min_proximity = 0, max_proximity = 0.01;
    bool nonlinear = false;
    bool lumped = true;
};

// A constant-magnitude quadriceps pull on the patella along a line.
struct QuadricepsLoad {
    enum class Line { TowardFemurPoint, FixedDirection };
    double force_N = 40;                  // Heegaard et al. 1995
    Vec3 p_P_insertion{0};                // on the patella (m)
    Line line = Line::TowardFemurPoint;
    Vec3 p_F_origin{0};                   // TowardFemurPoint: femoral point the tendon runs toward (m)
    Vec3 direction_F{0, 1, 0};            // FixedDirection: unit vector in the femur frame
    // Optional wrap cylinder (femur frame) the tendon wraps over in flexion.
    bool wrap = false;
    Vec3 wrap_centre_F{0};
    Vec3 wrap_axis_F{0, 0, 1};
    double wrap_radius = 0;
    Vec3 wrap_side_F{0};                  // zero: the shorter way around; else the side it wraps on (OpenSim quadrant)
};

// One point of a cartilage separator: a position on the trochlea and its outward unit normal, femur frame (m).
struct SeparatorPoint {
    Vec3 p_F{0};
    Vec3 n_F{1, 0, 0};
};

// The cartilage separator (MPFL report; issue 7 part 3; contact/CartilageSeparator.h): points with outward normals
// fixed in the femur that push a sphere fixed in the patella away along their normals when its surface comes
// closer than the clearance. Law per point: F = k (clearance - gap)^n (1 + c ddelta/dt), tension-free. SI.
struct CartilageSeparatorModel {
    enum class Points { Given, FemoralComponent };
    Points source = Points::Given;        // FemoralComponent: the femoral mesh's vertices (area-weighted normals)
    std::vector<SeparatorPoint> points;   // Given: femur frame, m, unit normals
    double clearance = 0.001;             // m
    double stiffness = 0;                 // N / m^exponent, per point
    double exponent = 2;                  // n >= 1
    double damping = 0;                   // c in s/m
    std::optional<Vec3> sphere_centre_P;  // patellar sphere (m, patella frame); absent: the button's sphere
    std::optional<double> sphere_radius;  // m
};

struct PfContactModel {
    double hunt_crossley_damping = 0.5;   // c_H in s/m: F = F_hertz (1 + 1.5 c_H ddelta/dt)
    bool use_mesh_curvature = true;       // Hertz with the femoral surface's local curvature (else sphere radius only)
    // Sphere: one Hertz force per connected contact region at its deepest point (false), or the distributed
    // Hertz-consistent pressure integrated over the overlapping triangles (true; contact/SphereMeshContactForce.h),
    // continuous where regions join or part.
    bool distributed_pressure = false;
    // Which PF contact: Sphere (the button's sphere against the femoral mesh, Hertz per region) or Mesh (the
    // button mesh against the femoral mesh, elastic foundation as the TF contact, contact/PfMeshContact.h: the
    // button's polyethylene layer, modulus and Poisson ratio from patellar_button.material, on a rigid component;
    // c_H above as the per-triangle Hunt-Crossley damping). use_mesh_curvature is a Sphere option only.
    // Separator: the cartilage separator (contact/CartilageSeparator.h), its parameters in `separator`.
    enum class Model { Sphere, Mesh, Separator };
    Model model = Model::Sphere;
    double layer_thickness = 0;           // m, Mesh: 0 takes the button mesh's extent along its cap axis
    double max_proximity = 0.002;         // m, Mesh: depths accepted along the rays, [0, max]
    bool nonlinear = false;               // Mesh: P = -K ln(1 - d/h) instead of K d/h
    CartilageSeparatorModel separator;    // Model::Separator
};

// The tibiofemoral elastic-foundation contact between the femoral component and the tibial insert (DESIGN.md
// section 6): the lumped layer's modulus, Poisson ratio and the two layer thicknesses, the proximity window of the
// rays and the pressure law. Defaults: the Grand Challenge DM TKA values (Smith et al. 2018's model parameters).
struct TfContactModel {
    double youngs_modulus_pa = 46.3e6;
    double poisson_ratio = 0.46;
    double femoral_thickness = 0.005;   // m
    double insert_thickness = 0.005;    // m
    double min_proximity = 0;           // m
    double max_proximity = 0.005;       // m
    bool nonlinear = false;             // P = -K ln(1 - d/h) instead of K d/h
    // Hunt-Crossley damping c_H (s/m): P (1 + 1.5 c_H dd/dt). 20 s/m gives a coefficient of restitution of about
    // 0.7 for 2 cm/s impacts (c_H ~ 3 (1 - e) / (2 v), Hunt & Crossley 1975; polyethylene e ~ 0.6-0.8).
    double hunt_crossley_damping = 20;
};

struct SweepActivity {
    double flexion_from = 0;
    double flexion_to = SimTK::convertDegreesToRadians(120.0);
    double flexion_step = SimTK::convertDegreesToRadians(1.0);
};

// The model's activity section: which activity `run` performs by default and its parameters. A dynamic activity
// uses `sweep`'s from/to as its flexion range when `type` names it and range_given (the file's section or the
// command line), else its own default range (passive flexion 0 -> 120 deg, seated extension 80 -> 10 -> 80 deg).
// The knee rig of the squat (knee/Squat.h; the file's activity.squat): body weight, the share of it at this leg's
// ankle, the ankle centre (tibia frame) and hip centre (femur frame) whose line carries the ankle load, and the
// tracking controller's gains on the flexion error and its rate. SI (N, m, N/rad, N s/rad).
struct SquatRig {
    static constexpr double kStandardGravity = 9.81;  // m/s^2: body weight = mass x this
    double body_weight_N = 75 * kStandardGravity;
    double share = 0.5;                  // two-legged squat
    Vec3 ankle_T{0, -0.380, 0};          // 380 mm below the tibial origin
    Vec3 hip_F{0, 0.440, 0};             // 440 mm above the femoral origin
    double kp_N_per_rad = 10000;
    double kd_Ns_per_rad = 30;           // low on purpose: knee/Squat.h says why
};

struct ActivitySettings {
    std::string type = "sweep";          // sweep, passive-flexion, seated-extension
    bool range_given = false;            // sweep's range was set for `type` (file or command line)
    bool tibia_free = false;             // sweep: the tibia's other five coordinates in equilibrium too
    double speed = SimTK::convertDegreesToRadians(20.0);  // dynamic activities: flexion speed, rad/s
    double sample_interval = 0.01;       // dynamic activities: output sampling, s
    bool stop_on_lift_off = true;        // dynamic activities: a condyle lifting off stops the run
    std::string integrator = "semi-explicit-euler2";  // dynamic activities: semi-explicit-euler2, bdf2, cpodes, rk-merson
    bool integrator_given = false;       // set by the file: else the seated extension uses its own default (bdf2)
    double accuracy = 1e-3;              // dynamic activities: the integrator's relative accuracy
    bool accuracy_given = false;         // set by the file: else activities on bdf2 use 3e-4 (knee/DynamicRun.h)
    SquatRig squat;                      // the squat's rig and controller
};

// An MPFL reconstruction graft (model file `mpfl_graft:`; studies/MpflGraft.h builds it): femoral fixation point,
// patellar attachment (a point, or a third of the medial patellar edge by name), law and parameters, fixed at a
// flexion angle with a pretension. SI: m, rad, N; SpringDamper N/m and N s/m, Blankevoort N per unit strain and N s.
struct MpflGraftDescription {
    Vec3 p_F_femur{0};
    std::optional<Vec3> p_P_patella;      // absent: the attachment third below
    std::string attachment = "central";   // proximal, central, distal (studies/MpflIsometry.h medialEdgeThirds)
    BundleDescription::Law law = BundleDescription::Law::SpringDamper;
    double stiffness = 20000;
    double damping = 5;
    double fixation_flexion = SimTK::convertDegreesToRadians(30.0);
    double pretension_N = 10;
};

struct ModelDescription {
    std::string source_file;     // the model file, as given
    std::string name;
    Side side = Side::Right;
    Vec3 gravity_F{0, -9.81, 0}; // m/s^2 in the femur frame
    MassProperties tibia, patella;
    std::map<std::string, Vec3> landmarks[3];  // per BodyId, m in the body frame
    TibiaPath tibia_path;
    double reference_flexion = 0;              // reference pose for ligament reference strains: tibial flexion
    PatellaPose patella_initial;               // ...and the patella's pose (also the first guess of the sweep)
    FemoralComponent femoral_component;
    TibialInsert tibial_insert;
    PatellarButton patellar_button;
    std::vector<BundleDescription> bundles;
    QuadricepsLoad quadriceps;
    PfContactModel pf_contact;
    std::optional<TfContactModel> tf_contact;  // absent: no tibiofemoral contact (the tibia must be prescribed)
    SweepActivity sweep;
    ActivitySettings activity;
    std::optional<MpflGraftDescription> mpfl_graft;  // absent: no graft (the native or deficient knee as given)
    // Filled by model importers (OpenSim): the parts later issues use, what was imported, and every element not
    // understood or changed on import, one line each.
    std::vector<MuscleDescription> muscles;
    MuscleLineOfAction muscle_line_of_action;  // the muscles section's line_of_action
    // The muscles section's force_law: Kebbach et al. 2020's f_L f_V = 1 (F = a F_max, no passive force), or Thelen
    // 2003's active and passive force-length and force-velocity curves (forces/MuscleCurves.h).
    enum class MuscleForceLaw { Unity, Thelen2003 };
    MuscleForceLaw muscle_force_law = MuscleForceLaw::Unity;
    std::vector<WrapSurfaceDescription> wrap_surfaces;
    std::vector<ContactPairDescription> contact_pairs;
    std::vector<std::string> import_summary;
    std::vector<std::string> import_notes;

    const std::map<std::string, Vec3>& landmarksOf(BodyId b) const { return landmarks[static_cast<int>(b)]; }
};

}  // namespace trochlea
