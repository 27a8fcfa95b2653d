// The quasi-static passive flexion on the built-in knee: convergence at every angle, force balance checked
// element by element, slack lengths reproducing the reference strains, and symmetric tracking for a symmetric knee.
#include "KneeTestModels.h"

#include "engine/Units.h"
#include "knee/KneeCoordinates.h"
#include "knee/KneeModel.h"
#include "knee/KneeRecorder.h"
#include "knee/PatellaEquilibrium.h"
#include "knee/QuasiStaticSweep.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace trochlea;
using SimTK::Vec3;

namespace {

TEST(KneeModel, StrainAtTheReferencePoseIsTheReferenceStrain) {
    const ModelDescription d = test::defaultModel();
    KneeModel knee(d);  // built at the reference pose
    knee.system().realize(knee.state(), SimTK::Stage::Position);
    for (std::size_t i = 0; i < d.bundles.size(); ++i) {
        ASSERT_TRUE(d.bundles[i].reference_strain.has_value());
        EXPECT_NEAR(knee.bundles()[i]->calcStrain(knee.state()), *d.bundles[i].reference_strain, 1e-12)
            << d.bundles[i].name;
    }
}

TEST(QuasiStaticSweep, BuiltInKneeConvergesAtEveryAngleFrom0To120) {
    const ActivityResult r = test::runSweep(test::defaultModel(), 0, 120, 1);
    ASSERT_TRUE(r.ok) << r.failure;
    ASSERT_EQ(r.table.rows().size(), 121u);
    const auto conv = r.table.column("eq_converged");
    const auto force = r.table.column("pf_contact_total_N");
    const auto resF = r.table.column("eq_residual_force_N");
    for (std::size_t i = 0; i < conv.size(); ++i) {
        EXPECT_EQ(conv[i], 1.0) << "row " << i;
        EXPECT_GT(force[i], 0.0) << "row " << i;  // the quadriceps presses the patella on the femur
        EXPECT_LE(resF[i], 1e-6) << "row " << i;
    }
}

// At equilibrium the forces on the patella, computed element by element in Cartesian form (contact, quadriceps
// along its line, each bundle along its last segment, gravity), add up to zero: an independent check that the
// generalized-force residual the solver drives to zero is the physical force balance.
TEST(PatellaEquilibrium, CartesianForceBalanceAtTheSolution) {
    const ModelDescription d = test::defaultModel();
    KneeModel knee(d);
    PatellaEquilibriumSolver solver(knee);
    double reached = -5;
    for (double flexDeg : {0.0, 45.0, 90.0}) {
        // Continuation in 5 deg steps from the last angle, as the sweep does.
        for (double f = reached + 5; f <= flexDeg + 1e-9; f += 5) {
            knee.setTibiaPose(tibiaPoseAt(d.tibia_path, units::deg(f)));
            const EquilibriumReport rep = solver.solve(knee.patellaQ());
            ASSERT_TRUE(rep.converged) << f << " deg: " << rep.message;
            reached = f;
        }
        knee.system().realize(knee.state(), SimTK::Stage::Dynamics);
        const SimTK::State& s = knee.state();
        Vec3 sum = knee.pfContact().evaluate(s).force_on_sphere_G;
        sum += knee.quadricepsForce() * knee.quadriceps().calcDirection_G(s);
        sum += d.patella.mass_kg * d.gravity_F;
        const SimTK::Transform& X_GP = knee.matter().getMobilizedBody(knee.patellaIndex()).getBodyTransform(s);
        for (std::size_t i = 0; i < d.bundles.size(); ++i) {
            const auto& path = d.bundles[i].path;
            const double T = knee.bundles()[i]->calcTension(s);
            auto world = [&](const PathPoint& p) {
                if (p.body == BodyId::Patella) return Vec3(X_GP * p.station_B);
                if (p.body == BodyId::Femur) return p.station_B;
                return Vec3(knee.matter().getMobilizedBody(knee.tibiaIndex()).getBodyTransform(s) * p.station_B);
            };
            for (std::size_t k = 0; k + 1 < path.size(); ++k) {
                const bool aP = path[k].body == BodyId::Patella, bP = path[k + 1].body == BodyId::Patella;
                if (aP == bP) continue;
                const Vec3 pa = world(path[k]), pb = world(path[k + 1]);
                const Vec3 u = (pb - pa) / (pb - pa).norm();
                sum += aP ? T * u : -T * u;  // the bundle pulls the patella's end toward the other end
            }
        }
        EXPECT_LT(sum.norm(), 1e-5) << "at " << flexDeg << " deg: " << sum;
    }
}

// A knee symmetric about the sagittal plane under symmetric loads tracks without tilt, spin or shift. The mesh
// triangulation (one diagonal direction per quad) is the only asymmetry left; measured on this mesh it gives
// |tilt| 1e-4 deg, |spin| 3e-4 deg, |shift| 1.6 um, a 0.25 % medial-lateral force imbalance. The bounds are a few
// times those.
TEST(QuasiStaticSweep, SymmetricKneeTracksWithoutTiltSpinOrShift) {
    const ActivityResult r = test::runSweep(test::symmetricModel(), 0, 120, 5);
    ASSERT_TRUE(r.ok) << r.failure;
    test::expectSymmetricTracking(r, 0.002, 0.005, 2e-4);
    const auto med = r.table.column("pf_contact_medial_N");
    const auto lat = r.table.column("pf_contact_lateral_N");
    for (std::size_t i = 0; i < med.size(); ++i)
        EXPECT_NEAR(med[i], lat[i], 0.006 * (med[i] + lat[i]) + 1e-6) << "row " << i;
}

}  // namespace

namespace {

// From a poor first guess (the 45-degree pose used at 0 degrees, where Newton alone stalls in a local minimum of
// the residual norm) the solver relaxes the patella by damped motion and then converges to the same equilibrium
// that continuation from the model's initial pose finds.
TEST(PatellaEquilibrium, RecoversFromAPoorGuessByDampedRelaxation) {
    const ModelDescription d = test::defaultModel();
    KneeModel knee(d);
    PatellaEquilibriumSolver solver(knee);
    knee.setTibiaPose(tibiaPoseAt(d.tibia_path, 0));
    const EquilibriumReport at0 = solver.solve(knee.patellaQ());
    ASSERT_TRUE(at0.converged) << at0.message;
    EXPECT_FALSE(at0.relaxed);
    for (double f = 5; f <= 45 + 1e-9; f += 5) {
        knee.setTibiaPose(tibiaPoseAt(d.tibia_path, units::deg(f)));
        ASSERT_TRUE(solver.solve(knee.patellaQ()).converged) << f;
    }
    const SimTK::Vec6 q45 = knee.patellaQ();
    knee.setTibiaPose(tibiaPoseAt(d.tibia_path, 0));
    const EquilibriumReport back = solver.solve(q45);
    ASSERT_TRUE(back.converged) << back.message;
    EXPECT_TRUE(back.relaxed);
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(back.q[i], at0.q[i], 1e-7) << "coordinate " << i;
}

}  // namespace
