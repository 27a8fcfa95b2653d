// The PF contact's two models (pf_contact model: sphere | mesh): one contact evaluation at a solved pose (30 and
// 90 deg) and the whole 0-90 deg quasi-static sweep (5-degree steps), on the built-in knee (mesh: the button at 192
// divisions, see tests/knee/PfMeshContactSweepTest.cpp) and on the DM knee (skipped without ../shared).
#include "engine/ModelLoader.h"
#include "engine/Units.h"
#include "knee/KneeModel.h"
#include "knee/QuasiStaticSweep.h"

#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>

using namespace trochlea;

namespace {

ModelDescription model(bool dm, bool mesh) {
    ModelDescription d = dm ? loadAnyModel(std::string(TROCHLEA_SHARED_DIR) + "/geometry/grand-challenge-dm/DM.osim")
                            : loadAnyModel(std::string(TROCHLEA_DATA_DIR) + "/models/default.yaml");
    if (mesh) {
        d.pf_contact.model = PfContactModel::Model::Mesh;
        if (d.patellar_button.builtin) d.patellar_button.builtin->divisions = 192;
    }
    d.sweep.flexion_from = 0;
    d.sweep.flexion_step = units::deg(5);
    return d;
}

bool dmAbsent(benchmark::State& st) {
    if (std::filesystem::exists(std::string(TROCHLEA_SHARED_DIR) + "/geometry/grand-challenge-dm/DM.osim"))
        return false;
    st.SkipWithError("DM knee absent");
    return true;
}

// args: dm (0/1), mesh (0/1), flexion deg
void BM_PfEvaluate(benchmark::State& st) {
    const bool dm = st.range(0), mesh = st.range(1);
    if (dm && dmAbsent(st)) return;
    ModelDescription d = model(dm, mesh);
    d.sweep.flexion_to = units::deg(double(st.range(2)));
    KneeModel knee(d);
    QuasiStaticSweep sweep(d.sweep);
    if (!sweep.run(knee).ok) {
        st.SkipWithError("sweep failed");
        return;
    }
    SimTK::Vec6 q = knee.patellaQ();
    int i = 0;
    double f = 0;
    for (auto _ : st) {
        q[3] += (++i & 1) ? 1e-9 : -1e-9;  // a new pose each time, as in the solver
        knee.setPatellaQ(q);
        knee.system().realize(knee.state(), SimTK::Stage::Velocity);
        f = knee.evaluatePfContact(knee.state()).total_N;
        benchmark::DoNotOptimize(f);
    }
    st.counters["pf_N"] = f;
}
BENCHMARK(BM_PfEvaluate)->Args({0, 0, 30})->Args({0, 1, 30})->Args({0, 0, 90})->Args({0, 1, 90})
    ->Args({1, 0, 30})->Args({1, 1, 30})->Args({1, 0, 90})->Args({1, 1, 90})->Unit(benchmark::kMicrosecond);

// args: dm, mesh
void BM_PfSweep0To90(benchmark::State& st) {
    const bool dm = st.range(0), mesh = st.range(1);
    if (dm && dmAbsent(st)) return;
    ModelDescription d = model(dm, mesh);
    d.sweep.flexion_to = units::deg(90);
    for (auto _ : st) {
        KneeModel knee(d);
        QuasiStaticSweep sweep(d.sweep);
        benchmark::DoNotOptimize(sweep.run(knee).ok);
    }
}
BENCHMARK(BM_PfSweep0To90)->Args({0, 0})->Args({0, 1})->Args({1, 0})->Args({1, 1})->Unit(benchmark::kMillisecond)
    ->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
