// The static solves that precede the seated extension's integration (issue 4), on the built-in knee and the Grand
// Challenge DM knee (DM.osim where it lies; skipped without it): the starting equilibrium at 10 deg
// (solveKneeEquilibriumAt, quadriceps force unknown), the static quadriceps table 10 -> 80 deg on the activity's grid
// and the solve at 80 deg from the table's last solution, as SeatedExtension::run does them (gravity along -X).
// Counters: residual evaluations and Newton iterations of each phase (deterministic), and the thread CPU time of the
// start and of the table (per iteration; use --benchmark_min_time or repetitions). The model build is not timed.
#include "engine/ModelFile.h"
#include "engine/ModelLoader.h"
#include "engine/Units.h"
#include "knee/KneeEquilibrium.h"
#include "knee/KneeModel.h"
#include "knee/SeatedExtension.h"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <ctime>
#include <memory>
#include <string>
#include <vector>

using namespace trochlea;

namespace {

double threadCpuSeconds() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

double median(std::vector<double> v) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

void seatedStaticSolves(benchmark::State& st, const ModelDescription& d) {
    const double lo = units::deg(10), hi = units::deg(80);
    KneeEquilibriumReport start, end;
    std::vector<double> startCpu, tableCpu;
    StaticQuadricepsTable table;
    for (auto _ : st) {
        st.PauseTiming();
        auto knee = std::make_unique<KneeModel>(d);
        knee->setGravity(SimTK::Vec3(-d.gravity_F.norm(), 0, 0));
        st.ResumeTiming();
        const double t0 = threadCpuSeconds();
        start = solveKneeEquilibriumAt(*knee, lo, true);
        const double t1 = threadCpuSeconds();
        if (!start.eq.converged) {
            st.SkipWithError("the start at 10 deg did not converge");
            return;
        }
        table = solveStaticQuadricepsTable(*knee, start, lo, hi, units::deg(SeatedExtension::kTableStepDeg));
        const double t2 = threadCpuSeconds();
        startCpu.push_back(t1 - t0);
        tableCpu.push_back(t2 - t1);
        if (!table.stopped.empty()) {
            st.SkipWithError(table.stopped.c_str());
            return;
        }
        KneeEquilibriumSolver solver(*knee, true);
        SimTK::Vec6 tq = knee->tibiaQ();
        tq[0] = hi * knee->tibiaFlexionSign();
        end = solver.solve(tq, knee->patellaQ(), knee->quadricepsForce());
        if (!end.eq.converged) st.SkipWithError("the solve at 80 deg did not converge");
        st.PauseTiming();
        knee.reset();
        st.ResumeTiming();
    }
    st.counters["start_cpu_ms"] = 1e3 * median(startCpu);
    st.counters["table_cpu_ms"] = 1e3 * median(tableCpu);
    st.counters["start_evaluations"] = start.total_evaluations;
    st.counters["start_iterations"] = start.total_iterations;
    st.counters["start_solves"] = start.total_solves;
    st.counters["table_evaluations"] = table.evaluations;
    st.counters["table_iterations"] = table.iterations;
    st.counters["table_solves"] = table.solves;
    st.counters["end_evaluations"] = end.total_evaluations;
}

void BM_SeatedStaticSolvesBuiltin(benchmark::State& st) {
    seatedStaticSolves(st, loadModelFile(std::string(TROCHLEA_DATA_DIR) + "/models/default.yaml"));
}
BENCHMARK(BM_SeatedStaticSolvesBuiltin)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(3);

void BM_SeatedStaticSolvesDm(benchmark::State& st) {
    const std::string path = std::string(TROCHLEA_SHARED_DIR) + "/geometry/grand-challenge-dm/DM.osim";
    ModelDescription d;
    try {
        d = loadAnyModel(path);
    } catch (const std::exception& e) {
        st.SkipWithError((std::string("DM knee not loaded: ") + e.what()).c_str());
        return;
    }
    seatedStaticSolves(st, d);
}
BENCHMARK(BM_SeatedStaticSolvesDm)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(3);

}  // namespace

BENCHMARK_MAIN();
