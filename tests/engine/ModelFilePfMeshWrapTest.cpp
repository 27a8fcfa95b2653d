// The model-file keys of the PF contact's model (pf_contact: model: sphere | mesh, with the mesh's layer,
// proximity and law) and of a ligament bundle's wrap cylinder (`wrap:` in mm, the body named): values in SI, and
// one located message per kind of misuse.
#include "ModelFileTestUtil.h"

#include <gtest/gtest.h>

namespace trochlea {
namespace {

using namespace test;

const char* kPf = "  use_mesh_curvature: true\n";
const char* kMcl = "{body: tibia, point_mm: [4, -52, -30]}]}";

TEST(ModelFilePfContact, DefaultIsTheSphereModel) {
    const ModelDescription m = parseAsDefault(defaultModelText());
    EXPECT_EQ(m.pf_contact.model, PfContactModel::Model::Sphere);
}

TEST(ModelFilePfContact, MeshModelWithItsKeysInSi) {
    const ModelDescription m = parseAsDefault(editedDefault(
        kPf, std::string(kPf) + "  model: mesh\n  layer_thickness_mm: 8\n  max_proximity_mm: 1.5\n  law: nonlinear\n"));
    EXPECT_EQ(m.pf_contact.model, PfContactModel::Model::Mesh);
    EXPECT_DOUBLE_EQ(m.pf_contact.layer_thickness, 0.008);
    EXPECT_DOUBLE_EQ(m.pf_contact.max_proximity, 0.0015);
    EXPECT_TRUE(m.pf_contact.nonlinear);
    const ModelDescription d = parseAsDefault(editedDefault(kPf, std::string(kPf) + "  model: mesh\n"));
    EXPECT_EQ(d.pf_contact.layer_thickness, 0.0);  // 0: the button mesh's own thickness (KneeModel)
    EXPECT_FALSE(d.pf_contact.nonlinear);
}

TEST(ModelFilePfContact, SpherePressurePerRegionOrDistributed) {
    EXPECT_FALSE(parseAsDefault(defaultModelText()).pf_contact.distributed_pressure);
    EXPECT_TRUE(parseAsDefault(editedDefault(kPf, std::string(kPf) + "  pressure: distributed\n"))
                    .pf_contact.distributed_pressure);
    EXPECT_FALSE(parseAsDefault(editedDefault(kPf, std::string(kPf) + "  pressure: per-region\n"))
                     .pf_contact.distributed_pressure);
    EXPECT_EQ(parseError(editedDefault(kPf, std::string(kPf) + "  pressure: smeared\n")),
              "default.yaml:85: key 'pf_contact.pressure': expected one of per-region, distributed, got 'smeared'");
    EXPECT_EQ(parseError(editedDefault(kPf, std::string(kPf) + "  model: mesh\n  pressure: distributed\n")),
              "default.yaml:86: key 'pf_contact.pressure': not allowed: applies to model: sphere only (the Hertz "
              "sphere-to-mesh PF contact)");
}

TEST(ModelFilePfContact, MeshKeysAreRejectedForTheSphereModel) {
    EXPECT_EQ(parseError(editedDefault(kPf, std::string(kPf) + "  layer_thickness_mm: 8\n")),
              "default.yaml:85: key 'pf_contact.layer_thickness_mm': not allowed: applies to model: mesh only (the "
              "elastic-foundation PF contact)");
    EXPECT_EQ(parseError(editedDefault(kPf, std::string(kPf) + "  model: cube\n")),
              "default.yaml:85: key 'pf_contact.model': expected one of sphere, mesh, separator, got 'cube'");
}

TEST(ModelFileBundleWrap, WrapCylinderInSi) {
    const ModelDescription m = parseAsDefault(editedDefault(
        kMcl, "{body: tibia, point_mm: [4, -52, -30]}], wrap: {body: tibia, centre_mm: [0, -25, -16], axis: [2, 0, "
              "0], radius_mm: 19}}"));
    const BundleDescription* mcl = nullptr;
    for (const auto& b : m.bundles)
        if (b.name == "MCL_central") mcl = &b;
    ASSERT_NE(mcl, nullptr);
    ASSERT_TRUE(mcl->wrap_cylinder.has_value());
    EXPECT_EQ(mcl->wrap_cylinder->body, BodyId::Tibia);
    EXPECT_DOUBLE_EQ(mcl->wrap_cylinder->radius, 0.019);
    EXPECT_DOUBLE_EQ(mcl->wrap_cylinder->centre_B[1], -0.025);
    EXPECT_DOUBLE_EQ(mcl->wrap_cylinder->axis_B[0], 1.0);  // normalised
    for (const auto& b : m.bundles)
        if (b.name != "MCL_central") {
            EXPECT_FALSE(b.wrap_cylinder.has_value()) << b.name;
        }
}

TEST(ModelFileBundleWrap, Misuse) {
    const std::string e = parseError(editedDefault(
        kMcl, "{body: tibia, point_mm: [4, -52, -30]}], wrap: {body: tibia, centre_mm: [0, -25, -16], axis: [0, 0, "
              "0], radius_mm: 19}}"));
    EXPECT_NE(e.find("ligaments[12].wrap.axis"), std::string::npos) << e;
    const std::string r = parseError(editedDefault(
        kMcl, "{body: tibia, point_mm: [4, -52, -30]}], wrap: {body: tibia, centre_mm: [0, -25, -16], axis: [1, 0, "
              "0], radius_mm: -1}}"));
    EXPECT_NE(r.find("ligaments[12].wrap.radius_mm"), std::string::npos) << r;
}

// A path with a via point may wrap too (each segment over the same cylinder).
TEST(ModelFileBundleWrap, ViaPointPathsMayWrap) {
    const ModelDescription m = parseAsDefault(
        editedDefault(kMcl, "{body: tibia, point_mm: [0, -20, -30]}, {body: tibia, point_mm: [4, -52, -30]}], wrap: "
                            "{body: tibia, centre_mm: [0, -25, -16], axis: [1, 0, 0], radius_mm: 19}}"));
    bool found = false;
    for (const BundleDescription& b : m.bundles)
        if (b.name == "MCL_central") {
            found = true;
            EXPECT_EQ(b.path.size(), 3u);
            ASSERT_TRUE(b.wrap_cylinder.has_value());
            EXPECT_NEAR(b.wrap_cylinder->radius, 0.019, 1e-15);
        }
    EXPECT_TRUE(found);
}

}  // namespace
}  // namespace trochlea
