// The superficial MCL of the built-in knee wrapping over a cylinder fixed in the proximal medial tibia (an AP axis,
// radius 19 mm after the DM model's Med_Lig_r ellipsoid, 19-20 mm coronal radii; centre at (0, -25, -16) mm in the
// tibia frame, the project's assumption: it deflects the straight bundles by ~1.3 mm (central, posterior) to 3.4 mm
// (anterior) at 0 deg, from their length excess 0.04-0.31 mm ~ h^2 / 37 mm). Slack
// lengths from the wrapped reference length, the wrap engaged at the reference pose, and the free-tibia sweep's TF
// numbers against the straight MCL's, within a band set by how far the wrap turns the MCL's line of action.
#include "KneeTestModels.h"

#include "engine/Units.h"
#include "knee/KneeModel.h"
#include "knee/QuasiStaticSweep.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace trochlea;

namespace {

ModelDescription withMclWrap(ModelDescription d) {
    BundleWrapCylinder w;
    w.body = BodyId::Tibia;
    w.centre_B = SimTK::Vec3(0, -0.025, -0.016);
    w.axis_B = SimTK::Vec3(1, 0, 0);
    w.radius = 0.019;
    for (BundleDescription& b : d.bundles)
        if (b.group == "MCL") b.wrap_cylinder = w;
    return d;
}

TEST(MclWrap, ReferenceStrainsHoldAndTheMclWrapsAtTheReferencePose) {
    const ModelDescription d = withMclWrap(test::defaultModel());
    KneeModel knee(d);
    knee.system().realize(knee.state(), SimTK::Stage::Position);
    int wrapped = 0;
    for (std::size_t i = 0; i < d.bundles.size(); ++i) {
        EXPECT_NEAR(knee.bundles()[i]->calcStrain(knee.state()), *d.bundles[i].reference_strain, 1e-12)
            << d.bundles[i].name;
        if (d.bundles[i].group != "MCL") continue;
        const BundlePath& path = knee.bundles()[i]->path();
        EXPECT_TRUE(path.isWrapping(knee.matter(), knee.state())) << d.bundles[i].name;
        const std::vector<SimTK::Vec3> p = path.calcPoints_G(knee.matter(), knee.state());
        const double extra = knee.bundles()[i]->calcLength(knee.state()) - (p[1] - p[0]).norm();
        std::printf("%s: wrapped length exceeds the straight line by %.4f mm\n", d.bundles[i].name.c_str(), extra * 1e3);
        EXPECT_GT(extra, 0.0);
        ++wrapped;
    }
    EXPECT_EQ(wrapped, 3);
}

TEST(MclWrap, FreeTibiaSweepConvergesAndTfChangesLittle) {
    ModelDescription straight = test::defaultModel();
    straight.sweep.flexion_from = 0;
    straight.sweep.flexion_to = units::deg(90);
    straight.sweep.flexion_step = units::deg(10);
    const ModelDescription wrapped = withMclWrap(straight);
    ActivityResult r[2];
    for (int k = 0; k < 2; ++k) {
        KneeModel knee(k ? wrapped : straight);
        QuasiStaticSweep sweep(straight.sweep, true);
        r[k] = sweep.run(knee);
        ASSERT_TRUE(r[k].ok) << r[k].failure;
    }
    const auto flex = r[0].table.column("flexion_deg");
    std::printf("flexion | TF medial N straight wrapped | TF lateral N | adduction deg | int. rotation deg | MCL N\n");
    for (std::size_t i = 0; i < flex.size(); ++i) {
        auto v = [&](int k, const char* c) { return r[k].table.column(c)[i]; };
        const double mcl = v(0, "MCL_anterior_force_N") + v(0, "MCL_central_force_N") + v(0, "MCL_posterior_force_N");
        std::printf("%5.0f | %7.2f %7.2f | %7.2f %7.2f | %6.3f %6.3f | %6.3f %6.3f | %6.2f\n", flex[i],
                    v(0, "tf_contact_medial_N"), v(1, "tf_contact_medial_N"), v(0, "tf_contact_lateral_N"),
                    v(1, "tf_contact_lateral_N"), v(0, "tibia_adduction_deg"), v(1, "tibia_adduction_deg"),
                    v(0, "tibia_internal_rotation_deg"), v(1, "tibia_internal_rotation_deg"), mcl);
        EXPECT_EQ(v(1, "eq_converged"), 1.0) << flex[i];
        // The wrap lifts the MCL about 1 mm off its straight line over ~37 mm each side: its line of action at the
        // ends turns by ~atan(1/37) ~ 1.5 deg and its length grows by hundredths of a mm, so the compartment loads
        // move by a few per cent of the MCL's force. Band: 15 % of the MCL's total force (plus 0.5 N).
        EXPECT_NEAR(v(1, "tf_contact_medial_N"), v(0, "tf_contact_medial_N"), 0.15 * mcl + 0.5) << flex[i];
        EXPECT_NEAR(v(1, "tf_contact_lateral_N"), v(0, "tf_contact_lateral_N"), 0.15 * mcl + 0.5) << flex[i];
    }
}

}  // namespace
