// An MPFL graft as a model bundle: a straight tension-only spring-damper (or a Blankevoort bundle) from a femoral
// fixation point to a patellar attachment, fixed at a chosen flexion angle with a chosen pretension; its rest
// (slack) length follows from its length at that angle in a tracked pose. SI: m, rad, N, N/m, N s/m.
#pragma once

#include "bodies/TriangleMesh.h"
#include "engine/ModelDescription.h"
#include "studies/MpflIsometry.h"

#include <string>

namespace trochlea {

struct GraftSpec {
    std::string name = "MPFL_graft";
    BundleDescription::Law law = BundleDescription::Law::SpringDamper;
    SimTK::Vec3 p_F_femur{0};     // femoral fixation point, femur frame
    SimTK::Vec3 p_P_patella{0};   // patellar attachment, patella frame
    double fixation_flexion = SimTK::convertDegreesToRadians(30.0);
    double pretension_N = 10;
    // SpringDamper: N/m and N s/m; Blankevoort: N per unit strain and N s. Default: 20 N/mm, the project's choice
    // (the order of the native MPFL's stiffness); damping only matters in dynamic runs.
    double stiffness = 20000;
    double damping = 5;
};

// Rest length (m) at which the graft carries `pretension_N` at `length_at_fixation` (m). SpringDamper:
// l0 = l - T/k. Blankevoort: the strain where the spring force is T (toe: eps = sqrt(2 eps_t T / k); linear:
// eps = T/k + eps_t/2), l0 = l / (1 + eps). Throws InputError for k <= 0, T < 0 or a non-positive result.
double graftRestLength(const GraftSpec& graft, double length_at_fixation);

// The graft as a bundle of group "MPFL_graft" (straight path femur -> patella) with its rest length.
BundleDescription graftBundle(const GraftSpec& graft, double rest_length_m);

// Appends the graft to `model`, its rest length from the length at the fixation angle in `track`
// (trackedLengthAt).
// Returns the rest length (m).
double addGraft(ModelDescription& model, const GraftSpec& graft, const PatellaTrack& track);

// The model's `mpfl_graft:` section as a GraftSpec: its patellar point, or the centre of the named third of the
// medial patellar edge (medialEdgeThirds). Throws InputError when the model has no graft section or lacks the
// landmarks an attachment third needs.
GraftSpec graftSpecOf(const ModelDescription& model);

// The knee a model with an `mpfl_graft:` section describes: its MPFL bundles (group "MPFL") removed and the graft
// added, the rest length from the pretension at the fixation angle in the MPFL-deficient knee's equilibrium there
// (a quasi-static sweep in 1 deg steps from 0 deg to the fixation angle). A model without the section is returned
// unchanged. Throws SolveError when that sweep fails.
ModelDescription withModelGraft(const ModelDescription& model);

// Whether the straight segment a-b crosses the triangle (v0, v1, v2) strictly between its ends (same frame, m).
bool segmentCrossesTriangle(const SimTK::Vec3& a, const SimTK::Vec3& b, const SimTK::Vec3& v0, const SimTK::Vec3& v1,
                            const SimTK::Vec3& v2);

// The tracked flexion angles (rad) at which the straight graft from p_F_femur to p_P_patella passes through the
// femoral surface `mesh_M` placed by X_FM in the femur frame: a graft that would have to wrap over the femur there
// (the straight-line length is then too short). Every triangle is tested (no acceleration structure).
std::vector<double> graftWrapAngles(const PatellaTrack& track, const TriangleMesh& mesh_M, const SimTK::Transform& X_FM,
                                    const SimTK::Vec3& p_F_femur, const SimTK::Vec3& p_P_patella);

}  // namespace trochlea
