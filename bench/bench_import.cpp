// OpenSim import of the Grand Challenge DM knee read where it lies (../shared): the XML document with its three
// contact meshes (importOsimModel), and the implant geometry built from it (meshes loaded, button sphere fitted,
// sulcus found). Skips when ../shared is absent. Run on one core: taskset -c 0 build/bench/bench_import
#include "bodies/ImplantGeometry.h"
#include "engine/OsimImport.h"

#include <benchmark/benchmark.h>

#include <fstream>
#include <string>

using namespace trochlea;

namespace {

std::string dmOsim() {
    const std::string path = std::string(TROCHLEA_SHARED_DIR) + "/geometry/grand-challenge-dm/DM.osim";
    return std::ifstream(path).good() ? path : std::string();
}

void BM_ImportDmOsim(benchmark::State& st) {
    const std::string path = dmOsim();
    if (path.empty()) {
        st.SkipWithError("shared DM folder (../shared/geometry/grand-challenge-dm) is absent");
        return;
    }
    for (auto _ : st) {
        ModelDescription m = importOsimModel(path);
        benchmark::DoNotOptimize(m.bundles.data());
    }
}
BENCHMARK(BM_ImportDmOsim)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void BM_ImportDmOsimWithImplantGeometry(benchmark::State& st) {
    const std::string path = dmOsim();
    if (path.empty()) {
        st.SkipWithError("shared DM folder (../shared/geometry/grand-challenge-dm) is absent");
        return;
    }
    std::size_t sulcusPoints = 0;
    for (auto _ : st) {
        const ModelDescription m = importOsimModel(path);
        const ImplantGeometry g = buildImplantGeometry(m);
        sulcusPoints = g.sulcus_F.size();
        benchmark::DoNotOptimize(g.femoral_M.vertices.data());
    }
    st.counters["sulcus_points"] = double(sulcusPoints);
}
BENCHMARK(BM_ImportDmOsimWithImplantGeometry)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
