// Muscle benchmarks: the five default quadriceps bundles' tension and body forces (one realize to Dynamics of a
// femur + free patella system), Kebbach's exact muscle sharing for five muscles, and 0.2 s of activation dynamics
// integrated by Runge-Kutta-Merson (accuracy 1e-6).
#include "engine/ModelFile.h"
#include "forces/HillMuscle.h"
#include "forces/MuscleSharing.h"

#include <benchmark/benchmark.h>

using namespace trochlea;
using namespace SimTK;

namespace {

struct Rig {
    ModelDescription model = loadModelFile(std::string(TROCHLEA_DATA_DIR) + "/models/default.yaml");
    MultibodySystem system;
    SimbodyMatterSubsystem matter{system};
    GeneralForceSubsystem forces{system};
    MobilizedBody patella;  // Free, or welded in its reference pose
    std::vector<const HillMuscle*> muscles;
    State state;
    explicit Rig(bool welded = false, const HillMuscleOptions& o = {}) {
        const Body::Rigid body(SimTK::MassProperties(0.035, Vec3(0), UnitInertia(1e-4)));
        if (welded)
            patella = MobilizedBody::Weld(matter.Ground(), Transform(model.patella_initial.p_FP), body, Transform());
        else
            patella = MobilizedBody::Free(matter.Ground(), body);
        const std::array<MobilizedBodyIndex, 3> ids{GroundIndex, MobilizedBodyIndex(), patella.getMobilizedBodyIndex()};
        for (const MuscleDescription& d : model.muscles) {
            auto* m = new HillMuscle(forces, matter, d, ids, o);
            Force::Custom(forces, m);
            muscles.push_back(m);
        }
        state = system.realizeTopology();
        if (!welded) {
            patella.setQToFitTranslation(state, model.patella_initial.p_FP + Vec3(0, -0.01, 0));
            patella.setUToFitLinearVelocity(state, Vec3(0, -0.05, 0));
        }
        for (const HillMuscle* m : muscles) {
            m->setExcitation(state, 0.5);
            m->setActivation(state, 0.3);
        }
    }
};

void BM_FiveMusclesRealizeDynamics(benchmark::State& st) {
    Rig rig;
    for (auto _ : st) {
        rig.state.invalidateAllCacheAtOrAbove(Stage::Position);
        rig.system.realize(rig.state, Stage::Dynamics);
        benchmark::DoNotOptimize(rig.system.getRigidBodyForces(rig.state, Stage::Dynamics)[1]);
    }
}
BENCHMARK(BM_FiveMusclesRealizeDynamics);

void BM_OneMuscleTension(benchmark::State& st) {
    Rig rig;
    rig.system.realize(rig.state, Stage::Velocity);
    for (auto _ : st) benchmark::DoNotOptimize(rig.muscles[2]->calcTension(rig.state));
}
BENCHMARK(BM_OneMuscleTension);

void BM_ShareMomentFiveMuscles(benchmark::State& st) {
    const std::vector<double> V{2.1e-4, 2.0e-4, 6.0e-4, 1.6e-4, 1.6e-4}, D{95, 75, 220, 55, 45};
    double tau = 10;
    for (auto _ : st) {
        benchmark::DoNotOptimize(shareMoment(V, D, tau));
        tau = tau > 450 ? 10 : tau + 7;  // sweep through unclipped, clipped and near-capacity cases
    }
}
BENCHMARK(BM_ShareMomentFiveMuscles);

void BM_ActivationStep200ms(benchmark::State& st) {
    Rig rig(true);  // only the five activations move
    for (const HillMuscle* m : rig.muscles) m->setExcitation(rig.state, 1.0);
    for (auto _ : st) {
        State s = rig.state;
        RungeKuttaMersonIntegrator integrator(rig.system);
        integrator.setAccuracy(1e-6);
        integrator.initialize(s);
        while (integrator.getTime() < 0.2) integrator.stepTo(0.2);
        benchmark::DoNotOptimize(integrator.getState().getZ()[0]);
    }
}
BENCHMARK(BM_ActivationStep200ms)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
