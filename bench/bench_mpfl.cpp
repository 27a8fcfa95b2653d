// The MPFL isometry map (issue 7): 15 x 15 candidate points x 3 patellar attachments over 0-120 deg in 1 deg steps
// on the built-in knee's tracked patella (the tracking itself is timed once, outside the loop, and printed).
// Serial (one core) and with oneTBB.
#include "engine/ModelFile.h"
#include "studies/MpflIsometry.h"

#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>

using namespace trochlea;

namespace {
struct Fixture {
    ModelDescription model;
    PatellaTrack track;
    FixationPlane plane;
    std::vector<PatellarAttachment> attachments;
    Fixture() : model(loadModelFile(std::string(TROCHLEA_DATA_DIR) + "/models/default.yaml")) {
        const auto t0 = std::chrono::steady_clock::now();
        track = trackPatella(model, SweepActivity{}, TrackingKnee::MpflDeficient);
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::fprintf(stderr, "tracking 0-120 deg (121 angles, MPFL-deficient built-in knee): %.3f s\n", s);
        plane = fixationPlaneOf(model);
        attachments = medialEdgeThirds(model);
    }
};
Fixture& fixture() {
    static Fixture f;
    return f;
}

void BM_IsometryMap15x15x3(benchmark::State& state) {
    Fixture& f = fixture();
    IsometryGridSpec grid;  // 15 x 15, 2 mm, fixation at 30 deg
    const bool parallel = state.range(0) != 0;
    for (auto _ : state) {
        IsometryMap map = computeIsometryMap(f.track, f.plane, f.attachments, grid, parallel);
        benchmark::DoNotOptimize(map.cells.data());
    }
    state.SetLabel(parallel ? "oneTBB" : "serial");
}
BENCHMARK(BM_IsometryMap15x15x3)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);
}  // namespace

BENCHMARK_MAIN();
