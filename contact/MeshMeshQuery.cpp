// findMeshOverlaps: block-bounds cull, Embree rays (single or packets) from casting triangle centres, depths and
// the facing check recomputed in double.
#include "contact/MeshMeshQuery.h"

#include "contact/EmbreeDevice.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace trochlea {

using SimTK::Vec3;

namespace {

constexpr int kCastingBlock = 16;
constexpr int kTargetBlock = 32;
constexpr int kMaxRetries = 4;  // hits skipped along one ray (back faces, out of range) before giving up

// Spreads the low 10 bits of v to every third bit.
std::uint32_t spreadBits(std::uint32_t v) {
    v &= 0x3ff;
    v = (v | (v << 16)) & 0x030000ff;
    v = (v | (v << 8)) & 0x0300f00f;
    v = (v | (v << 4)) & 0x030c30c3;
    v = (v | (v << 2)) & 0x09249249;
    return v;
}

struct Box {
    Vec3 lo, hi;
};

bool overlaps(const Box& a, const Box& b) {
    for (int k = 0; k < 3; ++k) {
        if (a.lo[k] > b.hi[k] || b.lo[k] > a.hi[k]) return false;
    }
    return true;
}

// Bounds in frame A of box (lo, hi) given in frame B, grown by `grow`.
Box moved(const SimTK::Transform& X_AB, const Vec3& lo, const Vec3& hi, double grow) {
    const Vec3 mid = X_AB * (0.5 * (lo + hi));
    const Vec3 half = 0.5 * (hi - lo);
    const SimTK::Mat33& R = X_AB.R().asMat33();
    Vec3 ext;
    for (int i = 0; i < 3; ++i) {
        ext[i] = std::abs(R(i, 0)) * half[0] + std::abs(R(i, 1)) * half[1] + std::abs(R(i, 2)) * half[2] + grow;
    }
    return {mid - ext, mid + ext};
}

// One ray's state between the Embree call and the double-precision check.
struct RayJob {
    int triangle;
    Vec3 origin_T, dir_T;  // double
};

// Accepts or rejects a hit on target triangle `prim`; on acceptance appends to ws.overlaps.
bool acceptHit(const MeshScene& target, const RayJob& job, unsigned prim, double lo, double hi,
               MeshOverlapWorkspace& ws) {
    const MeshScene::Triangle& Th = target.triangle(static_cast<int>(prim));
    const double denom = SimTK::dot(Th.n, job.dir_T);  // > 0 <=> dot(n_target, n_casting) < 0: facing
    if (!(denom > 0)) return false;
    const double d = SimTK::dot(Th.n, Th.a - job.origin_T) / denom;
    if (d < lo || d > hi) return false;
    TriangleOverlap o;
    o.casting_triangle = job.triangle;
    o.target_triangle = static_cast<int>(prim);
    o.depth = d;
    o.hit_point_T = job.origin_T + d * job.dir_T;
    o.hit_normal_T = Th.n;
    ws.overlaps.push_back(o);
    ws.depth[job.triangle] = d;
    return true;
}

void setRay1(RTCRayHit& rh, const RayJob& job, float tnear, float tfar) {
    rh.ray.org_x = static_cast<float>(job.origin_T[0]);
    rh.ray.org_y = static_cast<float>(job.origin_T[1]);
    rh.ray.org_z = static_cast<float>(job.origin_T[2]);
    rh.ray.dir_x = static_cast<float>(job.dir_T[0]);
    rh.ray.dir_y = static_cast<float>(job.dir_T[1]);
    rh.ray.dir_z = static_cast<float>(job.dir_T[2]);
    rh.ray.tnear = tnear;
    rh.ray.tfar = tfar;
    rh.ray.time = 0.f;
    rh.ray.mask = 0xffffffffu;
    rh.ray.id = 0;
    rh.ray.flags = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
}

// Continues a ray past rejected hits with rtcIntersect1 (rare: back faces, depths just outside the range).
void continueRay(const MeshScene& target, const RayJob& job, float tAfter, float tfar, double lo, double hi,
                 MeshOverlapWorkspace& ws) {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRayHit rh;
    float tnear = tAfter;
    for (int r = 0; r < kMaxRetries; ++r) {
        setRay1(rh, job, tnear, tfar);
        rtcIntersect1(target.embreeScene(), &ctx, &rh);
        if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return;
        if (acceptHit(target, job, rh.hit.primID, lo, hi, ws)) return;
        tnear = rh.ray.tfar * (1 + 1e-6f) + 1e-8f;
        if (!(tnear < tfar)) return;
    }
}

template <int W> struct Packet;
template <> struct Packet<4> {
    using Type = RTCRayHit4;
    static void intersect(const int* valid, RTCScene s, RTCIntersectContext* c, Type* r) {
        rtcIntersect4(valid, s, c, r);
    }
};
template <> struct Packet<8> {
    using Type = RTCRayHit8;
    static void intersect(const int* valid, RTCScene s, RTCIntersectContext* c, Type* r) {
        rtcIntersect8(valid, s, c, r);
    }
};
template <> struct Packet<16> {
    using Type = RTCRayHit16;
    static void intersect(const int* valid, RTCScene s, RTCIntersectContext* c, Type* r) {
        rtcIntersect16(valid, s, c, r);
    }
};

struct CastSetup {
    const MeshScene* target;
    SimTK::Transform X_TC;
    float tnear, tfar;
    double lo, hi;
};

RayJob makeJob(const CastSetup& cs, const MeshCullData& c, int t) {
    return {t, cs.X_TC * c.centre_M[t], -(cs.X_TC.R() * c.normal_M[t])};
}

void castSingle(const CastSetup& cs, MeshOverlapWorkspace& ws) {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRayHit rh;
    for (int t : ws.castList) {
        const RayJob job = makeJob(cs, ws.casting, t);
        setRay1(rh, job, cs.tnear, cs.tfar);
        rtcIntersect1(cs.target->embreeScene(), &ctx, &rh);
        if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) continue;
        if (acceptHit(*cs.target, job, rh.hit.primID, cs.lo, cs.hi, ws)) continue;
        const float next = rh.ray.tfar * (1 + 1e-6f) + 1e-8f;
        if (next < cs.tfar) continueRay(*cs.target, job, next, cs.tfar, cs.lo, cs.hi, ws);
    }
}

