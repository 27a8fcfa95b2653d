// The bundles' line of action set in the model (muscles.line_of_action) reaches the knee: built from the model,
// the knee in its reference pose has the five quadriceps bundles' resultant pull on the patella (F_max along each
// bundle's end direction, Kebbach's f_L f_V = 1 at one activation) at the requested QTAx within 1e-9 rad, or along
// the line from the insertions' centroid toward the given point; the reference pose is the one the bundles were
// re-aimed in.
#include <gtest/gtest.h>

#include "KneeTestModels.h"
#include "forces/HillMuscle.h"
#include "forces/MuscleLineOfAction.h"
#include "knee/KneeModel.h"

using namespace trochlea;

namespace {

struct Pull {
    SimTK::Vec3 force{0}, centroid{0};
};

Pull resultantInReferencePose(KneeModel& knee) {
    knee.system().realize(knee.state(), SimTK::Stage::Position);
    Pull p;
    double total = 0;
    for (const HillMuscle* m : knee.muscles()) {
        p.force += m->maxIsometricForce() * m->path().calcEndDirection_G(knee.matter(), knee.state());
        p.centroid += m->maxIsometricForce() * m->path().calcPoints_G(knee.matter(), knee.state()).back();
        total += m->maxIsometricForce();
    }
    p.centroid /= total;
    return p;
}

}  // namespace

TEST(MuscleLineOfActionKnee, QtaxAndAsisSettingsHoldInTheBuiltKnee) {
    ModelDescription d = test::defaultModel();
    ASSERT_EQ(d.muscles.size(), 5u);
    d.muscle_line_of_action.kind = MuscleLineOfAction::Kind::Qtax;
    d.muscle_line_of_action.qtax = SimTK::convertDegreesToRadians(43.0);
    {
        KneeModel knee(d);
        const Pull p = resultantInReferencePose(knee);
        EXPECT_NEAR(std::atan2(p.force[2], p.force[1]), d.muscle_line_of_action.qtax, 1e-9);
    }
    d.muscle_line_of_action.kind = MuscleLineOfAction::Kind::TowardPoint;
    d.muscle_line_of_action.point_F = SimTK::Vec3(0.060, 0.450, 0.090);
    KneeModel knee(d);
    const Pull p = resultantInReferencePose(knee);
    const SimTK::Vec3 to_point = (d.muscle_line_of_action.point_F - p.centroid).normalize();
    EXPECT_NEAR(SimTK::cross(p.force / p.force.norm(), to_point).norm(), 0, 1e-9);
}
