// MPFL graft isometry maps (issue 7): the patella tracked once by the quasi-static sweep, then, for a grid of
// candidate femoral fixation points in a plane tangent to the medial femur at the Schoettle point and for each
// patellar attachment (proximal, central, distal third of the medial edge), the straight-line graft length over
// flexion, its range and an isometry score. Geometry only after the tracking. SI inside: m, rad.
#pragma once

#include "engine/CsvTable.h"
#include "engine/ModelDescription.h"

#include <SimTKcommon.h>

#include <string>
#include <vector>

namespace trochlea {

// The patella's pose relative to the femur per flexion angle (rad), as tracked by a sweep.
struct PatellaTrack {
    std::vector<double> flexion;           // rad, increasing
    std::vector<SimTK::Transform> X_FP;    // patella frame in the femur frame (m)
    std::vector<SimTK::Vec6> q;            // the patella's Bushing coordinates (knee/KneeCoordinates.h)
    CsvTable table{{}};                    // the sweep's recorded outputs
    SimTK::Vec3 button_centre_P{0};        // centre of the patellar button's sphere, patella frame
};

// Which knee the tracking runs on: without the MPFL bundles (group "MPFL") or as the model gives it.
enum class TrackingKnee { MpflDeficient, Native };

// The model without its bundles of group "MPFL".
ModelDescription withoutMpfl(const ModelDescription& model);

// Runs the quasi-static sweep (tibia prescribed) over `sweep` on `model` (MPFL removed for MpflDeficient) and
// records X_FP per angle. Throws SolveError with the sweep's message when it fails.
PatellaTrack trackPatella(const ModelDescription& model, const SweepActivity& sweep, TrackingKnee knee);

// Straight-line length (m) from p_F (femur frame) to p_P (patella frame) at a flexion angle (rad): exact at a
// tracked angle (within 1e-9 rad), else linearly interpolated between the two tracked angles around it.
// Throws InputError outside the tracked range.
double trackedLengthAt(const PatellaTrack& track, const SimTK::Vec3& p_F, const SimTK::Vec3& p_P, double flexion);

// Lateral position (m, + lateral) of the button's sphere centre at each tracked angle: the dome's translation,
// free of the tilt about that centre that moves the patellar origin.
std::vector<double> buttonCentreShift(const PatellaTrack& track, Side side);

// The plane of candidate fixation points: origin at the Schoettle point; normal n_F perpendicular to the medial
// ridge (medial epicondyle -> adductor tubercle) and as close as possible to the femur's medial direction (-Z for
// a right knee, +Z for a left one), i.e. the plane contains the ridge line direction and faces medially; in-plane
// axes: proximal_F = femoral +Y projected into the plane, anterior_F = femoral +X projected and orthogonalised.
struct FixationPlane {
    SimTK::Vec3 origin_F{0};
    SimTK::UnitVec3 normal_F, anterior_F, proximal_F;
    SimTK::Vec3 pointAt(double anterior_m, double proximal_m) const {
        return origin_F + anterior_m * anterior_F + proximal_m * proximal_F;
    }
};
// From the femur landmarks schoettle_point, medial_epicondyle, adductor_tubercle. Throws InputError naming the
// missing landmark or when the ridge is parallel to the medial direction.
FixationPlane fixationPlaneOf(const ModelDescription& model);

// Patellar attachments: centres of the proximal, central and distal thirds of the medial edge, from the patella
// landmarks medial_edge (the edge's midpoint), superior_pole and inferior_pole: the edge runs through medial_edge
// parallel to inferior_pole -> superior_pole with that length, so the thirds' centres are medial_edge
// +/- (superior_pole - inferior_pole) / 3 and medial_edge itself. Patella frame, m.
struct PatellarAttachment {
    std::string name;  // proximal, central, distal
    SimTK::Vec3 p_P{0};
};
std::vector<PatellarAttachment> medialEdgeThirds(const ModelDescription& model);

// One candidate fixation point with one attachment. Score: RMS over the tracked angles of the length's deviation
// from its length at the fixation angle (m): how far a graft fixed at that angle would stretch or slacken.
struct IsometryCell {
    int i = 0, j = 0;            // grid column (anterior) and row (proximal)
    double anterior_m = 0, proximal_m = 0;  // plane coordinates
    SimTK::Vec3 p_F{0};          // candidate point in the femur frame
    int attachment = 0;
    double length_min_m = 0, length_max_m = 0, length_at_fixation_m = 0;
    double range_m = 0;          // max - min
    double score_m = 0;          // RMS deviation from the length at the fixation angle
};

struct IsometryGridSpec {
    int n = 15;                  // n x n points, centred on the Schoettle point
    double spacing_m = 0.002;
    double fixation_flexion = SimTK::convertDegreesToRadians(30.0);  // rad
};

struct IsometryMap {
    FixationPlane plane;
    std::vector<PatellarAttachment> attachments;
    IsometryGridSpec grid;
    std::vector<double> offsets_m;   // n plane coordinates, the same along both axes
    std::vector<IsometryCell> cells; // attachment-major, then row j, then column i
    std::vector<int> best;           // per attachment: index into cells of the smallest score (first on ties)
    int bestOverall = 0;             // index into cells of the smallest score over all attachments
    const IsometryCell& cell(int attachment, int j, int i) const {
        return cells[(static_cast<std::size_t>(attachment) * grid.n + j) * grid.n + i];
    }
};

// Lengths from the tracked poses; parallel over cells with oneTBB when `parallel` (each cell written into its own
// slot: the result is bit-identical at any thread count). Throws InputError for n < 1, spacing <= 0 or a fixation
// angle outside the track.
IsometryMap computeIsometryMap(const PatellaTrack& track, const FixationPlane& plane,
                               const std::vector<PatellarAttachment>& attachments, const IsometryGridSpec& grid,
                               bool parallel = true);

}  // namespace trochlea
