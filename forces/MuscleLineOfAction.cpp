// The quadriceps bundles' resultant line of action and its three settings (see MuscleLineOfAction.h).
#include "forces/MuscleLineOfAction.h"

#include <cmath>

#include "engine/Error.h"
#include "forces/CylinderWrap.h"

namespace trochlea {

using SimTK::Vec3;

namespace {

bool counts(const MuscleDescription& m) {
    const std::size_t n = m.path.size();
    return n >= 2 && m.path[n - 1].body == BodyId::Patella && m.path[n - 2].body == BodyId::Femur;
}

// The unit pull on the insertion (femur frame) of a counted muscle.
Vec3 pullOf(const MuscleDescription& m, const SimTK::Transform& X_FP) {
    const Vec3 p_FI = X_FP * m.path.back().station_B;
    const Vec3 p_FO = m.path[m.path.size() - 2].station_B;
    if (!((p_FO - p_FI).norm() > 0)) throw InputError("muscle '" + m.name + "': insertion on its previous point");
    WrapCylinder cylinder;  // radius 0: straight
    if (m.wrap_cylinder) cylinder = {m.wrap_cylinder->centre_F, m.wrap_cylinder->axis_F, m.wrap_cylinder->radius};
    return calcCylinderWrap(p_FI, p_FO, cylinder).u_I;
}

double angleBetween(const Vec3& a, const Vec3& b) {  // unit vectors; accurate at small angles
    return std::atan2((a % b).norm(), ~a * b);
}

}  // namespace

MuscleResultant calcMuscleResultant(const std::vector<MuscleDescription>& muscles, const SimTK::Transform& X_FP) {
    MuscleResultant r;
    Vec3 sum(0), weighted(0);
    double total = 0;
    for (const MuscleDescription& m : muscles) {
        if (!counts(m)) continue;
        sum += m.max_isometric_force * pullOf(m, X_FP);
        weighted += m.max_isometric_force * (X_FP * m.path.back().station_B);
        total += m.max_isometric_force;
        ++r.bundles;
    }
    if (r.bundles == 0 || !(sum.norm() > 0)) return r;
    r.direction_F = sum / sum.norm();
    r.centroid_F = weighted / total;
    return r;
}

double qtaxOf(const Vec3& d, Side side) {
    const double lateral = side == Side::Right ? d[2] : -d[2];
    return std::atan2(lateral, d[1]);
}

std::vector<MuscleDescription> aimMuscles(const std::vector<MuscleDescription>& muscles,
                                          const MuscleLineOfAction& line, const SimTK::Transform& X_FP,
                                          Side side) {
    if (line.kind == MuscleLineOfAction::Kind::Anatomy) return muscles;
    const MuscleResultant anatomy = calcMuscleResultant(muscles, X_FP);
    if (anatomy.bundles == 0)
        throw InputError("muscles: line_of_action needs bundles inserting on the patella from a femoral point");
    Vec3 target(0);
    if (line.kind == MuscleLineOfAction::Kind::Qtax) {
        const Vec3& d = anatomy.direction_F;
        const double in_plane = std::hypot(d[1], d[2]);
        const double lateral = side == Side::Right ? 1.0 : -1.0;
        target = Vec3(d[0], in_plane * std::cos(line.qtax), lateral * in_plane * std::sin(line.qtax));
    } else {
        const Vec3 to_point = line.point_F - anatomy.centroid_F;
        if (!(to_point.norm() > 1e-9))
            throw InputError("muscles: the line-of-action point lies on the bundles' insertion centroid");
        target = to_point;
    }
    target = target / target.norm();

    std::vector<MuscleDescription> aimed = muscles;
    for (int pass = 0; pass < 20; ++pass) {
        const Vec3 r = calcMuscleResultant(aimed, X_FP).direction_F;
        const double angle = angleBetween(r, target);
        if (angle < 1e-12) return aimed;
        if (angle > SimTK::Pi - 1e-6)
            throw InputError("muscles: the line-of-action target is opposite the bundles' pull");
        const SimTK::Rotation R(angle, SimTK::UnitVec3(r % target));
        for (MuscleDescription& m : aimed) {
            if (!counts(m)) continue;
            const Vec3 p_FI = X_FP * m.path.back().station_B;
            for (PathPoint& p : m.path)
                if (p.body == BodyId::Femur) p.station_B = p_FI + R * (p.station_B - p_FI);
        }
    }
    throw InputError("muscles: re-aiming the bundles' line of action did not settle in 20 passes");
}

}  // namespace trochlea
