// Knee benchmarks on the built-in knee: one PF contact evaluation, one residual (Simbody realize + all forces),
// one equilibrium solve (a 1-degree continuation step and a cold start), and the whole 0-120 degree sweep; with the
// free tibia: one 12-unknown equilibrium solve (a 1-degree continuation step), the whole seated extension (the
// built-in knee with its default integrator and with SemiExplicitEuler2, and the DM knee) and the whole squat.
#include "contact/SphereMeshQuery.h"
#include "engine/ModelFile.h"
#include "engine/ModelLoader.h"
#include "engine/Units.h"
#include "knee/KneeCoordinates.h"
#include "knee/KneeEquilibrium.h"
#include "knee/KneeModel.h"
#include "knee/PatellaEquilibrium.h"
#include "knee/QuasiStaticSweep.h"
#include "knee/SeatedExtension.h"
#include "knee/Squat.h"

#include <benchmark/benchmark.h>

#include <cstdio>
#include <memory>
#include <string>

using namespace trochlea;

namespace {

ModelDescription defaultModel() { return loadModelFile(std::string(TROCHLEA_DATA_DIR) + "/models/default.yaml"); }

// The knee with the patella in equilibrium at `flexion_deg`, reached by a 1-degree sweep.
std::unique_ptr<KneeModel> kneeAt(double flexion_deg, SimTK::Vec6* previous = nullptr) {
    ModelDescription d = defaultModel();
    d.sweep.flexion_to = units::deg(flexion_deg);
    auto knee = std::make_unique<KneeModel>(d);
    QuasiStaticSweep sweep(d.sweep);
    if (!sweep.run(*knee).ok) throw std::runtime_error("sweep failed");
    if (previous) {
        ModelDescription d2 = d;
        d2.sweep.flexion_to = units::deg(flexion_deg - 1);
        KneeModel k2(d2);
        QuasiStaticSweep s2(d2.sweep);
        s2.run(k2);
        *previous = k2.patellaQ();
    }
    return knee;
}

void BM_PfContactQueryBuiltin45(benchmark::State& st) {
    auto knee = kneeAt(45);
    const ImplantGeometry& g = knee->implants();
    const MeshScene scene(g.femoral_M);
    knee->system().realize(knee->state(), SimTK::Stage::Position);
    const SimTK::Transform X_FP = knee->matter().getMobilizedBody(knee->patellaIndex()).getBodyTransform(knee->state());
    const SimTK::Vec3 c_M = ~g.X_FM_femoral * (X_FP * g.button_sphere_P.centre);
    const SimTK::Vec3 axis_M = ~g.X_FM_femoral.R() * (X_FP.R() * g.button_cap_axis_P);
    SphereQueryWorkspace ws;
    std::vector<ContactRegion> regions;
    for (auto _ : st) {
        findSphereContacts(scene, c_M, g.button_sphere_P.radius, axis_M, std::cos(g.button_cap_half_angle), ws,
                           regions);
        benchmark::DoNotOptimize(regions.data());
    }
    st.counters["regions"] = double(regions.size());
    st.counters["triangles"] = double(g.femoral_M.triangleCount());
}
BENCHMARK(BM_PfContactQueryBuiltin45);

void BM_PfContactForceEvaluateBuiltin45(benchmark::State& st) {
    auto knee = kneeAt(45);
    knee->system().realize(knee->state(), SimTK::Stage::Velocity);
    for (auto _ : st) benchmark::DoNotOptimize(knee->pfContact().evaluate(knee->state()).total_N);
}
BENCHMARK(BM_PfContactForceEvaluateBuiltin45);

void BM_PatellaResidual45(benchmark::State& st) {
    auto knee = kneeAt(45);
    SimTK::Vec6 q = knee->patellaQ();
    int i = 0;
    for (auto _ : st) {
        q[3] += (++i & 1) ? 1e-9 : -1e-9;  // a new pose each time, as in the solver
        knee->setPatellaQ(q);
        benchmark::DoNotOptimize(knee->calcPatellaGeneralizedForce()[0]);
    }
}
BENCHMARK(BM_PatellaResidual45);

void BM_EquilibriumContinuationStep45(benchmark::State& st) {
    SimTK::Vec6 previous;
    auto knee = kneeAt(45, &previous);
    PatellaEquilibriumSolver solver(*knee);
    EquilibriumReport rep;
    for (auto _ : st) {
        rep = solver.solve(previous);
        if (!rep.converged) st.SkipWithError("did not converge");
    }
    st.counters["iterations"] = rep.iterations;
    st.counters["evaluations"] = rep.evaluations;
}
BENCHMARK(BM_EquilibriumContinuationStep45)->Unit(benchmark::kMillisecond);

void BM_EquilibriumColdStart0(benchmark::State& st) {
    const ModelDescription d = defaultModel();
    KneeModel knee(d);
    knee.setTibiaPose(tibiaPoseAt(d.tibia_path, 0));
    const SimTK::Vec6 q0 = knee.patellaQ();
    PatellaEquilibriumSolver solver(knee);
    EquilibriumReport rep;
    for (auto _ : st) {
        rep = solver.solve(q0);
        if (!rep.converged) st.SkipWithError("did not converge");
    }
    st.counters["iterations"] = rep.iterations;
    st.counters["evaluations"] = rep.evaluations;
}
BENCHMARK(BM_EquilibriumColdStart0)->Unit(benchmark::kMillisecond);

void BM_ModelBuild(benchmark::State& st) {
    const ModelDescription d = defaultModel();
    for (auto _ : st) {
        KneeModel knee(d);
        benchmark::DoNotOptimize(&knee);
    }
}
BENCHMARK(BM_ModelBuild)->Unit(benchmark::kMillisecond);

void BM_Sweep0To120By1(benchmark::State& st) {
    const ModelDescription d = defaultModel();
    KneeModel knee(d);
    const SimTK::Vec6 q0 = knee.patellaQ();
    for (auto _ : st) {
        knee.setPatellaQ(q0);
        QuasiStaticSweep sweep(d.sweep);
        const ActivityResult r = sweep.run(knee);
        if (!r.ok) st.SkipWithError(r.failure.c_str());
    }
}
BENCHMARK(BM_Sweep0To120By1)->Unit(benchmark::kMillisecond);

// The 12-unknown solve (tibia's five, patella's six, quadriceps force) at 45 deg of seated flexion, from the solution
// at 46 deg: one continuation step of the seated extension's static table.
void BM_FullEquilibrium12ContinuationStep45(benchmark::State& st) {
    ModelDescription d = defaultModel();
    d.gravity_F = SimTK::Vec3(-9.81, 0, 0);
    KneeModel knee(d);
    const KneeEquilibriumReport prev = solveKneeEquilibriumAt(knee, units::deg(46), true);
    if (!prev.eq.converged) {
        st.SkipWithError("the 46 deg start did not converge");
        return;
    }
    KneeEquilibriumSolver solver(knee, true);
    SimTK::Vec6 t = prev.tibia_q;
    t[0] = units::deg(45) * knee.tibiaFlexionSign();
    KneeEquilibriumReport rep;
    for (auto _ : st) {
        rep = solver.solve(t, prev.eq.q, prev.quadriceps_force_N);
        if (!rep.eq.converged) st.SkipWithError("did not converge");
    }
    st.counters["iterations"] = rep.eq.iterations;
    st.counters["evaluations"] = rep.eq.evaluations;
}
BENCHMARK(BM_FullEquilibrium12ContinuationStep45)->Unit(benchmark::kMillisecond);

// The integrator's steps and force evaluations of a dynamic run (its table's "integrator work" comment) as counters.
void integratorWorkCounters(benchmark::State& st, const ActivityResult& r) {
    for (const std::string& c : r.table.comments()) {
        int steps = 0, attempted = 0, evaluations = 0;
        if (std::sscanf(c.c_str(), "integrator work: %d steps (%d attempted), %d force evaluations", &steps, &attempted,
                        &evaluations) == 3) {
            st.counters["steps"] = steps;
            st.counters["force_evaluations"] = evaluations;
        }
    }
}

// The whole seated extension 80 -> 10 -> 80 deg at 20 deg/s: the starting equilibrium, the static force table and
// the integration (7.5 s of motion), with the activity's default integrator (bdf2) or a named one; counters: the
// integrator's steps and force evaluations (from the table's header).
void seatedCycle(benchmark::State& st, ModelDescription d, const std::string& integrator) {
    if (!integrator.empty()) {
        d.activity.integrator = integrator;
        d.activity.integrator_given = true;
    }
    ActivityResult r;
    for (auto _ : st) {
        KneeModel knee(d);
        SeatedExtension act(d);
        r = act.run(knee);
        if (!r.ok) st.SkipWithError(r.failure.c_str());
    }
    integratorWorkCounters(st, r);
}
void BM_SeatedExtensionCycle(benchmark::State& st) { seatedCycle(st, defaultModel(), ""); }
BENCHMARK(BM_SeatedExtensionCycle)->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(3);
void BM_SeatedExtensionCycleSemiExplicitEuler2(benchmark::State& st) {
    seatedCycle(st, defaultModel(), "semi-explicit-euler2");
}
BENCHMARK(BM_SeatedExtensionCycleSemiExplicitEuler2)->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(3);

// The same on the Grand Challenge DM knee (DM.osim where it lies; skipped without it).
void seatedCycleDm(benchmark::State& st, const std::string& integrator) {
    const std::string path = std::string(TROCHLEA_SHARED_DIR) + "/geometry/grand-challenge-dm/DM.osim";
    ModelDescription d;
    try {
        d = loadAnyModel(path);
    } catch (const std::exception& e) {
        st.SkipWithError((std::string("DM knee not loaded: ") + e.what()).c_str());
        return;
    }
    seatedCycle(st, d, integrator);
}
void BM_SeatedExtensionCycleDm(benchmark::State& st) { seatedCycleDm(st, ""); }
BENCHMARK(BM_SeatedExtensionCycleDm)->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(3);
void BM_SeatedExtensionCycleDmSemiExplicitEuler2(benchmark::State& st) { seatedCycleDm(st, "semi-explicit-euler2"); }
BENCHMARK(BM_SeatedExtensionCycleDmSemiExplicitEuler2)->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(3);

// The whole squat 0 -> 90 -> 0 deg at 20 deg/s in the knee rig (issue 5's target: <= 2 s on one core): the starting
// equilibria (single line, then the muscles), the feedforward table (5 deg grid, solved with the muscles) and the
// integration (9.5 s, bdf2 at 1e-3); counters: the integrator's steps and force evaluations. Measured with
// `taskset -c 0 trochlea run --activity squat` (user time, medians of 3, the machine shared with other builds):
// before (single-line table on a 1 deg grid, whose solve at 59 deg failed after a 2 s damped relaxation: 4.8 s CPU
// of it) 4.65 s, 3,395 steps, 10,083 force evaluations; now 1.56 s, 2,057 steps, 8,504 force evaluations (both with
// main's contact code at 43fc9a1; on a loaded machine earlier 5.73 s against 1.96 s: start and table 0.2 s,
// integration and recording 1.6 s, model build 0.1 s).
void BM_SquatCycle(benchmark::State& st) {
    const ModelDescription d = defaultModel();
    ActivityResult r;
    for (auto _ : st) {
        KneeModel knee(d);
        Squat act(d);
        r = act.run(knee);
        if (!r.ok) st.SkipWithError(r.failure.c_str());
        st.counters["rows"] = double(r.table.rows().size());
    }
    integratorWorkCounters(st, r);
}
BENCHMARK(BM_SquatCycle)->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(3);

// The squat's non-integration phases alone: both starting equilibria and the feedforward table over 0..90 deg on the
// run's grid (Squat::kTableStepDeg) and on a 1 deg grid (the old grid's size, for comparison).
void squatFeedforward(benchmark::State& st, double step_deg) {
    const ModelDescription d = defaultModel();
    KneeModel knee(d);
    const Squat act(d);
    for (auto _ : st) {
        const Squat::Feedforward f = act.solveFeedforward(knee, step_deg);
        if (!f.failure.empty()) st.SkipWithError(f.failure.c_str());
        st.counters["points"] = double(f.flexion.size());
    }
}
void BM_SquatFeedforward(benchmark::State& st) { squatFeedforward(st, Squat::kTableStepDeg); }
BENCHMARK(BM_SquatFeedforward)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(3);
void BM_SquatFeedforward1Deg(benchmark::State& st) { squatFeedforward(st, 1.0); }
BENCHMARK(BM_SquatFeedforward1Deg)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(3);

}  // namespace

BENCHMARK_MAIN();
