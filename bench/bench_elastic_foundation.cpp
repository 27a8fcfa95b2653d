// Benchmarks of the mesh-to-mesh elastic foundation (tibiofemoral contact): the ray-cast query alone, query +
// pressures + compartments (warm cache in a solve, along a moving path with rebuilds, cold; also untapered, with
// free_edge_taper off), the Embree-ray reference method, and the Simbody force's calcForce, on the built-in
// femoral component vs insert and on the DM meshes (when ../shared is present). Casting = the insert.
#include "bodies/MeshIO.h"
#include "bodies/ParametricFemoralComponent.h"
#include "bodies/ParametricTibialInsert.h"
#include "contact/ElasticFoundationContact.h"
#include "contact/ElasticFoundationContactForce.h"
#include "contact/MeshMeshQuery.h"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace trochlea {
namespace {

using SimTK::Transform;
using SimTK::Vec3;

// A contact case: femoral component (target) fixed in F, insert (casting) at 16 poses X_FI jittered by +-5 um
// and +-0.01 deg around the nominal, so that successive evaluations differ as in a solve; and 400 poses of a slow
// closed path around the nominal (moving), as successive steps of an integration.
struct Case {
    std::shared_ptr<const MeshScene> femur, insert;
    std::vector<Transform> poses, path;
    std::string placement;
};

// 400 steps around a loop: +-0.3 mm anterior-posterior and medial-lateral, +-2 deg about the vertical (internal
// rotation) and +-1 deg about the ML axis (flexion), about the nominal position p; steps of ~10 um and ~0.03 deg.
std::vector<Transform> movingPath(const Vec3& p) {
    std::vector<Transform> out;
    for (int k = 0; k < 400; ++k) {
        const double a = 2 * SimTK::Pi * k / 400;
        const SimTK::Rotation R(SimTK::BodyRotationSequence, 0.0349 * std::sin(a), SimTK::YAxis,
                                0.01745 * std::sin(2 * a), SimTK::ZAxis);
        out.emplace_back(R, p + Vec3(3e-4 * std::sin(a), 0, 3e-4 * std::cos(a) - 3e-4));
    }
    return out;
}

std::vector<Transform> jittered(const Vec3& p) {
    std::vector<Transform> out;
    for (int k = 0; k < 16; ++k) {
        const double a = 0.3927 * k;
        out.emplace_back(SimTK::Rotation(1.7e-4 * std::sin(2 * a), SimTK::XAxis),
                         p + 5e-6 * Vec3(std::cos(a), 0.3 * std::sin(3 * a), std::sin(a)));
    }
    return out;
}

double totalLoad(const Case& c, const Transform& X_FI) {
    static MeshOverlapWorkspace ws;  // results do not depend on what the cache held before
    static EfContactResult r;
    evaluateElasticFoundation(*c.insert, *c.femur, X_FI, Transform(), ElasticFoundationOptions(), ws, r);
    return r.total.load_N;
}

// Built-in parts; the insert's lowest points 0.5 mm above the femur's lowest vertex (as in the force test).
const Case& builtinCase() {
    static const Case c = [] {
        Case c;
        FemoralComponentParams fp;
        const TriangleMesh femur = makeFemoralComponent(fp);
        Vec3 low(0, SimTK::Infinity, 0);
        for (const Vec3& v : femur.vertices) {
            if (v[1] < low[1]) low = v;
        }
        c.femur = std::make_shared<const MeshScene>(femur);
        c.insert = std::make_shared<const MeshScene>(makeTibialInsert(TibialInsertParams()));
        c.poses = jittered(Vec3(low[0], low[1] + 5e-4, 0));
        c.path = movingPath(Vec3(low[0], low[1] + 5e-4, 0));
        c.placement = "insert origin 0.5 mm above the femur's lowest vertex";
        return c;
    }();
    return c;
}

// DM: tibial_insert_contact.stl (casting) and femoral_component_contact.stl as given (metres, implant frames), the insert moved along
// +y (no rotation) from below until the linear-law load is 1 kN (steps, then bisection).
const Case* dmCase() {
    static const std::unique_ptr<Case> c = []() -> std::unique_ptr<Case> {
        const std::string dir = std::string(TROCHLEA_SHARED_DIR) + "/geometry/grand-challenge-dm/";
        auto c = std::make_unique<Case>();
        try {
            c->femur = std::make_shared<const MeshScene>(loadMesh(dir + "femoral_component_contact.stl", 1.0));
            c->insert = std::make_shared<const MeshScene>(loadMesh(dir + "tibial_insert_contact.stl", 1.0));
        } catch (const std::exception& e) {
            std::fprintf(stderr, "DM meshes not loaded: %s\n", e.what());
            return nullptr;
        }
        // Walk up from clear of the femur in 0.1 mm steps (rays see depths up to max_proximity only, so start
        // where they see nothing), then bisect the last step for a total load of 1 kN (linear law, DM values).
        double lo = -0.08, hi = lo;
        while (hi < 0.04 && totalLoad(*c, Transform(Vec3(0, hi, 0))) <= 1000) {
            lo = hi;
            hi += 1e-4;
        }
        if (!(hi < 0.04)) return nullptr;
        for (int it = 0; it < 40; ++it) {
            const double mid = 0.5 * (lo + hi);
            (totalLoad(*c, Transform(Vec3(0, mid, 0))) > 1000 ? hi : lo) = mid;
        }
        c->poses = jittered(Vec3(0, hi, 0));
        c->path = movingPath(Vec3(0, hi, 0));
        char buf[160];
        std::snprintf(buf, sizeof buf, "insert translated by (0, %.4f, 0) mm: total load 1 kN", 1e3 * hi);
        c->placement = buf;
        return c;
    }();
    return c.get();
}

void report(benchmark::State& state, const Case& c, const EfContactResult* r, int rays) {
    state.counters["casting_tris"] = c.insert->triangleCount();
    state.counters["target_tris"] = c.femur->triangleCount();
    state.counters["rays"] = rays;
    state.counters["rays_per_s"] = benchmark::Counter(rays, benchmark::Counter::kIsIterationInvariantRate);
    if (r) {
        state.counters["contacts"] = static_cast<double>(r->triangles.size());
        state.counters["medial_N"] = r->medial.load_N;
        state.counters["lateral_N"] = r->lateral.load_N;
    }
    state.SetLabel(c.placement);
}

void runQuery(benchmark::State& state, const Case& c) {
    MeshOverlapOptions o;
    MeshOverlapWorkspace ws;
    std::size_t k = 0;
    for (auto _ : state) {
        findMeshOverlaps(*c.insert, *c.femur, c.poses[k++ & 15], o, ws);
        benchmark::DoNotOptimize(ws.overlaps.data());
    }
    report(state, c, nullptr, ws.candidates);
    state.counters["contacts"] = static_cast<double>(ws.overlaps.size());
    state.counters["near_blocks"] = ws.cache.lastNearBlocks;
    state.counters["exact_tests"] = ws.cache.lastExactTests;
    state.counters["entries"] = [&] { double n = 0; for (auto& b : ws.cache.blocks) if (b.near) n += b.entries.size(); return n; }();
}

void runEvaluate(benchmark::State& state, const Case& c, bool linear, bool taper = true) {
    ElasticFoundationOptions o;
    o.linear = linear;
    o.free_edge_taper = taper;
    MeshOverlapWorkspace ws;
    EfContactResult r;
    std::size_t k = 0;
    for (auto _ : state) {
        evaluateElasticFoundation(*c.insert, *c.femur, c.poses[k++ & 15], Transform(), o, ws, r);
        benchmark::DoNotOptimize(r.total.load_N);
    }
    report(state, c, &r, r.rays);
}

// Evaluations along the moving path (cache rebuilds included, amortized), or cold (cache emptied before each).
// The moving benchmarks take the cache margin in um as their argument (far margin max(2 mm, 3 x margin)).
void runEvaluatePath(benchmark::State& state, const Case& c, bool cold) {
    ElasticFoundationOptions o;
    if (!cold) {
        o.cache_margin = 1e-6 * static_cast<double>(state.range(0));
        o.far_margin = std::max(2e-3, 3 * o.cache_margin);
    }
    MeshOverlapWorkspace ws;
    EfContactResult r;
    std::size_t k = 0;
    const auto& poses = cold ? c.poses : c.path;
    evaluateElasticFoundation(*c.insert, *c.femur, poses[0], Transform(), o, ws, r);
    const long long rebuilds0 = ws.cache.blockRebuilds, classes0 = ws.cache.classifications;
    const long long nodes0 = ws.cache.nodeTests, prisms0 = ws.cache.prismTests, gaps0 = ws.cache.gapTests;
    for (auto _ : state) {
        if (cold) ws.cache.forgetLists();
        evaluateElasticFoundation(*c.insert, *c.femur, poses[k++ % poses.size()], Transform(), o, ws, r);
        benchmark::DoNotOptimize(r.total.load_N);
    }
    report(state, c, &r, r.rays);
    state.counters["block_rebuilds_per_eval"] =
        static_cast<double>(ws.cache.blockRebuilds - rebuilds0) / static_cast<double>(state.iterations());
    state.counters["classifications_per_eval"] =
        static_cast<double>(ws.cache.classifications - classes0) / static_cast<double>(state.iterations());
    // The rebuilds' work (MeshRayCache diagnostics): BVH box tests, prism tests and gap bounds per evaluation.
    const double evals = static_cast<double>(state.iterations());
    state.counters["node_tests_per_eval"] = static_cast<double>(ws.cache.nodeTests - nodes0) / evals;
    state.counters["prism_tests_per_eval"] = static_cast<double>(ws.cache.prismTests - prisms0) / evals;
    state.counters["gap_bounds_per_eval"] = static_cast<double>(ws.cache.gapTests - gaps0) / evals;
}

void runCalcForce(benchmark::State& state, const Case& c) {
    SimTK::MultibodySystem system;
    SimTK::SimbodyMatterSubsystem matter(system);
    SimTK::GeneralForceSubsystem forces(system);
    SimTK::MobilizedBody::Free tibia(matter.Ground(),
                                     SimTK::Body::Rigid(SimTK::MassProperties(1, Vec3(0), SimTK::UnitInertia(1e-3))));
    auto* impl = new ElasticFoundationContactForce(matter, {SimTK::GroundIndex, Transform(), c.femur},
                                                   {tibia.getMobilizedBodyIndex(), Transform(), c.insert},
                                                   ElasticFoundationOptions(), EfCasting::Second);
    SimTK::Force::Custom custom(forces, impl);
    system.realizeTopology();
    std::vector<SimTK::State> states;
    states.reserve(c.poses.size());
    for (const Transform& X : c.poses) {  // each realized in place, never copied afterwards
        states.emplace_back(system.getDefaultState());
        tibia.setQToFitTransform(states.back(), X);
        system.realize(states.back(), SimTK::Stage::Position);
    }
    SimTK::Vector_<SimTK::SpatialVec> bodyForces(matter.getNumBodies());
    SimTK::Vector_<Vec3> particleForces(0);
    SimTK::Vector mobilityForces(matter.getNumMobilities());
    std::size_t k = 0;
    for (auto _ : state) {
        bodyForces.setToZero();
        impl->calcForce(states[k++ & 15], bodyForces, particleForces, mobilityForces);
        benchmark::DoNotOptimize(bodyForces[1][1][1]);
    }
    report(state, c, &impl->lastResult(), impl->lastResult().rays);
}

void BM_BuiltinQuery(benchmark::State& s) { runQuery(s, builtinCase()); }
void BM_BuiltinEvaluateLinear(benchmark::State& s) { runEvaluate(s, builtinCase(), true); }
void BM_BuiltinEvaluateNonlinear(benchmark::State& s) { runEvaluate(s, builtinCase(), false); }
void BM_BuiltinEvaluateLinearUntapered(benchmark::State& s) { runEvaluate(s, builtinCase(), true, false); }
void BM_BuiltinSimbodyCalcForce(benchmark::State& s) { runCalcForce(s, builtinCase()); }
void BM_BuiltinEvaluateMoving(benchmark::State& s) { runEvaluatePath(s, builtinCase(), false); }
void BM_BuiltinEvaluateCold(benchmark::State& s) { runEvaluatePath(s, builtinCase(), true); }
void BM_BuiltinEvaluateEmbreeReference(benchmark::State& s) {
    ElasticFoundationOptions o;
    o.overlap_method = MeshOverlapMethod::EmbreeRays;
    MeshOverlapWorkspace ws;
    EfContactResult r;
    std::size_t k = 0;
    for (auto _ : s) {
        evaluateElasticFoundation(*builtinCase().insert, *builtinCase().femur, builtinCase().poses[k++ & 15],
                                  Transform(), o, ws, r);
        benchmark::DoNotOptimize(r.total.load_N);
    }
    report(s, builtinCase(), &r, r.rays);
}
void BM_DmQuery(benchmark::State& s) {
    if (!dmCase()) { s.SkipWithError("DM meshes not found under TROCHLEA_SHARED_DIR"); return; }
    runQuery(s, *dmCase());
}
void BM_DmEvaluateLinear(benchmark::State& s) {
    if (!dmCase()) { s.SkipWithError("DM meshes not found under TROCHLEA_SHARED_DIR"); return; }
    runEvaluate(s, *dmCase(), true);
}
void BM_DmEvaluateLinearUntapered(benchmark::State& s) {
    if (!dmCase()) { s.SkipWithError("DM meshes not found under TROCHLEA_SHARED_DIR"); return; }
    runEvaluate(s, *dmCase(), true, false);
}
void BM_DmEvaluateMoving(benchmark::State& s) {
    if (!dmCase()) { s.SkipWithError("DM meshes not found under TROCHLEA_SHARED_DIR"); return; }
    runEvaluatePath(s, *dmCase(), false);
}
void BM_DmEvaluateCold(benchmark::State& s) {
    if (!dmCase()) { s.SkipWithError("DM meshes not found under TROCHLEA_SHARED_DIR"); return; }
    runEvaluatePath(s, *dmCase(), true);
}
void BM_DmEvaluateEmbreeReference(benchmark::State& s) {
    if (!dmCase()) { s.SkipWithError("DM meshes not found under TROCHLEA_SHARED_DIR"); return; }
    ElasticFoundationOptions o;
    o.overlap_method = MeshOverlapMethod::EmbreeRays;
    o.packet_width = 16;
    MeshOverlapWorkspace ws;
    EfContactResult r;
    std::size_t k = 0;
    for (auto _ : s) {
        evaluateElasticFoundation(*dmCase()->insert, *dmCase()->femur, dmCase()->poses[k++ & 15], Transform(), o,
                                  ws, r);
        benchmark::DoNotOptimize(r.total.load_N);
    }
    report(s, *dmCase(), &r, r.rays);
}
void BM_DmSimbodyCalcForce(benchmark::State& s) {
    if (!dmCase()) { s.SkipWithError("DM meshes not found under TROCHLEA_SHARED_DIR"); return; }
    runCalcForce(s, *dmCase());
}

BENCHMARK(BM_BuiltinQuery)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_BuiltinEvaluateLinear)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_BuiltinEvaluateNonlinear)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_BuiltinEvaluateLinearUntapered)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_BuiltinSimbodyCalcForce)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_BuiltinEvaluateMoving)->Arg(300)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_BuiltinEvaluateCold)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_BuiltinEvaluateEmbreeReference)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DmQuery)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DmEvaluateLinear)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DmEvaluateLinearUntapered)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DmEvaluateMoving)->Arg(300)->Arg(600)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DmEvaluateCold)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DmEvaluateEmbreeReference)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DmSimbodyCalcForce)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace trochlea

BENCHMARK_MAIN();
