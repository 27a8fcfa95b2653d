// Tests of BundleSetForce: many bundles in one force element add, bit for bit, what the bundles add one by one
// (straight, via-point, ground-anchored, wrapped, slack, damped and undamped, Blankevoort and spring-damper), at
// general poses and velocities of two free bodies; the same system forces and accelerations as one Simbody force
// element per bundle when split into an undamped and a damped set; energy and dependsOnlyOnPositions; the
// bundles' measures taken together.
#include "forces/BundleSetForce.h"
#include "BundleTestUtil.h"

#include <gtest/gtest.h>

#include <array>
#include <cstring>
#include <memory>

namespace trochlea {
namespace {

using namespace SimTK;

using test::bundle;

// Ground (femur) and two free bodies (tibia, patella) at general poses, moving.
struct Rig {
    MultibodySystem system;
    SimbodyMatterSubsystem matter{system};
    GeneralForceSubsystem forces{system};
    MobilizedBody::Free tibia, patella;
    std::array<MobilizedBodyIndex, 3> ids;
    Rig() {
        Force::Gravity(forces, matter, -YAxis, 9.81);
        tibia = MobilizedBody::Free(matter.Ground(),
                                    Body::Rigid(SimTK::MassProperties(3.0, Vec3(0), UnitInertia(0.01, 0.002, 0.01))));
        patella = MobilizedBody::Free(matter.Ground(),
                                      Body::Rigid(SimTK::MassProperties(0.1, Vec3(0), UnitInertia(1e-4, 2e-4, 1.5e-4))));
        ids = {GroundIndex, tibia.getMobilizedBodyIndex(), patella.getMobilizedBodyIndex()};
    }
    void pose(State& s, int which) const {
        const double a = 0.1 * which;
        tibia.setQToFitTransform(s, Transform(Rotation(-0.6 - a, UnitVec3(0.1, 0.3, 1)), Vec3(0.01, -0.02 + a * 0.01, 0.003)));
        patella.setQToFitTransform(s, Transform(Rotation(0.3 + a, UnitVec3(-0.2, 0.1, 1)), Vec3(0.045, 0.012, -0.004 + a * 0.01)));
        tibia.setUToFitVelocity(s, SpatialVec(Vec3(0.2, -0.4, 1.1 - a), Vec3(0.05, -0.02, 0.03)));
        patella.setUToFitVelocity(s, SpatialVec(Vec3(-0.7, 0.3 + a, -0.5), Vec3(-0.04, 0.06, 0.02)));
    }
};

// The bundles of the test (in this order): straight femur-tibia (damped), via point on the patella (undamped),
// femur-patella spring-damper (damped), femur-tibia wrapped over a cylinder in the patella (damped), two
// consecutive points on the tibia (their pair cancels) and a zero-length segment (undamped), a slack one (damped).
std::vector<BundleDescription> descriptions() {
    using L = BundleDescription::Law;
    std::vector<BundleDescription> d;
    d.push_back(bundle("straight", L::Blankevoort, 2000, 5.0, {{BodyId::Femur, Vec3(-0.01, 0.02, 0.03)},
                                                                 {BodyId::Tibia, Vec3(0.005, -0.04, 0.025)}}));
    d.push_back(bundle("via", L::Blankevoort, 1500, 0.0, {{BodyId::Femur, Vec3(0.02, 0.05, -0.01)},
                                                           {BodyId::Patella, Vec3(0.0, 0.01, 0.002)},
                                                           {BodyId::Tibia, Vec3(0.03, -0.05, 0.0)}}));
    d.push_back(bundle("spring", L::SpringDamper, 8e4, 40.0, {{BodyId::Femur, Vec3(0.01, 0.03, 0.035)},
                                                                {BodyId::Patella, Vec3(0.002, 0.005, 0.015)}}));
    BundleDescription wrapped = bundle("wrapped", L::Blankevoort, 1800, 3.0,
                                       {{BodyId::Femur, Vec3(0.06, 0.04, -0.03)},
                                        {BodyId::Tibia, Vec3(0.03, -0.04, -0.03)}});
    d.push_back(wrapped);  // its cylinder is placed in the patella by Rig-dependent code below
    d.push_back(bundle("internal", L::Blankevoort, 1000, 0.0, {{BodyId::Femur, Vec3(-0.02, 0.01, -0.02)},
                                                                {BodyId::Tibia, Vec3(-0.015, -0.03, -0.02)},
                                                                {BodyId::Tibia, Vec3(-0.01, -0.05, -0.02)},
                                                                {BodyId::Tibia, Vec3(-0.01, -0.05, -0.02)},
                                                                {BodyId::Patella, Vec3(0.0, -0.01, 0.0)}}));
    d.push_back(bundle("slack", L::Blankevoort, 1000, 2.0, {{BodyId::Femur, Vec3(0.0, 0.0, 0.04)},
                                                             {BodyId::Tibia, Vec3(0.0, -0.03, 0.04)}}));
    return d;
}

// Adds the wrap cylinder of bundle 3: axis perpendicular to its straight line at pose 0, the line passing 3 mm
// from the axis (radius 10 mm), fixed in the patella.
void placeWrap(const Rig& rig, const State& s, BundleDescription& d) {
    const Vec3 p_a = d.path[0].station_B;
    const Vec3 p_b = rig.tibia.findStationLocationInGround(s, d.path[1].station_B);
    const Vec3 e = (p_b - p_a).normalize();
    const Vec3 axis = (e % Vec3(0, 0, 1)).normalize();
    const Vec3 side = (axis % e).normalize();
    const Vec3 centre_G = 0.5 * (p_a + p_b) + 0.003 * side;
    const Transform& X_GP = rig.patella.getBodyTransform(s);
    BundleWrapCylinder w;
    w.body = BodyId::Patella;
    w.centre_B = ~X_GP * centre_G;
    w.axis_B = ~X_GP.R() * axis;
    w.radius = 0.010;
    d.wrap_cylinder = w;
}

// Slack lengths: 8 % below the length at pose 0 (in tension), the last one 20 % above (slack).
std::vector<double> slackLengths(const Rig& rig, const State& s, const std::vector<BundleDescription>& d) {
    std::vector<double> l0;
    for (std::size_t i = 0; i < d.size(); ++i) {
        const BundleForce probe(rig.matter, d[i], 1.0, rig.ids);
        l0.push_back(probe.calcLength(s) * (i + 1 == d.size() ? 1.2 : 0.92));
    }
    return l0;
}

std::vector<std::unique_ptr<BundleForce>> make(const Rig& rig, const std::vector<BundleDescription>& d,
                                               const std::vector<double>& l0) {
    std::vector<std::unique_ptr<BundleForce>> out;
    for (std::size_t i = 0; i < d.size(); ++i) out.push_back(std::make_unique<BundleForce>(rig.matter, d[i], l0[i], rig.ids));
    return out;
}

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expectSameBits(const Vector_<SpatialVec>& a, const Vector_<SpatialVec>& b) {
    ASSERT_EQ(a.size(), b.size());
    for (int i = 0; i < a.size(); ++i)
        for (int k = 0; k < 2; ++k)
            for (int j = 0; j < 3; ++j) EXPECT_TRUE(sameBits(a[i][k][j], b[i][k][j])) << i << " " << k << " " << j << ": " << a[i][k][j] << " vs " << b[i][k][j];
}

struct Scene {
    Rig rig;
    State state;
    std::vector<BundleDescription> d;
    std::vector<double> l0;
    Scene() {
        state = rig.system.realizeTopology();
        rig.pose(state, 0);
        rig.system.realize(state, Stage::Velocity);
        d = descriptions();
        placeWrap(rig, state, d[3]);
        l0 = slackLengths(rig, state, d);
    }
};

TEST(BundleSetForce, AddsWhatTheBundlesAddOneByOneBitForBit) {
    Scene t;
    BundleSetForce set(t.rig.matter, make(t.rig, t.d, t.l0));
    ASSERT_EQ(set.bundles().size(), t.d.size());
    const int nb = t.rig.matter.getNumBodies();
    int wrapping = 0, damping = 0, pulling = 0;
    for (int pose = 0; pose < 3; ++pose) {
        t.rig.pose(t.state, pose);
        t.rig.system.realize(t.state, Stage::Velocity);
        // The physics is exercised: the wrap wraps, damped bundles lengthen while stretched, bundles pull.
        for (std::size_t i = 0; i < t.d.size(); ++i) {
            const BundleForce& b = *set.bundles()[i];
            EXPECT_EQ(b.name(), t.d[i].name);
            if (b.path().isWrapping(t.rig.matter, t.state)) ++wrapping;
            if (t.d[i].damping > 0 && b.calcStrain(t.state) > 0.01 && b.calcLengtheningSpeed(t.state) > 0) ++damping;
            if (pose == 0 && b.calcTension(t.state) > 0) ++pulling;  // l0 is 8 % short at pose 0 but the last
        }
        // An accumulator already holding forces, as Simbody's does: the order of the additions counts too.
        Vector_<SpatialVec> preload(nb);
        for (int i = 0; i < nb; ++i) preload[i] = SpatialVec(Vec3(0.1 * i - 0.3, 1.7, -2.9 + i), Vec3(11.3, -0.7 * i, 5.1));
        Vector_<SpatialVec> bySet = preload, oneByOne = preload;
        Vector_<Vec3> particles;
        Vector mobility(t.state.getNU(), 0.0);
        set.calcForce(t.state, bySet, particles, mobility);
        for (const BundleForce* b : set.bundles()) b->calcForce(t.state, oneByOne, particles, mobility);
        expectSameBits(bySet, oneByOne);
        EXPECT_GT((bySet[t.rig.ids[1]] - preload[t.rig.ids[1]]).norm(), 10.0);  // the bundles did add something
        EXPECT_EQ(mobility.norm(), 0.0);
    }
    EXPECT_EQ(wrapping, 3);
    EXPECT_GE(damping, 2);
    EXPECT_EQ(pulling, 5);
}

// measureBundles (the bodies' kinematics fetched once) gives each bundle's length, strain and tension with the same
// bits as calcLength, calcStrain and calcTension one by one: straight, via-point, wrapped, damped and slack bundles.
TEST(BundleSetForce, MeasureBundlesGivesTheOneByOneMeasuresBitForBit) {
    Scene t;
    BundleSetForce set(t.rig.matter, make(t.rig, t.d, t.l0));
    int damped = 0;
    for (int pose = 0; pose < 3; ++pose) {
        t.rig.pose(t.state, pose);
        t.rig.system.realize(t.state, Stage::Velocity);
        const std::vector<BundleForce::Measures> m = measureBundles(t.rig.matter, t.state, set.bundles());
        ASSERT_EQ(m.size(), set.bundles().size());
        for (std::size_t i = 0; i < m.size(); ++i) {
            const BundleForce& b = *set.bundles()[i];
            EXPECT_TRUE(sameBits(m[i].length_m, b.calcLength(t.state))) << b.name();
            EXPECT_TRUE(sameBits(m[i].strain, b.calcStrain(t.state))) << b.name();
            EXPECT_TRUE(sameBits(m[i].tension_N, b.calcTension(t.state))) << b.name();
            if (t.d[i].damping > 0 && b.calcLengtheningSpeed(t.state) != 0 && m[i].tension_N > 0) ++damped;
        }
    }
    EXPECT_GE(damped, 3);  // the speed term took part
}

TEST(BundleSetForce, SplitSetsGiveTheSystemForcesOfOneElementPerBundle) {
    // System A: one Force::Custom per bundle (damped and undamped interleaved). System B: as KneeModel builds it,
    // the undamped bundles in one set, then the damped ones. Same rigid-body forces and accelerations, bit for bit.
    Scene a, b;
    for (auto& f : make(a.rig, a.d, a.l0)) Force::Custom(a.rig.forces, f.release());
    std::vector<std::unique_ptr<BundleForce>> undamped, damped;
    for (auto& f : make(b.rig, b.d, b.l0)) (f->dependsOnlyOnPositions() ? undamped : damped).push_back(std::move(f));
    ASSERT_EQ(undamped.size(), 2u);
    ASSERT_EQ(damped.size(), 4u);
    auto* setU = new BundleSetForce(b.rig.matter, std::move(undamped));
    auto* setD = new BundleSetForce(b.rig.matter, std::move(damped));
    EXPECT_TRUE(setU->dependsOnlyOnPositions());
    EXPECT_FALSE(setD->dependsOnlyOnPositions());
    Force::Custom(b.rig.forces, setU);
    Force::Custom(b.rig.forces, setD);
    a.rig.system.realizeTopology();
    b.rig.system.realizeTopology();
    State sa = a.rig.system.getDefaultState(), sb = b.rig.system.getDefaultState();
    for (int pose = 0; pose < 3; ++pose) {
        a.rig.pose(sa, pose);
        b.rig.pose(sb, pose);
        a.rig.system.realize(sa, Stage::Acceleration);
        b.rig.system.realize(sb, Stage::Acceleration);
        expectSameBits(a.rig.system.getRigidBodyForces(sa, Stage::Dynamics),
                       b.rig.system.getRigidBodyForces(sb, Stage::Dynamics));
        for (int i = 0; i < sa.getNU(); ++i) EXPECT_TRUE(sameBits(sa.getUDot()[i], sb.getUDot()[i])) << i;
        // Energy: the same terms, summed in another grouping (Simbody adds each element's total).
        const double ea = a.rig.system.calcPotentialEnergy(sa), eb = b.rig.system.calcPotentialEnergy(sb);
        EXPECT_NEAR(ea, eb, 1e-14 * std::abs(ea));
        double bundles = 0;
        for (const BundleForce* f : setU->bundles()) bundles += f->calcPotentialEnergy(sb);
        EXPECT_TRUE(sameBits(setU->calcPotentialEnergy(sb), bundles));
        EXPECT_GT(bundles, 0.0);
    }
}

TEST(BundleSetForce, AnUndampedSetNeedsNoVelocities) {
    // Position-only: evaluated on a state realized to Position only (velocity kinematics not available).
    Scene t;
    std::vector<std::unique_ptr<BundleForce>> undamped;
    for (auto& f : make(t.rig, t.d, t.l0))
        if (f->dependsOnlyOnPositions() && !f->path().segmentWrap()) undamped.push_back(std::move(f));
    BundleSetForce set(t.rig.matter, std::move(undamped));
    State s = t.rig.system.getDefaultState();
    t.rig.pose(s, 1);
    t.rig.system.realize(s, Stage::Position);
    Vector_<SpatialVec> bySet(t.rig.matter.getNumBodies(), SpatialVec(Vec3(0), Vec3(0))), oneByOne = bySet;
    Vector_<Vec3> particles;
    Vector mobility(s.getNU(), 0.0);
    set.calcForce(s, bySet, particles, mobility);
    for (const BundleForce* b : set.bundles()) b->calcForce(s, oneByOne, particles, mobility);
    expectSameBits(bySet, oneByOne);
    EXPECT_GT(bySet[t.rig.ids[1]][1].norm(), 1.0);
}

}  // namespace
}  // namespace trochlea