template <int W>
void castPackets(const CastSetup& cs, MeshOverlapWorkspace& ws) {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    alignas(64) typename Packet<W>::Type rh;
    alignas(64) int valid[W];
    RayJob jobs[W];
    const int n = static_cast<int>(ws.castList.size());
    for (int start = 0; start < n; start += W) {
        const int m = std::min(W, n - start);
        for (int i = 0; i < W; ++i) {
            valid[i] = i < m ? -1 : 0;
            if (i >= m) continue;
            jobs[i] = makeJob(cs, ws.casting, ws.castList[start + i]);
            rh.ray.org_x[i] = static_cast<float>(jobs[i].origin_T[0]);
            rh.ray.org_y[i] = static_cast<float>(jobs[i].origin_T[1]);
            rh.ray.org_z[i] = static_cast<float>(jobs[i].origin_T[2]);
            rh.ray.dir_x[i] = static_cast<float>(jobs[i].dir_T[0]);
            rh.ray.dir_y[i] = static_cast<float>(jobs[i].dir_T[1]);
            rh.ray.dir_z[i] = static_cast<float>(jobs[i].dir_T[2]);
            rh.ray.tnear[i] = cs.tnear;
            rh.ray.tfar[i] = cs.tfar;
            rh.ray.time[i] = 0.f;
            rh.ray.mask[i] = 0xffffffffu;
            rh.ray.id[i] = 0;
            rh.ray.flags[i] = 0;
            rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
        }
        Packet<W>::intersect(valid, cs.target->embreeScene(), &ctx, &rh);
        for (int i = 0; i < m; ++i) {
            if (rh.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID) continue;
            if (acceptHit(*cs.target, jobs[i], rh.hit.primID[i], cs.lo, cs.hi, ws)) continue;
            const float next = rh.ray.tfar[i] * (1 + 1e-6f) + 1e-8f;
            if (next < cs.tfar) continueRay(*cs.target, jobs[i], next, cs.tfar, cs.lo, cs.hi, ws);
        }
    }
}

}  // namespace

void prepareCullData(const MeshScene& scene, bool asTarget, MeshCullData& data) {
    const int n = scene.triangleCount();
    data.scene = &scene;
    data.centre_M.resize(n);
    data.normal_M.resize(n);
    data.area.resize(n);
    for (int t = 0; t < n; ++t) {
        const MeshScene::Triangle& T = scene.triangle(t);
        data.centre_M[t] = (T.a + T.b + T.c) / 3.0;
        data.normal_M[t] = T.n;
        data.area[t] = 0.5 * SimTK::cross(T.b - T.a, T.c - T.a).norm();
    }
    // Morton order of the centres over the mesh bounds, ties by index (deterministic).
    const Vec3 lo = scene.boundsMin_M(), span = scene.boundsMax_M() - lo;
    std::vector<std::pair<std::uint32_t, int>> keys(n);
    for (int t = 0; t < n; ++t) {
        std::uint32_t code = 0;
        for (int k = 0; k < 3; ++k) {
            const double u = span[k] > 0 ? (data.centre_M[t][k] - lo[k]) / span[k] : 0.0;
            const auto q = static_cast<std::uint32_t>(std::clamp(u, 0.0, 1.0) * 1023.0);
            code |= spreadBits(q) << k;
        }
        keys[t] = {code, t};
    }
    std::sort(keys.begin(), keys.end());
    data.order.resize(n);
    for (int t = 0; t < n; ++t) data.order[t] = keys[t].second;
    data.centreOrdered_M.resize(n);
    data.normalOrdered_M.resize(n);
    data.areaOrdered.resize(n);
    for (int i = 0; i < n; ++i) {
        data.centreOrdered_M[i] = data.centre_M[data.order[i]];
        data.normalOrdered_M[i] = data.normal_M[data.order[i]];
        data.areaOrdered[i] = data.area[data.order[i]];
    }
    data.blockSize = asTarget ? kTargetBlock : kCastingBlock;
    const int nb = (n + data.blockSize - 1) / data.blockSize;
    data.blockLo.assign(nb, Vec3(SimTK::Infinity));
    data.blockHi.assign(nb, Vec3(-SimTK::Infinity));
    for (int i = 0; i < n; ++i) {
        const int b = i / data.blockSize, t = data.order[i];
        const MeshScene::Triangle& T = scene.triangle(t);
        const Vec3 pts[3] = {T.a, T.b, T.c};
        for (int p = 0; p < (asTarget ? 3 : 1); ++p) {
            const Vec3& v = asTarget ? pts[p] : data.centre_M[t];
            for (int k = 0; k < 3; ++k) {
                data.blockLo[b][k] = std::min(data.blockLo[b][k], v[k]);
                data.blockHi[b][k] = std::max(data.blockHi[b][k], v[k]);
            }
        }
    }
}

