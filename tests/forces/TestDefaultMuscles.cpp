// The default model's quadriceps bundles as HillMuscles on the built-in knee's patella in its reference pose: each
// fibre sits at the 0.75 optimal lengths and each line of action at the patella has the angles that default.yaml
// states, and at full activation with f_L f_V = 1 the five bundles pull the patella with the sum of their F_max.
#include "TestPaths.h"
#include "engine/ModelFile.h"
#include "forces/HillMuscle.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

namespace trochlea {
namespace {

using namespace SimTK;

struct DefaultMuscleRig {
    ModelDescription model = loadModelFile(test::dataDir() + "/models/default.yaml");
    MultibodySystem system;
    SimbodyMatterSubsystem matter{system};
    GeneralForceSubsystem forces{system};
    MobilizedBody::Free patella{matter.Ground(), Body::Rigid(SimTK::MassProperties(0.035, Vec3(0), UnitInertia(1e-4)))};
    std::vector<const HillMuscle*> muscles;
    State state;

    explicit DefaultMuscleRig(const HillMuscleOptions& options) {
        const std::array<MobilizedBodyIndex, 3> ids{GroundIndex, MobilizedBodyIndex(), patella.getMobilizedBodyIndex()};
        for (const MuscleDescription& d : model.muscles) {
            auto* m = new HillMuscle(forces, matter, d, ids, options);
            Force::Custom(forces, m);
            muscles.push_back(m);
        }
        state = system.realizeTopology();
        // Reference pose: patellar angles 0 (frame parallel to the femur), origin at position_mm.
        EXPECT_EQ(model.patella_initial.flexion, 0.0);
        patella.setQToFitTranslation(state, model.patella_initial.p_FP);
        system.realize(state, Stage::Dynamics);
    }
};

TEST(DefaultMuscles, FibresAtThreeQuartersOfOptimumInTheReferencePose) {
    DefaultMuscleRig rig({});
    ASSERT_EQ(rig.muscles.size(), 5u);
    for (const HillMuscle* m : rig.muscles)
        EXPECT_NEAR(m->calcKinematics(rig.state, false).normalized_fibre_length, 0.75, 0.002)
            << m->name();  // path points are rounded to 0.1 mm
}

TEST(DefaultMuscles, LinesOfActionAsStated) {
    DefaultMuscleRig rig({});
    const double frontal_deg[] = {3, 6, 14, -15, -49};  // + lateral
    for (std::size_t i = 0; i < rig.muscles.size(); ++i) {
        const std::vector<Vec3> p = rig.muscles[i]->path().calcPoints_G(rig.matter, rig.state);
        const Vec3 u = p[p.size() - 2] - p.back();  // from the insertion toward the femur
        EXPECT_NEAR(std::atan2(u[2], u[1]) * 180 / Pi, frontal_deg[i], 0.3) << rig.muscles[i]->name();
        EXPECT_NEAR(std::atan2(-u[0], u[1]) * 180 / Pi, 10, 0.3) << rig.muscles[i]->name();
    }
}

TEST(DefaultMuscles, UnityCurvesPullWithTheSumOfFmax) {
    HillMuscleOptions o;
    o.curves = HillMuscleOptions::Curves::Unity;
    o.activation = HillMuscleOptions::Activation::Given;
    DefaultMuscleRig rig(o);
    double sum = 0;
    Vec3 expected(0);
    for (const HillMuscle* m : rig.muscles) {
        m->setActivation(rig.state, 1.0);
        sum += m->maxIsometricForce();
        const std::vector<Vec3> p = m->path().calcPoints_G(rig.matter, rig.state);
        expected += m->maxIsometricForce() * (p[p.size() - 2] - p.back()).normalize();
    }
    rig.system.realize(rig.state, Stage::Dynamics);
    const SpatialVec F = rig.system.getRigidBodyForces(rig.state, Stage::Dynamics)[rig.patella.getMobilizedBodyIndex()];
    EXPECT_NEAR((F[1] - expected).norm(), 0, 1e-9 * sum);
    EXPECT_NEAR(sum, 2191.7 + 1697.4 + 5148.8 + 2 * 1373.9, 1e-9);
}

}  // namespace
}  // namespace trochlea
