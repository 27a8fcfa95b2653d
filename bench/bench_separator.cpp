// Cartilage separator benchmarks on the built-in knee (data/models/default_separator.yaml: every femoral vertex a
// separator point): one PF contact evaluation and one patellar residual at 45 deg, and the quasi-static sweep 0-90
// deg in 1 deg steps, each beside the same with the sphere-to-mesh Hertz contact (default.yaml).
#include "engine/ModelFile.h"
#include "engine/Units.h"
#include "knee/KneeModel.h"
#include "knee/QuasiStaticSweep.h"

#include <benchmark/benchmark.h>

#include <memory>
#include <stdexcept>

using namespace trochlea;

namespace {

ModelDescription model(bool separator) {
    return loadModelFile(std::string(TROCHLEA_DATA_DIR) + (separator ? "/models/default_separator.yaml"
                                                                     : "/models/default.yaml"));
}

std::unique_ptr<KneeModel> kneeAt45(bool separator) {
    ModelDescription d = model(separator);
    d.sweep.flexion_to = units::deg(45);
    auto knee = std::make_unique<KneeModel>(d);
    QuasiStaticSweep sweep(d.sweep);
    if (!sweep.run(*knee).ok) throw std::runtime_error("sweep failed");
    return knee;
}

void BM_PfEvaluate45(benchmark::State& st) {
    auto knee = kneeAt45(st.range(0) != 0);
    knee->system().realize(knee->state(), SimTK::Stage::Velocity);
    for (auto _ : st) benchmark::DoNotOptimize(knee->evaluatePfContact(knee->state()).total_N);
    st.counters["points"] = knee->separator() ? double(knee->separator()->points().size()) : 0.0;
    st.counters["acting"] = double(knee->evaluatePfContact(knee->state()).regions.size());
}
BENCHMARK(BM_PfEvaluate45)->ArgName("separator")->Arg(0)->Arg(1);

void BM_PatellaResidual45(benchmark::State& st) {
    auto knee = kneeAt45(st.range(0) != 0);
    SimTK::Vec6 q = knee->patellaQ();
    int i = 0;
    for (auto _ : st) {
        q[3] += (++i & 1) ? 1e-9 : -1e-9;  // a new pose each time, as in the solver
        knee->setPatellaQ(q);
        benchmark::DoNotOptimize(knee->calcPatellaGeneralizedForce()[0]);
    }
}
BENCHMARK(BM_PatellaResidual45)->ArgName("separator")->Arg(0)->Arg(1);

void BM_Sweep0To90(benchmark::State& st) {
    ModelDescription d = model(st.range(0) != 0);
    d.sweep.flexion_from = 0;
    d.sweep.flexion_to = units::deg(90);
    d.sweep.flexion_step = units::deg(1);
    for (auto _ : st) {
        KneeModel knee(d);
        QuasiStaticSweep sweep(d.sweep);
        if (!sweep.run(knee).ok) st.SkipWithError("sweep failed");
    }
}
BENCHMARK(BM_Sweep0To90)->ArgName("separator")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
