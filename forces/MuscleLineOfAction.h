// The direction of the quadriceps bundles' resultant pull on the patella, and re-aiming the bundles so that it has
// a given QTAx or points toward a given femoral point (Michaud et al.'s three settings). Femur frame F, SI.
#pragma once

#include <SimTKcommon.h>

#include <vector>

#include "engine/ModelDescription.h"

namespace trochlea {

// The bundles that count: a muscle whose last point (the insertion) is on the patella and whose previous point is
// on the femur. Each pulls its insertion along u_i, toward the previous point or, with its wrap cylinder and when
// the last segment would pass through it, toward the tangent point (CylinderWrap.h). The resultant direction is
// that of sum F_max,i u_i with the patella at X_FP (every bundle at the same activation under Kebbach's
// f_L f_V = 1, the knee's setting); its point of application, the F_max-weighted centroid of the insertions.
struct MuscleResultant {
    SimTK::Vec3 direction_F{0};  // unit
    SimTK::Vec3 centroid_F{0};   // m
    int bundles = 0;             // how many muscles counted
};
MuscleResultant calcMuscleResultant(const std::vector<MuscleDescription>& muscles, const SimTK::Transform& X_FP);

// QTAx of a direction (rad): its angle from +Y in the frontal (Y-Z) plane, lateral positive (+Z on a right knee,
// -Z on a left one), the convention of the single-line quadriceps study (data/studies/michaud_*.yaml). Michaud
// et al.'s "axial plane" is their seated rig's horizontal plane with the femur horizontal: the same Y-Z plane.
double qtaxOf(const SimTK::Vec3& direction_F, Side side);

// The muscles re-aimed for `line`: Anatomy returns them unchanged. Qtax: the target direction keeps the anatomical
// resultant's X (sagittal, anterior-posterior) component and its length in the Y-Z plane, and turns that to the
// angle QTAx from +Y. TowardPoint: the target runs from the resultant's centroid toward point_F. Each counted
// bundle's femoral points (origin and via points) are rotated rigidly about its own insertion (at X_FP) by the one
// rotation that takes the resultant onto the target, so every u_i turns by it and every segment keeps its length
// (the fibres keep their reference-pose lengths); repeated (at most 20 times) until the resultant is within 1e-12
// rad of the target, which takes one pass unless a bundle wraps at X_FP. Throws InputError when no bundle counts,
// the target is undefined (point at the centroid) or opposite to the resultant, or the iteration does not settle.
std::vector<MuscleDescription> aimMuscles(const std::vector<MuscleDescription>& muscles,
                                          const MuscleLineOfAction& line, const SimTK::Transform& X_FP, Side side);

}  // namespace trochlea
