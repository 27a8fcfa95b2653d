// Tests of the Simbody elastic foundation force: equal and opposite body forces equal to the pure evaluation's,
// energy consistent with the force, and the built-in femoral component on the built-in tibial insert (both
// condyles loaded alike by symmetry).
#include "contact/ElasticFoundationContactForce.h"

#include "ContactTestMeshes.h"
#include "bodies/ParametricFemoralComponent.h"
#include "bodies/ParametricTibialInsert.h"
#include "contact/ElasticFoundationLaw.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

namespace trochlea {
namespace {

using SimTK::Rotation;
using SimTK::SpatialVec;
using SimTK::Transform;
using SimTK::Vec3;

// Ground holds the target mesh (placed by X_GT), a free body the casting mesh (placed in it by X_BC).
struct Rig {
    SimTK::MultibodySystem system;
    SimTK::SimbodyMatterSubsystem matter{system};
    SimTK::GeneralForceSubsystem forces{system};
    SimTK::MobilizedBody::Free body;
    const ElasticFoundationContactForce* contact = nullptr;

    Rig(std::shared_ptr<const MeshScene> target, const Transform& X_GT, std::shared_ptr<const MeshScene> casting,
        const Transform& X_BC, const ElasticFoundationOptions& o) {
        SimTK::Body::Rigid b(SimTK::MassProperties(1.0, Vec3(0), SimTK::UnitInertia(1e-3)));
        body = SimTK::MobilizedBody::Free(matter.Ground(), b);
        auto* impl = new ElasticFoundationContactForce(matter, {SimTK::GroundIndex, X_GT, target},
                                                       {body.getMobilizedBodyIndex(), X_BC, casting}, o,
                                                       EfCasting::Second);
        contact = impl;
        SimTK::Force::Custom(forces, impl);
        system.realizeTopology();
    }
    // The contact's body forces alone (ground and the body), in state s (realized to Velocity).
    SimTK::Vector_<SpatialVec> contactBodyForces(const SimTK::State& s) const {
        SimTK::Vector_<SpatialVec> bf(matter.getNumBodies());
        bf.setToZero();
        SimTK::Vector_<Vec3> pf;
        SimTK::Vector mf(matter.getNumMobilities());
        contact->calcForce(s, bf, pf, mf);
        return bf;
    }
};

SpatialVec aboutGroundOrigin(const SpatialVec& F, const Vec3& origin) {  // moment shifted from `origin` to 0
    return SpatialVec(F[0] + SimTK::cross(origin, F[1]), F[1]);
}

// A sphere patch (radius R, on a free body placed by X_BC) and a plate fixed in ground (tilted and offset by X_GT),
// the patch to be pressed d = 0.1 mm into the plate.
struct PressedSphere {
    const double R = 0.02, d = 1e-4;
    std::shared_ptr<const MeshScene> sphere = std::make_shared<const MeshScene>(
        test::spherePatch(R, SimTK::Pi / 2 - 0.15, SimTK::Pi / 2 + 0.15, 60, -0.15, 0.15, 60));
    std::shared_ptr<const MeshScene> plate = std::make_shared<const MeshScene>(test::flatGrid(0.01, 10));
    Transform X_GT{Rotation(0.3, SimTK::XAxis), Vec3(0.01, 0.02, -0.03)};
    Transform X_BC{Rotation(0.5, SimTK::ZAxis), Vec3(0.004, -0.002, 0.001)};
};

// (f) A sphere patch on a free body pressed 0.1 mm into a plate fixed (tilted, offset) in ground.
TEST(ElasticFoundationForce, EqualOppositeAndEqualToPureEvaluation) {
    const PressedSphere c;
    const double R = c.R, d = c.d;
    const auto &sphere = c.sphere, &plate = c.plate;
    const Transform &X_GT = c.X_GT, &X_BC = c.X_BC;
    ElasticFoundationOptions o;
    Rig rig(plate, X_GT, sphere, X_BC, o);
    // The casting mesh placed in T as in the query tests: patch centre (+x) turned to -z, centre at R - d.
    const Transform X_TC(Rotation(SimTK::Pi / 2, SimTK::YAxis), Vec3(0.001, -0.0015, R - d));
    SimTK::State s = rig.system.getDefaultState();
    rig.body.setQToFitTransform(s, X_GT * X_TC * ~X_BC);
    rig.system.realize(s, SimTK::Stage::Dynamics);

    const SimTK::Vector_<SpatialVec> bf = rig.contactBodyForces(s);
    const EfContactResult res = rig.contact->evaluate(s);
    ASSERT_GT(res.triangles.size(), 50u);
    const double F = res.total.load_N;
    const Vec3 oB = rig.body.getBodyOriginLocation(s);
    const SpatialVec onBody = aboutGroundOrigin(bf[rig.body.getMobilizedBodyIndex()], oB);
    const SpatialVec onGround = aboutGroundOrigin(bf[SimTK::GroundIndex], Vec3(0));
    // Equal and opposite, moments included.
    EXPECT_NEAR((onBody[1] + onGround[1]).norm(), 0.0, 1e-12 * F);
    EXPECT_NEAR((onBody[0] + onGround[0]).norm(), 0.0, 1e-12 * F);
    // The pure evaluation in the target mesh frame, mapped to ground by hand.
    MeshOverlapWorkspace ws;
    EfContactResult pure;
    evaluateElasticFoundation(*sphere, *plate, X_TC, Transform(), o, ws, pure);
    EXPECT_NEAR((onBody[1] - X_GT.R() * pure.total.force).norm(), 0.0, 1e-10 * F);
    EXPECT_NEAR((res.total.force - X_GT.R() * pure.total.force).norm(), 0.0, 1e-10 * F);
    // ... and the body force as the sum of per-triangle point forces -n A P (independent of the resultant path).
    SimTK::Vector_<SpatialVec> perTri(rig.matter.getNumBodies());
    perTri.setToZero();
    for (const EfTriangleContact& t : pure.triangles) {
        const Vec3 f_G = X_GT.R() * (-t.area * t.pressure * t.normal), p_G = X_GT * t.centre;
        rig.body.applyForceToBodyPoint(s, rig.body.findStationAtGroundPoint(s, p_G), f_G, perTri);
    }
    const SpatialVec& a = perTri[rig.body.getMobilizedBodyIndex()];
    const SpatialVec& b = bf[rig.body.getMobilizedBodyIndex()];
    EXPECT_NEAR((a[1] - b[1]).norm(), 0.0, 1e-10 * F);
    EXPECT_NEAR((a[0] - b[0]).norm(), 0.0, 1e-10 * F * 0.01);
    EXPECT_NEAR(rig.contact->calcPotentialEnergy(s), pure.energy, 1e-12 * pure.energy);
    // The force pushes the sphere out along the plate normal (ground: X_GT's z axis).
    EXPECT_GT(SimTK::dot(onBody[1], X_GT.R() * Vec3(0, 0, 1)), 0.99 * F);
}

// A force evaluated along a sequence of states (a repeat of the last pose with other velocities, another pose,
// the first pose again) gives, bit for bit, what a force that never saw the earlier states gives; with damping,
// so that the velocity-only change must change the force.
TEST(ElasticFoundationForce, RepeatedPosesGiveTheColdResult) {
    const PressedSphere c;
    const double R = c.R, d = c.d;
    const auto &sphere = c.sphere, &plate = c.plate;
    const Transform &X_GT = c.X_GT, &X_BC = c.X_BC;
    ElasticFoundationOptions o;
    o.hunt_crossley_damping = 0.5;
    const Transform X_TC(Rotation(SimTK::Pi / 2, SimTK::YAxis), Vec3(0.001, -0.0015, R - d));
    const Transform X_TC2(Rotation(SimTK::Pi / 2 + 0.002, SimTK::YAxis), Vec3(0.0012, -0.0015, R - 0.7 * d));
    struct Step {
        Transform X_TC;
        double vz;  // m/s, along the plate normal
    };
    const std::vector<Step> steps{{X_TC, 0.0}, {X_TC, -0.02}, {X_TC2, -0.02}, {X_TC, 0.01}, {X_TC, 0.01}};
    auto bodyForces = [&](Rig& rig, const Step& st, EfContactResult& res) {
        SimTK::State s = rig.system.getDefaultState();
        rig.body.setQToFitTransform(s, X_GT * st.X_TC * ~X_BC);
        rig.body.setUToFitLinearVelocity(s, X_GT.R() * Vec3(0, 0, st.vz));
        rig.system.realize(s, SimTK::Stage::Velocity);
        const SimTK::Vector_<SpatialVec> bf = rig.contactBodyForces(s);
        res = rig.contact->evaluate(s);
        return bf[rig.body.getMobilizedBodyIndex()];
    };
    auto same = [](const SpatialVec& a, const SpatialVec& b) { return std::memcmp(&a, &b, sizeof a) == 0; };
    Rig warm(plate, X_GT, sphere, X_BC, o);
    std::vector<SpatialVec> seen;
    for (std::size_t k = 0; k < steps.size(); ++k) {
        Rig cold(plate, X_GT, sphere, X_BC, o);
        EfContactResult rw, rc;
        const SpatialVec fw = bodyForces(warm, steps[k], rw), fc = bodyForces(cold, steps[k], rc);
        EXPECT_TRUE(same(fw, fc)) << "step " << k;
        ASSERT_EQ(rw.triangles.size(), rc.triangles.size()) << "step " << k;
        ASSERT_GT(rw.triangles.size(), 50u);
        EXPECT_EQ(std::memcmp(&rw.total.force, &rc.total.force, sizeof(Vec3)), 0) << "step " << k;
        EXPECT_EQ(std::memcmp(&rw.energy, &rc.energy, sizeof(double)), 0) << "step " << k;
        seen.push_back(fw);
    }
    EXPECT_FALSE(same(seen[0], seen[1]));  // damping: the velocity-only change changes the force
    EXPECT_FALSE(same(seen[1], seen[2]));
    EXPECT_TRUE(same(seen[3], seen[4]));
}

// Hunt-Crossley damping carries the free-edge weight: a flat plate (10 x 10 mm) pressed 0.2 mm into a target plate
// [-20, 20]^2 mm (1 mm cells) and moving into it at 2 cm/s gets F = (1 + 1.5 c_H dd/dt) sum_i A_i w_i K d/h, with
// w_i = clamp((20 mm - x_i)/1 mm, 0, 1) at its ray centres x_i, both clear of the target's free edge at x = 20 mm
// and with part of it over the last ring of triangles.
TEST(ElasticFoundationForce, DampingCarriesTheFreeEdgeWeight) {
    auto casting = std::make_shared<const MeshScene>(test::flatGrid(0.005, 10));
    auto target = std::make_shared<const MeshScene>(test::flatGrid(0.02, 40));
    ElasticFoundationOptions o;
    o.hunt_crossley_damping = 20;
    const double d = 2e-4, vIn = 0.02, K = foundationModulus(o.E, o.nu), h = 0.01;
    Rig rig(target, Transform(), casting, Transform(), o);
    for (double sx : {0.0, 0.0151, 0.0187}) {
        const Transform X_TC(Rotation(SimTK::Pi, SimTK::XAxis), Vec3(sx, 0, -d));
        double weighted = 0;  // sum_i A_i w_i
        for (int t = 0; t < casting->triangleCount(); ++t) {
            const MeshScene::Triangle& T = casting->triangle(t);
            const double x = (X_TC * ((T.a + T.b + T.c) / 3.0))[0];
            weighted += T.area * std::clamp((0.02 - x) / 0.001, 0.0, 1.0);
        }
        SimTK::State s = rig.system.getDefaultState();
        rig.body.setQToFitTransform(s, X_TC);
        rig.body.setUToFitLinearVelocity(s, Vec3(0, 0, -vIn));  // deeper into the target (normal -z)
        rig.system.realize(s, SimTK::Stage::Velocity);
        const SimTK::Vector_<SpatialVec> bf = rig.contactBodyForces(s);
        const double expected = (1 + 1.5 * o.hunt_crossley_damping * vIn) * weighted * K * d / h;
        EXPECT_NEAR(bf[rig.body.getMobilizedBodyIndex()][1][2], expected, 1e-10 * expected) << "x " << sx;
    }
}

// Energy and force agree: -dE/dz along the plate normal matches the normal force (central difference, 0.5 um:
// the triangle set changes by a few edge triangles whose pressure is near zero; 1 % tolerance).
TEST(ElasticFoundationForce, EnergyGradientMatchesForce) {
    const double R = 0.02;
    auto sphere = std::make_shared<const MeshScene>(
        test::spherePatch(R, SimTK::Pi / 2 - 0.15, SimTK::Pi / 2 + 0.15, 80, -0.15, 0.15, 80));
    auto plate = std::make_shared<const MeshScene>(test::flatGrid(0.01, 10));
    ElasticFoundationOptions o;
    o.linear = false;
    o.casting_thickness = o.target_thickness = 5e-4;
    Rig rig(plate, Transform(), sphere, Transform(), o);
    auto energyAt = [&](double d, double* fz) {
        SimTK::State s = rig.system.getDefaultState();
        rig.body.setQToFitTransform(s, Transform(Rotation(SimTK::Pi / 2, SimTK::YAxis), Vec3(0, 0, R - d)));
        rig.system.realize(s, SimTK::Stage::Position);
        const EfContactResult r = rig.contact->evaluate(s);
        if (fz) *fz = r.total.force[2];
        return r.energy;
    };
    const double d = 1.5e-4, h = 5e-7;
    double fz = 0;
    energyAt(d, &fz);
    const double dEdd = (energyAt(d + h, nullptr) - energyAt(d - h, nullptr)) / (2 * h);
    EXPECT_NEAR(dEdd, fz, 0.01 * fz);  // deeper costs energy: dE/dd = F (the force resists the approach)
}

// A free body carrying the casting mesh (placed in it by X_BC) dropped under gravity (-z) from a height onto a
// plate fixed in ground facing +z at z = 0; no damping anywhere. Integrates with Runge-Kutta-Merson (error-
// controlled explicit, accuracy 1e-9: the contact is stiff only during ~1 ms) and samples the total energy
// (kinetic + gravity + elastic foundation) every 0.05 ms until tEnd, or until the first sample out of contact after
// the bounce. Returns the samples and the body's lowest z.
struct Bounce {
    std::vector<double> energy;
    std::vector<bool> inContact;
    double minZ = SimTK::Infinity, finalVz = 0, maxLateral = 0, maxAngle = 0;
};
Bounce dropOnPlate(std::shared_ptr<const MeshScene> casting, const Transform& X_BC, double z0, double vz0,
                   double tEnd, const ElasticFoundationOptions& o) {
    auto plate = std::make_shared<const MeshScene>(test::flatGrid(0.03, 12));
    Rig rig(plate, Transform(), casting, X_BC, o);
    SimTK::Force::Gravity(rig.forces, rig.matter, SimTK::UnitVec3(0, 0, -1), 9.81);
    rig.system.realizeTopology();
    SimTK::State s = rig.system.getDefaultState();
    rig.body.setQToFitTranslation(s, Vec3(0, 0, z0));
    rig.body.setUToFitLinearVelocity(s, Vec3(0, 0, vz0));
    SimTK::RungeKuttaMersonIntegrator integ(rig.system);
    integ.setAccuracy(1e-9);
    SimTK::TimeStepper ts(rig.system, integ);
    ts.initialize(s);
    Bounce b;
    for (double t = 0; t <= tEnd + 1e-12; t += 5e-5) {
        if (t > 0) ts.stepTo(t);
        const SimTK::State& st = integ.getState();
        rig.system.realize(st, SimTK::Stage::Dynamics);
        b.energy.push_back(rig.system.calcEnergy(st));
        b.inContact.push_back(rig.contact->lastResult().total.triangles > 0);
        const Transform X_GB = rig.body.getBodyTransform(st);
        b.minZ = std::min(b.minZ, X_GB.p()[2]);
        b.maxLateral = std::max(b.maxLateral, std::hypot(X_GB.p()[0], X_GB.p()[1]));
        b.maxAngle = std::max(b.maxAngle, X_GB.R().convertRotationToAngleAxis()[0]);
        b.finalVz = rig.body.getBodyOriginVelocity(st)[2];
        if (b.inContact.size() > 1 && !b.inContact.back() && b.inContact[b.inContact.size() - 2]) break;
    }
    return b;
}

// A flat block (20 x 20 mm face, every triangle parallel to the plate) bouncing on the plate: the foundation's
// energy is then the exact potential of its force, so the total energy stays constant through the bounce, within
// the integrator's tolerance, and the block comes back up at the speed it hit.
TEST(ElasticFoundationForce, FlatBlockBounceConservesEnergy) {
    auto block = std::make_shared<const MeshScene>(test::flatGrid(0.01, 10));
    const Transform X_BC(Rotation(SimTK::Pi, SimTK::XAxis), Vec3(0));  // face normal -z, at the body origin
    const Bounce b = dropOnPlate(block, X_BC, 1e-3, -0.2, 0.01, ElasticFoundationOptions());
    const double E0 = b.energy.front();
    double drift = 0;
    int contactSamples = 0;
    for (std::size_t k = 0; k < b.energy.size(); ++k) {
        drift = std::max(drift, std::abs(b.energy[k] - E0));
        contactSamples += b.inContact[k];
    }
    const double v0 = std::sqrt(0.2 * 0.2 + 2 * 9.81 * 1e-3);  // impact speed; kinetic energy 0.5 v0^2 (1 kg)
    std::printf("flat block: lowest z %.3f um, %d samples in contact, energy drift %.3e J of %.3e J kinetic\n",
                1e6 * b.minZ, contactSamples, drift, 0.5 * v0 * v0);
    ASSERT_LT(b.minZ, -1e-5);         // it did press into the foundation (~84 um by k = K A / h)
    ASSERT_GT(contactSamples, 5);
    EXPECT_GT(b.finalVz, 0.0);        // and came back up
    EXPECT_LT(drift, 1e-6 * 0.5 * v0 * v0);
    EXPECT_LT(b.maxLateral, 1e-9);    // symmetric: no sideways drift, no tilt
    EXPECT_LT(b.maxAngle, 1e-7);
}

// A sphere (R 20 mm) bouncing: triangles enter and leave contact one by one and their rays follow the sphere's
// normals, so the foundation energy is the potential only to the discretization; but the force depends on the
// position only, so after the bounce (out of contact again) the total energy is what it was before.
TEST(ElasticFoundationForce, SphereBounceReturnsItsEnergy) {
    const double R = 0.02;
    auto sphere = std::make_shared<const MeshScene>(
        test::spherePatch(R, SimTK::Pi / 2 - 0.15, SimTK::Pi / 2 + 0.15, 60, -0.15, 0.15, 60));
    const Transform X_BC(Rotation(SimTK::Pi / 2, SimTK::YAxis), Vec3(0));  // patch centre (+x) turned to -z
    // Impact at 0.06 m/s: ~0.15 mm deep (E = pi K R d^3 / (3 h)), contact radius ~2.4 mm, inside the patch.
    const Bounce b = dropOnPlate(sphere, X_BC, R + 1e-4, -0.03, 0.05, ElasticFoundationOptions());
    ASSERT_FALSE(b.inContact.front());
    ASSERT_FALSE(b.inContact.back());
    int contactSamples = 0;
    for (bool c : b.inContact) contactSamples += c;
    const double E0 = b.energy.front(), E1 = b.energy.back();
    const double v0 = std::sqrt(0.03 * 0.03 + 2 * 9.81 * 1e-4);
    std::printf("sphere: lowest centre z - R %.3f um, %d samples in contact, energy after - before %.3e J of "
                "%.3e J kinetic\n", 1e6 * (b.minZ - R), contactSamples, E1 - E0, 0.5 * v0 * v0);
    ASSERT_LT(b.minZ - R, -1e-5);
    ASSERT_GT(contactSamples, 5);
    EXPECT_GT(b.finalVz, 0.0);
    EXPECT_NEAR(E1, E0, 5e-6 * 0.5 * v0 * v0);  // measured 6e-7 at integrator accuracy 1e-9
}

// (g) The built-in femoral component (facet heights equal, sulcus centred) on the built-in insert, the insert's
// lowest points 0.5 mm above the distal condyles' lowest point: two compartments, equal loads by symmetry.
TEST(ElasticFoundationForce, BuiltinFemurOnInsertLoadsBothCondylesAlike) {
    FemoralComponentParams fp;
    fp.medial_facet_height = fp.lateral_facet_height;
    const TriangleMesh femur = makeFemoralComponent(fp);
    const TriangleMesh insert = makeTibialInsert(TibialInsertParams());
    Vec3 low(0, SimTK::Infinity, 0);
    for (const Vec3& v : femur.vertices) {
        if (v[1] < low[1]) low = v;
    }
    auto fs = std::make_shared<const MeshScene>(femur);
    auto is = std::make_shared<const MeshScene>(insert);
    ElasticFoundationOptions o;  // DM values: E 46.3 MPa, nu 0.46, 5 + 5 mm
    SimTK::MultibodySystem system;
    SimTK::SimbodyMatterSubsystem matter(system);
    SimTK::GeneralForceSubsystem forces(system);
    SimTK::MobilizedBody::Free tibia(matter.Ground(),
                                     SimTK::Body::Rigid(SimTK::MassProperties(1, Vec3(0), SimTK::UnitInertia(1e-3))));
    auto* impl = new ElasticFoundationContactForce(matter, {SimTK::GroundIndex, Transform(), fs},
                                                   {tibia.getMobilizedBodyIndex(), Transform(), is}, o);
    SimTK::Force::Custom custom(forces, impl);
    system.realizeTopology();
    EXPECT_FALSE(impl->castingIsFirst());  // the insert has fewer triangles
    SimTK::State s = system.getDefaultState();
    const Vec3 p_FT(low[0], low[1] + 5e-4, 0);
    tibia.setQToFitTranslation(s, p_FT);
    system.realize(s, SimTK::Stage::Dynamics);
    const EfContactResult r = impl->evaluate(s);
    std::printf("femur lowest vertex (%.4f, %.4f, %.4f) mm; insert origin at (%.4f, %.4f, 0) mm; "
                "%d + %d triangles, %d rays, %zu in contact\n",
                1e3 * low[0], 1e3 * low[1], 1e3 * low[2], 1e3 * p_FT[0], 1e3 * p_FT[1], is->triangleCount(),
                fs->triangleCount(), r.rays, r.triangles.size());
    std::printf("medial %.3f N at z %.3f mm, lateral %.3f N at z %.3f mm, area %.1f mm^2, max %.3f MPa\n",
                r.medial.load_N, 1e3 * r.medial.centre_of_pressure[2], r.lateral.load_N,
                1e3 * r.lateral.centre_of_pressure[2], 1e6 * r.total.area, 1e-6 * r.total.max_pressure);
    ASSERT_GT(r.medial.load_N, 10.0);
    ASSERT_GT(r.lateral.load_N, 10.0);
    EXPECT_NEAR(r.medial.load_N / r.lateral.load_N, 1.0, 0.02);
    EXPECT_NEAR(r.medial.centre_of_pressure[2], -r.lateral.centre_of_pressure[2], 1e-4);
    EXPECT_LT(r.medial.centre_of_pressure[2], -0.01);
    EXPECT_GT(r.lateral.centre_of_pressure[2], 0.01);
    // The femur pushes the tibia down (-y): the casting (insert) force.
    EXPECT_LT(r.total.force[1], -0.95 * r.total.load_N);
    EXPECT_NEAR(r.total.force[2], 0.0, 0.02 * r.total.load_N);
}

}  // namespace
}  // namespace trochlea
