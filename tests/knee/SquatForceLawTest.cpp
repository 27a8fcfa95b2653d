// The muscles section's force_law in the knee: the default is Kebbach et al.'s f_L f_V = 1 (a bundle's force is
// a F_max exactly); `thelen2003` gives every bundle Thelen 2003's curves, and the squat still tracks its target
// with them (the controller's sharing uses each bundle's tension at a = 0 and a = 1 at its current length and speed).
#include "engine/Error.h"
#include "engine/ModelFile.h"
#include "engine/Units.h"
#include "forces/HillMuscle.h"
#include "knee/KneeModel.h"
#include "knee/Squat.h"
#include "KneeTestModels.h"
#include "TestPaths.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

using namespace trochlea;

namespace {

ActivityResult shortSquat(ModelDescription d) {
    d.activity.range_given = true;
    d.activity.type = "squat";
    d.activity.speed = units::deg(45);
    d.activity.stop_on_lift_off = false;
    d.sweep.flexion_from = 0;
    d.sweep.flexion_to = units::deg(10);
    return test::runSquat(d);
}

// Largest |force - a F_max| / F_max over the samples and bundles.
double largestDepartureFromUnity(const ModelDescription& d, const ActivityResult& r) {
    double worst = 0;
    for (const MuscleDescription& m : d.muscles) {
        const auto a = r.table.column(m.name + "_activation"), f = r.table.column(m.name + "_force_N");
        for (std::size_t i = 0; i < a.size(); ++i)
            worst = std::max(worst, std::abs(f[i] - a[i] * m.max_isometric_force) / m.max_isometric_force);
    }
    return worst;
}

}  // namespace

TEST(SquatForceLaw, ModelKeySelectsTheCurves) {
    std::string t = test::defaultModelText();
    t.replace(t.find("\nmuscles:\n"), 10, "\nmuscles:\n  force_law: thelen2003\n  bundles:\n");
    const ModelDescription thelen = parseModel(t, "thelen.yaml", test::dataDir() + "/models");
    EXPECT_EQ(thelen.muscle_force_law, ModelDescription::MuscleForceLaw::Thelen2003);
    const KneeModel thelen_knee(thelen);
    for (const HillMuscle* m : thelen_knee.muscles())
        EXPECT_EQ(m->options().curves, HillMuscleOptions::Curves::Thelen2003) << m->name();
    const ModelDescription plain = test::defaultModel();
    EXPECT_EQ(plain.muscle_force_law, ModelDescription::MuscleForceLaw::Unity);
    const KneeModel plain_knee(plain);
    for (const HillMuscle* m : plain_knee.muscles())
        EXPECT_EQ(m->options().curves, HillMuscleOptions::Curves::Unity) << m->name();

    t.replace(t.find("force_law: thelen2003"), 21, "force_law: millard");
    try {
        parseModel(t, "thelen.yaml", test::dataDir() + "/models");
        ADD_FAILURE() << "parsed";
    } catch (const InputError& e) {
        const std::string what = e.what();
        EXPECT_EQ(what.rfind("thelen.yaml:" + std::to_string(1 + std::count(t.begin(), t.begin() + t.find("force_law"), '\n')) +
                                 ": key 'muscles.force_law'",
                             0),
                  0u)
            << what;
    }
}

TEST(SquatForceLaw, ThelenBundlesTrackAShortSquat) {
    std::string t = test::defaultModelText();
    t.replace(t.find("\nmuscles:\n"), 10, "\nmuscles:\n  force_law: thelen2003\n  bundles:\n");
    const ModelDescription thelen = parseModel(t, "thelen.yaml", test::dataDir() + "/models");
    const ActivityResult r = shortSquat(thelen);
    ASSERT_TRUE(r.ok) << r.failure;
    const auto feasible = r.table.column("sharing_feasible");
    for (std::size_t i = 0; i < feasible.size(); ++i) EXPECT_EQ(feasible[i], 1.0) << "row " << i;
    const double worst = test::largestTrackingErrorDeg(r);
    std::printf("Thelen bundles, squat 0-10-0: largest tracking error %.3f deg\n", worst);
    EXPECT_LT(worst, 1.0);
    // The curves are in use: forces depart from a F_max (the fibres sit near 0.75 optimal lengths, where f_L < 1).
    EXPECT_GT(largestDepartureFromUnity(thelen, r), 0.01);
    // and the default law gives a F_max to round-off.
    const ModelDescription plain = test::defaultModel();
    const ActivityResult u = shortSquat(plain);
    ASSERT_TRUE(u.ok) << u.failure;
    EXPECT_LT(largestDepartureFromUnity(plain, u), 1e-9);
}