void findMeshOverlaps(const MeshScene& casting, const MeshScene& target, const SimTK::Transform& X_TC,
                      const MeshOverlapOptions& opt, MeshOverlapWorkspace& ws) {
    if (!(opt.min_proximity >= 0 && opt.max_proximity > opt.min_proximity)) {
        throw std::invalid_argument("findMeshOverlaps: need 0 <= min_proximity < max_proximity");
    }
    const int W = opt.packet_width;
    if (W != 1 && W != 4 && W != 8 && W != 16) {
        throw std::invalid_argument("findMeshOverlaps: packet_width must be 1, 4, 8 or 16");
    }
    if (!(opt.cache_margin > 0 && opt.far_margin >= opt.cache_margin && std::isfinite(opt.far_margin))) {
        throw std::invalid_argument("findMeshOverlaps: need 0 < cache_margin <= far_margin");
    }
    if (ws.casting.scene != &casting) {
        prepareCullData(casting, false, ws.casting);
        ws.depth.assign(casting.triangleCount(), 0.0);
        ws.overlaps.clear();
    }
    if (ws.target.scene != &target) prepareCullData(target, true, ws.target);
    for (const TriangleOverlap& o : ws.overlaps) ws.depth[o.casting_triangle] = 0.0;  // sparse reset
    ws.overlaps.clear();
    if (opt.method == MeshOverlapMethod::CachedExact) {
        findMeshOverlapsCached(casting, target, X_TC, opt, ws);
        return;
    }
    ws.castList.clear();
    ws.targetBlocks.clear();

    // A ray reaches at most max_proximity from its origin; pad for Embree's float arithmetic.
    const double pad = 1e-7 + 1e-5 * opt.max_proximity;
    const double grow = opt.max_proximity + pad;
    // Level 1: target blocks near the casting centres' bounds, in T.
    const Box castAll_T = moved(X_TC, casting.boundsMin_M(), casting.boundsMax_M(), grow);
    const MeshCullData& tg = ws.target;
    for (int b = 0; b < static_cast<int>(tg.blockLo.size()); ++b) {
        if (overlaps(castAll_T, {tg.blockLo[b], tg.blockHi[b]})) ws.targetBlocks.push_back(b);
    }
    if (ws.targetBlocks.empty()) {
        ws.candidates = 0;
        return;
    }
    // Level 2: casting blocks (centres' bounds moved into T, grown by the ray length) against those target blocks.
    const Box targetAll_T{target.boundsMin_M(), target.boundsMax_M()};
    const MeshCullData& cg = ws.casting;
    const int n = casting.triangleCount();
    for (int b = 0; b < static_cast<int>(cg.blockLo.size()); ++b) {
        const Box box = moved(X_TC, cg.blockLo[b], cg.blockHi[b], grow);
        if (!overlaps(box, targetAll_T)) continue;
        bool hit = false;
        for (int tb : ws.targetBlocks) {
            if (overlaps(box, {tg.blockLo[tb], tg.blockHi[tb]})) { hit = true; break; }
        }
        if (!hit) continue;
        const int end = std::min(n, (b + 1) * cg.blockSize);
        for (int i = b * cg.blockSize; i < end; ++i) {
            const int t = cg.order[i];
            if (cg.normal_M[t] != Vec3(0)) ws.castList.push_back(t);
        }
    }
    ws.candidates = static_cast<int>(ws.castList.size());

    CastSetup cs{&target, X_TC, static_cast<float>(std::max(0.0, opt.min_proximity - pad)),
                 static_cast<float>(opt.max_proximity + pad), opt.min_proximity, opt.max_proximity};
    switch (W) {
        case 4: castPackets<4>(cs, ws); break;
        case 8: castPackets<8>(cs, ws); break;
        case 16: castPackets<16>(cs, ws); break;
        default: castSingle(cs, ws); break;
    }
    throwIfEmbreeError("findMeshOverlaps: ray casting");
}

}  // namespace trochlea
