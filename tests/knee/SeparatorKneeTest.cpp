// The built-in knee with the cartilage separator instead of the sphere-to-mesh contact (pf_contact: model:
// separator, points from the femoral component's vertices): the quasi-static sweep 0-90 deg converges and keeps the
// patella in the groove, and the mirror-symmetric knee tracks without shift or tilt.
#include "KneeTestModels.h"

#include "engine/ModelFile.h"
#include "engine/Units.h"
#include "knee/KneeModel.h"
#include "knee/QuasiStaticSweep.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace trochlea;

namespace {

// 1 mm clearance; 4 N/mm^2 per point: the built-in mesh has about 1.5 vertices per mm^2 on the trochlea.
const char* kSeparator = R"(pf_contact:
  model: separator
  separator:
    clearance_mm: 1
    stiffness_N_per_mm_n: 4
    exponent: 2
    points_from: femoral_component
)";

std::string withSeparator(std::string text) {
    const auto b = text.find("\npf_contact:") + 1;
    const auto e = text.find("\nquadriceps:") + 1;
    if (b == 0 || e == 0) throw std::runtime_error("test model: no pf_contact section");
    text.replace(b, e - b, kSeparator);
    return text;
}

TEST(SeparatorKnee, SweepTo90KeepsThePatellaInTheGroove) {
    ModelDescription d = parseModel(withSeparator(test::defaultModelText()), "separator.yaml", ".");
    ASSERT_EQ(d.pf_contact.model, PfContactModel::Model::Separator);
    ASSERT_NE(KneeModel(d).separator(), nullptr);
    const ActivityResult r = test::runSweep(d, 0, 90, 1);
    ASSERT_TRUE(r.ok) << r.failure;
    ASSERT_EQ(r.table.rows().size(), 91u);
    const auto conv = r.table.column("eq_converged");
    const auto boi = r.table.column("boi");
    const auto force = r.table.column("pf_contact_total_N");
    const auto depth = r.table.column("pf_contact_max_depth_mm");
    for (std::size_t i = 0; i < conv.size(); ++i) {
        EXPECT_EQ(conv[i], 1.0) << "row " << i;
        EXPECT_GT(boi[i], 0.0) << "row " << i;
        EXPECT_LT(boi[i], 1.0) << "row " << i;
        EXPECT_GT(force[i], 0.0) << "row " << i;  // the quadriceps presses the patella onto the separator
        EXPECT_GT(depth[i], 0.0) << "row " << i;
        EXPECT_LT(depth[i], 1.0) << "row " << i;  // inside the clearance: the sphere never reaches the points
    }
}

// The symmetric knee (KneeTestModels.h) with the separator: mirror-symmetric points, loads and ligaments, so the
// patella neither shifts nor tilts nor spins. The mesh's triangulation (one diagonal direction per quad) makes the
// area-weighted vertex normals slightly asymmetric: measured |tilt|, |spin| <= 2.6e-4 deg, |shift| < 1e-4 mm; the
// bounds are those of the sphere contact's symmetry test (QuasiStaticSweepTest.cpp).
TEST(SeparatorKnee, SymmetricKneeTracksWithoutShiftOrTilt) {
    ModelDescription d = test::symmetricModel();
    const ModelDescription s = parseModel(withSeparator(test::defaultModelText()), "separator.yaml", ".");
    d.pf_contact = s.pf_contact;
    const ActivityResult r = test::runSweep(d, 0, 60, 30);
    ASSERT_TRUE(r.ok) << r.failure;
    test::expectSymmetricTracking(r, 0.002, 0.005, 2e-4);
}

}  // namespace
