// findSphereContacts: Embree point query with a double-precision closest-point callback, then union-find regions.
#include "contact/SphereMeshQuery.h"

#include "contact/ClosestPointTriangle.h"
#include "contact/EmbreeDevice.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace trochlea {

using SimTK::Vec3;

namespace {

struct QueryContext {
    const MeshScene* scene;
    Vec3 centre;
    double radiusSqr;
    Vec3 capAxis;
    double capCos;
    SphereQueryWorkspace* ws;
};

// Tests one triangle against the ball and records it as a hit when it is closer than the radius.
void testTriangle(const QueryContext& ctx, int t) {
    const MeshScene::Triangle& T = ctx.scene->triangle(t);
    if (T.n == Vec3(0)) return;  // degenerate
    // Cheap exact rejection: |c - p|^2 is convex with Hessian 2I, so over the triangle it is at least the smallest
    // vertex value minus sum_{i<j} w_i w_j |v_i - v_j|^2 >= min - maxEdge^2 / 3.
    const double da = (ctx.centre - T.a).normSqr(), db = (ctx.centre - T.b).normSqr();
    const double dc = (ctx.centre - T.c).normSqr();
    if (std::min({da, db, dc}) - T.maxEdgeSqr * (1.0 / 3.0) >= ctx.radiusSqr) return;
    Vec3 w;
    const Vec3 p = closestPointOnTriangle(ctx.centre, T.a, T.b, T.c, w);
    const Vec3 cp = p - ctx.centre;
    const double d2 = cp.normSqr();
    if (d2 >= ctx.radiusSqr) return;
    if (ctx.capCos > -1 && SimTK::dot(cp, ctx.capAxis) < ctx.capCos * std::sqrt(d2)) return;
    ctx.ws->hits.push_back({t, d2, p, w});
}

// Embree callback while refilling the candidate cache: keeps every triangle within the padded radius.
struct CandidateContext {
    const MeshScene* scene;
    Vec3 centre;
    double radiusSqr;
    std::vector<int>* out;
};

bool collectCandidate(RTCPointQueryFunctionArguments* args) {
    auto* ctx = static_cast<CandidateContext*>(args->userPtr);
    const int t = static_cast<int>(args->primID);
    const MeshScene::Triangle& T = ctx->scene->triangle(t);
    const double da = (ctx->centre - T.a).normSqr(), db = (ctx->centre - T.b).normSqr();
    const double dc = (ctx->centre - T.c).normSqr();
    if (std::min({da, db, dc}) - T.maxEdgeSqr * (1.0 / 3.0) >= ctx->radiusSqr) return false;
    Vec3 w;
    const Vec3 p = closestPointOnTriangle(ctx->centre, T.a, T.b, T.c, w);
    if ((p - ctx->centre).normSqr() < ctx->radiusSqr) ctx->out->push_back(t);
    return false;  // the query radius stays: we want every triangle within it
}

const double kCapFadeAngle = 3 * SimTK::Pi / 180;  // rad, the cap rim's fade band (CapRimFade)

int findRoot(std::vector<int>& parent, int i) {
    while (parent[i] != i) {
        parent[i] = parent[parent[i]];
        i = parent[i];
    }
    return i;
}

// The query proper (findSphereContacts without the repeat check); `regions` and ws.hits arrive empty.
void computeRegions(const MeshScene& scene, const Vec3& centre_M, double radius, const Vec3& cap_axis_M,
                    double cap_cos_half_angle, SphereQueryWorkspace& ws, std::vector<ContactRegion>& regions,
                    RegionSummary summary);

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool sameBits(const Vec3& a, const Vec3& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

CapRimFade::CapRimFade(double cap_cos_half_angle) : capCos_(cap_cos_half_angle) {
    const double capHalf = cap_cos_half_angle > -1 ? std::acos(std::min(1.0, cap_cos_half_angle)) : SimTK::Pi;
    band_ = cap_cos_half_angle > -1 ? std::cos(std::max(0.0, capHalf - kCapFadeAngle)) - cap_cos_half_angle : 0.0;
}

double CapRimFade::at(const Vec3& p_M, const Vec3& centre_M, const Vec3& cap_axis_M, double d) const {
    if (!(band_ > 0 && d > 0)) return 1.0;
    const double x = (SimTK::dot(p_M - centre_M, cap_axis_M) / d - capCos_) / band_;
    const double t = std::clamp(x, 0.0, 1.0);
    return t * t * (3 - 2 * t);
}

void findSphereContacts(const MeshScene& scene, const Vec3& centre_M, double radius, const Vec3& cap_axis_M,
                        double cap_cos_half_angle, SphereQueryWorkspace& ws, std::vector<ContactRegion>& regions,
                        RegionSummary summary) {
    if (ws.last_valid && ws.last_scene == &scene && sameBits(ws.last_centre, centre_M) &&
        sameBits(ws.last_radius, radius) && sameBits(ws.last_cap_axis, cap_axis_M) &&
        sameBits(ws.last_cap_cos, cap_cos_half_angle) && ws.last_summary == summary) {
        regions = ws.last_regions;
        ++ws.repeated_queries;
        return;
    }
    ws.last_valid = false;
    regions.clear();
    ws.hits.clear();
    computeRegions(scene, centre_M, radius, cap_axis_M, cap_cos_half_angle, ws, regions, summary);
    ws.last_valid = true;
    ws.last_scene = &scene;
    ws.last_centre = centre_M;
    ws.last_radius = radius;
    ws.last_cap_axis = cap_axis_M;
    ws.last_cap_cos = cap_cos_half_angle;
    ws.last_summary = summary;
    ws.last_regions = regions;
}

namespace {

void computeRegions(const MeshScene& scene, const Vec3& centre_M, double radius, const Vec3& cap_axis_M,
                    double cap_cos_half_angle, SphereQueryWorkspace& ws, std::vector<ContactRegion>& regions,
                    RegionSummary summary) {
    if (!(radius > 0)) return;
    QueryContext ctx{&scene, centre_M, radius * radius, cap_axis_M, cap_cos_half_angle, &ws};

    // Refill the candidate cache unless the new ball lies inside the cached one.
    const bool cacheHolds = ws.candidate_scene == &scene && ws.candidate_radius >= 0 &&
                            (centre_M - ws.candidate_centre).norm() + radius <= ws.candidate_radius;
    if (!cacheHolds) {
        const double padded = radius + ws.candidate_margin;
        ws.candidates.clear();
        CandidateContext cctx{&scene, centre_M, padded * padded, &ws.candidates};
        // Embree traverses in float: pad the query radius so that no triangle within the radius in double is
        // missed; the callback applies the exact test.
        RTCPointQuery query;
        query.x = static_cast<float>(centre_M[0]);
        query.y = static_cast<float>(centre_M[1]);
        query.z = static_cast<float>(centre_M[2]);
        query.time = 0.f;
        const double coordScale =
            std::max({std::abs(centre_M[0]), std::abs(centre_M[1]), std::abs(centre_M[2]), padded});
        query.radius = static_cast<float>(padded * (1 + 1e-5) + 1e-6 * coordScale);
        RTCPointQueryContext qctx;
        rtcInitPointQueryContext(&qctx);
        rtcPointQuery(scene.embreeScene(), &query, &qctx, collectCandidate, &cctx);
        // Candidates in triangle order, so the hits come out in triangle order without a sort per query: the
        // grouping and every tie-break are then independent of Embree's traversal.
        std::sort(ws.candidates.begin(), ws.candidates.end());
        ws.candidate_scene = &scene;
        ws.candidate_centre = centre_M;
        ws.candidate_radius = padded;
        ++ws.bvh_queries;
    } else {
        ++ws.cached_queries;
    }
    for (const int t : ws.candidates) testTriangle(ctx, t);
    if (ws.hits.empty()) return;

    // Union-find over hits: two hits connect when their triangles share a welded vertex.
    const int nh = static_cast<int>(ws.hits.size());
    if (ws.scene != &scene || static_cast<int>(ws.vertexStamp.size()) < scene.weldedVertexCount()) {
        ws.vertexStamp.assign(scene.weldedVertexCount(), 0u);
        ws.vertexOwner.assign(scene.weldedVertexCount(), -1);
        ws.stamp = 0;
        ws.scene = &scene;
    }
    if (++ws.stamp == 0) {  // wrapped: reset the stamps
        std::fill(ws.vertexStamp.begin(), ws.vertexStamp.end(), 0u);
        ws.stamp = 1;
    }
    ws.parent.resize(nh);
    for (int i = 0; i < nh; ++i) ws.parent[i] = i;
    for (int i = 0; i < nh; ++i) {
        for (int v : scene.weldedTriangle(ws.hits[i].triangle)) {
            if (ws.vertexStamp[v] != ws.stamp) {
                ws.vertexStamp[v] = ws.stamp;
                ws.vertexOwner[v] = i;
            } else {
                const int ri = findRoot(ws.parent, i), rj = findRoot(ws.parent, ws.vertexOwner[v]);
                if (ri != rj) ws.parent[std::max(ri, rj)] = std::min(ri, rj);
            }
        }
    }
    // One region per root; the deepest hit of each (ties: lower triangle index, the earlier hit).
    ws.regionOfRoot.assign(nh, -1);
    ws.regionOfHit.resize(nh);
    for (int i = 0; i < nh; ++i) {
        const int r = findRoot(ws.parent, i);
        int& slot = ws.regionOfRoot[r];
        if (slot < 0) {
            slot = static_cast<int>(regions.size());
            regions.emplace_back();
            regions.back().deepest_triangle = i;  // holds the hit index until filled in below
        }
        ws.regionOfHit[i] = slot;
        ContactRegion& reg = regions[slot];
        ++reg.triangle_count;
        if (ws.hits[i].distSqr < ws.hits[reg.deepest_triangle].distSqr) reg.deepest_triangle = i;
    }
    for (ContactRegion& reg : regions) {
        const SphereQueryWorkspace::Hit& h = ws.hits[reg.deepest_triangle];
        const MeshScene::Triangle& T = scene.triangle(h.triangle);
        const Vec3 toCentre = centre_M - h.point_M;
        const double d = std::sqrt(h.distSqr);
        const bool behind = SimTK::dot(toCentre, T.n) < 0;  // the centre has passed through the surface
        if (d > 1e-12 * radius) {
            reg.normal_M = (behind ? -1.0 : 1.0) * toCentre / d;
        } else {
            reg.normal_M = T.n;
        }
        reg.point_M = h.point_M;
        reg.depth = behind ? radius + d : radius - d;
        if (summary == RegionSummary::DeepestPoint) {
            const SurfaceCurvature k = scene.curvatureAt(h.triangle, h.bary, reg.normal_M);
            reg.kappa1 = k.kappa1;
            reg.kappa2 = k.kappa2;
            reg.dir1_M = k.dir1_M;
        }
        reg.deepest_triangle = h.triangle;
    }
    if (summary == RegionSummary::OverlapWeighted) {
        // Weighted sums per region, in hit (triangle) order: deterministic.
        const int nr = static_cast<int>(regions.size());
        ws.weightSum.assign(nr, 0.0);
        ws.normalSum.assign(nr, Vec3(0));
        ws.shapeSum.assign(nr, SimTK::SymMat33(0));
        // Cap rim: overlaps fade to zero over the outer kCapFadeAngle of the cap, so that a triangle crossing the
        // rim enters and leaves without a jump.
        const CapRimFade capFade(cap_cos_half_angle);
        ws.deepestOverlap.assign(nr, 0.0);
        for (int i = 0; i < nh; ++i) {
            const SphereQueryWorkspace::Hit& h = ws.hits[i];
            const MeshScene::Triangle& T = scene.triangle(h.triangle);
            const double d = std::sqrt(h.distSqr);
            const double fade = capFade.at(h.point_M, centre_M, cap_axis_M, d);
            // Facing: 1 when the closest point is inside the face, falling to 0 as a face beyond a crest turns
            // its back on the centre (its closest point then lies on the crest edge); continuous in the pose.
            const double facing =
                d > 1e-12 * radius ? std::max(0.0, SimTK::dot(centre_M - h.point_M, T.n) / d) : 1.0;
            const double overlap = (radius - d) * fade;
            const double w = T.area * overlap * overlap * facing;
            const int slot = ws.regionOfHit[i];
            if (overlap > ws.deepestOverlap[slot]) {
                ws.deepestOverlap[slot] = overlap;
                regions[slot].deepest_triangle = h.triangle;
            }
            ws.weightSum[slot] += w;
            ws.normalSum[slot] += w * T.n;
            ws.shapeSum[slot] += w * scene.shapeOperatorAt(h.triangle, h.bary);
        }
        for (int k = 0; k < nr; ++k) {
            ContactRegion& reg = regions[k];
            reg.depth = ws.deepestOverlap[k];
            const double len = ws.normalSum[k].norm();
            if (len > 0 && ws.weightSum[k] > 0) {
                reg.normal_M = ws.normalSum[k] / len;
                reg.point_M = centre_M - (radius - reg.depth) * reg.normal_M;
            }
            const SurfaceCurvature c = MeshScene::principalCurvatures(
                ws.weightSum[k] > 0 ? ws.shapeSum[k] / ws.weightSum[k] : SimTK::SymMat33(0), reg.normal_M);
            reg.kappa1 = c.kappa1;
            reg.kappa2 = c.kappa2;
            reg.dir1_M = c.dir1_M;
        }
    }
    // Regions were created in order of their first (lowest-index) triangle; sort by deepest triangle as promised.
    std::sort(regions.begin(), regions.end(), [](const ContactRegion& x, const ContactRegion& y) {
        return x.deepest_triangle < y.deepest_triangle;
    });
}

}  // namespace

}  // namespace trochlea
