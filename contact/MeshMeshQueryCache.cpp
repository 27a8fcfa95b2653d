// The CachedExact mesh-to-mesh ray cast: target BVH, exact ray-triangle test, per-block candidate lists with
// anchors and margins, far/near classification of the casting blocks (see MeshMeshQueryCache.h for the proof).
#include "contact/MeshMeshQueryCache.h"

#include "contact/MeshMeshQuery.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace trochlea {

using SimTK::Transform;
using SimTK::Vec3;

namespace {

constexpr int kLeafSize = 4;
// A block's rebuild starts each segment's BVH descent from the nodes of at most this many triangles (or leaves)
// whose grown boxes overlap the block's bounds, instead of from the root (the same nodes in the same order).
constexpr int kFrontierTriangles = 128;
// Absolute slack (m) added to every margin comparison: covers the rounding of positions (~1e-17 m), of the
// motion bound and of the gap bounds (float storage is rounded down separately) and the edge tolerance.
constexpr double kSlack = 1e-10;
// Depth (m) at which each segment is cut into a near and a far part (MeshMeshQueryCache.h): a trade of the near
// part's bounds against the far part's; it does not change the result.
constexpr double kSplitDepth = 5e-3;

bool boxesOverlap(const Vec3& alo, const Vec3& ahi, const Vec3& blo, const Vec3& bhi, double grow) {
    for (int k = 0; k < 3; ++k) {
        if (alo[k] > bhi[k] + grow || blo[k] - grow > ahi[k]) return false;
    }
    return true;
}

// Box c (0 or 1) of a pair stored axis by axis.
void boxOfPair(const TargetBvh::ChildBoxes& cb, int c, Vec3& lo, Vec3& hi) {
    for (int k = 0; k < 3; ++k) {
        lo[k] = cb.lo[k][c];
        hi[k] = cb.hi[k][c];
    }
}

// Which of two boxes (cb, axis by axis), grown by `grow`, overlap box [lo, hi]: bit 0 the first, bit 1 the second.
// boxesOverlap on each (the same comparisons, two boxes per SSE2 instruction).
int boxOverlapsPair(const Vec3& lo, const Vec3& hi, const TargetBvh::ChildBoxes& cb, double grow) {
#if defined(__SSE2__)
    const __m128d gr = _mm_set1_pd(grow);
    __m128d apart = _mm_setzero_pd();
    for (int k = 0; k < 3; ++k) {
        const __m128d blo = _mm_load_pd(cb.lo[k]), bhi = _mm_load_pd(cb.hi[k]);
        apart = _mm_or_pd(apart, _mm_cmpgt_pd(_mm_set1_pd(lo[k]), _mm_add_pd(bhi, gr)));
        apart = _mm_or_pd(apart, _mm_cmpgt_pd(_mm_sub_pd(blo, gr), _mm_set1_pd(hi[k])));
    }
    return ~_mm_movemask_pd(apart) & 3;
#else
    int mask = 0;
    for (int c = 0; c < 2; ++c) {
        Vec3 blo, bhi;
        boxOfPair(cb, c, blo, bhi);
        if (boxesOverlap(lo, hi, blo, bhi, grow)) mask |= 1 << c;
    }
    return mask;
#endif
}

// A segment o + s dir, s in [s0, s1], with the reciprocals of its direction's components (for slab tests).
struct Segment {
    Vec3 o, dir, inv;
    double s0, s1;
    bool finiteInv = true;  // every reciprocal finite (false only for a sub-normal direction component)
    bool allNonZero = true;  // no direction component is zero
    int nearHi[3] = {0, 0, 0};  // per axis: 1 if the slab is entered through the box's upper face (inv < 0)
    Segment(const Vec3& o_, const Vec3& dir_, double lo, double hi) : o(o_), dir(dir_), s0(lo), s1(hi) {
        for (int k = 0; k < 3; ++k) {
            inv[k] = dir[k] != 0 ? 1.0 / dir[k] : 0.0;
            if (!std::isfinite(inv[k])) finiteInv = false;
            if (dir[k] == 0) allNonZero = false;
            nearHi[k] = inv[k] < 0 ? 1 : 0;
        }
    }
};

// Whether the segment meets box [lo, hi] grown by `grow` (slab test). With finite reciprocals (no slab bound is
// NaN) the interval is clipped by all three slabs before the one comparison (clipping only shrinks it, so an early
// exit would give the same answer), with min and max instead of branches that the descents mispredict; otherwise
// as first written, with the swap and the early exit. When no component is zero either (nearly always), each
// slab's entry and exit are read from the faces the direction's signs select: (lo - grow - o) inv <= (hi + grow -
// o) inv exactly when inv > 0 (rounding is monotone), so these are the same two values min and max would pick.
bool segmentMeetsBox(const Segment& g, const Vec3& lo, const Vec3& hi, double grow) {
    double s0 = g.s0, s1 = g.s1;
    if (g.finiteInv && g.allNonZero) {
        const double* box[2] = {&lo[0], &hi[0]};
        for (int k = 0; k < 3; ++k) {
            const int n = g.nearHi[k];
            const double entry = n ? box[1][k] + grow : box[0][k] - grow;
            const double exit = n ? box[0][k] - grow : box[1][k] + grow;
            s0 = std::max(s0, (entry - g.o[k]) * g.inv[k]);
            s1 = std::min(s1, (exit - g.o[k]) * g.inv[k]);
        }
        return s0 <= s1;
    }
    for (int k = 0; k < 3; ++k) {
        const double a = lo[k] - grow, b = hi[k] + grow;
        if (g.dir[k] == 0) {
            if (g.o[k] < a || g.o[k] > b) return false;
            continue;
        }
        double t0 = (a - g.o[k]) * g.inv[k], t1 = (b - g.o[k]) * g.inv[k];
        if (g.finiteInv) {
            s0 = std::max(s0, std::min(t0, t1));
            s1 = std::min(s1, std::max(t0, t1));
        } else {
            if (t0 > t1) std::swap(t0, t1);
            s0 = std::max(s0, t0);
            s1 = std::min(s1, t1);
            if (s0 > s1) return false;
        }
    }
    return s0 <= s1;
}

// Which of two boxes (cb, axis by axis), grown by `grow`, the segment meets: bit 0 the first box, bit 1 the second.
// The same slab test as segmentMeetsBox, box by box (with finite nonzero reciprocals the same arithmetic and
// comparisons, two boxes per SSE2 instruction; otherwise segmentMeetsBox on each).
int segmentMeetsPair(const Segment& g, const TargetBvh::ChildBoxes& cb, double grow) {
#if defined(__SSE2__)
    if (g.finiteInv && g.allNonZero) {
        const __m128d gr = _mm_set1_pd(grow);
        __m128d s0 = _mm_set1_pd(g.s0), s1 = _mm_set1_pd(g.s1);
        for (int k = 0; k < 3; ++k) {
            const __m128d lo = _mm_load_pd(cb.lo[k]), hi = _mm_load_pd(cb.hi[k]);
            const __m128d entry = g.nearHi[k] ? _mm_add_pd(hi, gr) : _mm_sub_pd(lo, gr);
            const __m128d exit = g.nearHi[k] ? _mm_sub_pd(lo, gr) : _mm_add_pd(hi, gr);
            const __m128d o = _mm_set1_pd(g.o[k]), inv = _mm_set1_pd(g.inv[k]);
            s0 = _mm_max_pd(s0, _mm_mul_pd(_mm_sub_pd(entry, o), inv));
            s1 = _mm_min_pd(s1, _mm_mul_pd(_mm_sub_pd(exit, o), inv));
        }
        return _mm_movemask_pd(_mm_cmple_pd(s0, s1));
    }
#endif
    int mask = 0;
    for (int c = 0; c < 2; ++c) {
        Vec3 lo, hi;
        boxOfPair(cb, c, lo, hi);
        if (segmentMeetsBox(g, lo, hi, grow)) mask |= 1 << c;
    }
    return mask;
}

// AABB in frame A of box [lo, hi] given in frame B (exact for the box's corners up to rounding).
void movedBox(const Transform& X_AB, const Vec3& lo, const Vec3& hi, Vec3& outLo, Vec3& outHi) {
    const Vec3 mid = X_AB * (0.5 * (lo + hi));
    const Vec3 half = 0.5 * (hi - lo);
    const SimTK::Mat33& R = X_AB.R().asMat33();
    for (int i = 0; i < 3; ++i) {
        const double e = std::abs(R(i, 0)) * half[0] + std::abs(R(i, 1)) * half[1] + std::abs(R(i, 2)) * half[2];
        outLo[i] = mid[i] - e;
        outHi[i] = mid[i] + e;
    }
}

// An upper bound of the 2-norm of R1 - R0 (|(R1 - R0) v| <= this |v| for every v). R1 - R0 = (R - I) R0 with R
// = R1 R0^T a rotation by some angle t, whose R - I has singular values 2 sin(t/2) (twice) and 0: the 2-norm is
// 2 sin(t/2), exactly the Frobenius norm over sqrt(2). Computed from the Frobenius norm, with a relative margin
// far above its rounding (kSlack covers the absolute part).
double rotationChange(const SimTK::Rotation& R1, const SimTK::Rotation& R0) {
    const SimTK::Mat33& A = R1.asMat33();
    const SimTK::Mat33& B = R0.asMat33();
    double s = 0;
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            const double d = A(i, j) - B(i, j);
            s += d * d;
        }
    }
    return std::sqrt(0.5 * s) * (1 + 1e-9);
}

// Upper bound of how far any point within `radius` of centre_C has moved between poses X0 and X1 (m).
double motionBound(const Transform& X1, const Transform& X0, const Vec3& centre_C, double radius) {
    const Vec3 moved = X1 * centre_C - X0 * centre_C;
    return moved.norm() + rotationChange(X1.R(), X0.R()) * radius;
}

float roundedDown(double x) {
    float f = static_cast<float>(x);
    if (static_cast<double>(f) > x) f = std::nextafter(f, 0.0f);
    return f;
}

// A free anchor slot (no blocks use it), other than `exclude`, or a new one at the end; its pose set to X_A and its
// successor cleared (the caller sets its motion terms). The lowest free slot, found from firstFreeAnchor: every slot
// below it is in use, and it stays at or below the slot returned (which is free until its users are counted).
int claimAnchor(const Transform& X_A, MeshRayCache& cache, int exclude) {
    const int count = static_cast<int>(cache.anchors.size());
    int slot = -1, skippedFree = -1;
    for (int a = cache.firstFreeAnchor; a < count; ++a) {
        if (cache.anchors[a].users != 0) continue;
        if (a == exclude) {
            skippedFree = a;
            continue;
        }
        slot = a;
        break;
    }
    if (slot < 0) {
        slot = count;
        cache.anchors.emplace_back();
    }
    cache.firstFreeAnchor = skippedFree >= 0 ? skippedFree : slot;
    MeshRayCache::Anchor& an = cache.anchors[slot];
    an.X_TC = X_A;
    an.users = 0;
    an.successorCall = -1;
    an.successor = -1;
    return slot;
}

// One block fewer uses anchor a; a slot left unused becomes free.
void releaseAnchor(int a, MeshRayCache& cache) {
    if (--cache.anchors[a].users == 0) cache.firstFreeAnchor = std::min(cache.firstFreeAnchor, a);
}

// The anchor slot for the pose X_TC of the current call: the one made earlier in this call, else a free or new
// slot (at most one new anchor per call).
int anchorFor(const Transform& X_TC, MeshRayCache& cache) {
    if (cache.callAnchor >= 0) return cache.callAnchor;
    const int slot = claimAnchor(X_TC, cache, -1);
    MeshRayCache::Anchor& an = cache.anchors[slot];
    an.stamp = cache.calls;  // motion terms for this call: none
    an.dR = SimTK::Mat33(0);
    an.dp = Vec3(0);
    an.dRnorm = 0;
    an.allMoved = 0;
    an.movedAt = 0;
    an.stepSumAt = cache.stepSum;
    cache.callAnchor = slot;
    return slot;
}

// A free or new anchor slot at pose X_A (its motion terms computed when first needed).
int newAnchorAt(const Transform& X_A, MeshRayCache& cache) {
    const int slot = claimAnchor(X_A, cache, cache.callAnchor);
    cache.anchors[slot].stamp = -1;
    cache.anchors[slot].movedAt = SimTK::Infinity;
    return slot;
}

// The anchor for blocks leaving anchor `old` in this call: the call's predicted anchor if one was made, else the
// pose X_TC moved on by the motion from old's pose to X_TC, scaled so that the motion bound of block b (the first
// of them) from X_TC is half the margin; -1 if there is no motion to follow (the caller then anchors at X_TC). Any
// pose serves (the lists are built at the anchor's pose); the caller checks that the block's own bound from it
// leaves room.
int predictedAnchor(const Transform& X_TC, int old, int b, MeshRayCache& cache) {
    if (cache.anchors[old].successorCall == cache.calls) return cache.anchors[old].successor;
    if (cache.callPredicted >= 0) return cache.callPredicted;
    int result = -1;
    const Transform X_old = cache.anchors[old].X_TC;
    const SimTK::Rotation step = X_TC.R() * ~X_old.R();
    const SimTK::Vec4 aa = step.convertRotationToAngleAxis();
    const Vec3 dp = X_TC.p() - X_old.p();
    auto ahead = [&](double k) {
        const SimTK::Rotation turn = aa[0] != 0 && std::isfinite(aa[0])
                                         ? SimTK::Rotation(k * aa[0], SimTK::UnitVec3(aa[1], aa[2], aa[3]))
                                         : SimTK::Rotation();
        return Transform(turn * X_TC.R(), X_TC.p() + k * dp);
    };
    const double m1 = motionBound(ahead(1.0), X_TC, cache.centre_C[b], cache.radius[b]);
    if (m1 > 0 && std::isfinite(m1)) {
        const Transform X_A = ahead(0.5 * cache.margin / m1);
        if (motionBound(X_A, X_TC, cache.centre_C[b], cache.radius[b]) < 0.75 * cache.margin) {
            result = newAnchorAt(X_A, cache);
        }
    }
    cache.anchors[old].successorCall = cache.calls;
    cache.anchors[old].successor = result;
    cache.callPredicted = result;
    return result;
}

// Brings anchor a's motion terms up to date for the pose X_TC of the current call.
const MeshRayCache::Anchor& anchorMotion(const Transform& X_TC, int a, MeshRayCache& cache) {
    MeshRayCache::Anchor& an = cache.anchors[a];
    if (an.stamp == cache.calls) return an;
    an.stamp = cache.calls;
    ++cache.anchorUpdates;
    an.dR = X_TC.R().asMat33() - an.X_TC.R().asMat33();
    an.dp = X_TC.p() - an.X_TC.p();
    an.dRnorm = rotationChange(X_TC.R(), an.X_TC.R());
    an.allMoved = (an.dR * cache.allCentre_C + an.dp).norm() + an.dRnorm * cache.allRadius;
    an.movedAt = an.allMoved;
    an.stepSumAt = cache.stepSum;
    return an;
}

// Whether the segment o + s dir, s in [lo, hi], meets the prism of triangle T grown by r (|plane distance| <= r,
// every edge distance <= r): the parameter interval clipped by the five linear constraints. A cheap filter
// before segmentTriangleGap (the gap is <= r exactly when this holds, up to rounding).
bool segmentMeetsPrism(const RayTargetTriangle& T, const Vec3& o, const Vec3& dir, double lo, double hi, double r) {
    double alpha[4], beta[4];
    alpha[0] = SimTK::dot(T.n, o - T.a);
    beta[0] = SimTK::dot(T.n, dir);
    for (int i = 0; i < 3; ++i) {
        alpha[1 + i] = SimTK::dot(T.u[i], o) - T.w[i];
        beta[1 + i] = SimTK::dot(T.u[i], dir);
    }
    // -r <= alpha0 + beta0 s <= r, and alpha_i + beta_i s <= r.
    auto clip = [&](double a, double bta) {  // a + bta s <= r
        if (bta == 0) return a <= r;
        const double s = (r - a) / bta;
        if (bta > 0) hi = std::min(hi, s); else lo = std::max(lo, s);
        return lo <= hi;
    };
    return clip(alpha[0], beta[0]) && clip(-alpha[0], -beta[0]) && clip(alpha[1], beta[1]) &&
           clip(alpha[2], beta[2]) && clip(alpha[3], beta[3]);
}

// centre: each triangle's centre (a + b + c) / 3, computed once per build.
int buildNode(TargetBvh& bvh, const std::vector<Vec3>& centre, int first, int count) {
    const int index = static_cast<int>(bvh.nodes.size());
    bvh.nodes.emplace_back();
    Vec3 lo(SimTK::Infinity), hi(-SimTK::Infinity);
    for (int i = first; i < first + count; ++i) {
        const MeshScene::Triangle& T = bvh.scene->triangle(bvh.order[i]);
        for (const Vec3* v : {&T.a, &T.b, &T.c}) {
            for (int k = 0; k < 3; ++k) {
                lo[k] = std::min(lo[k], (*v)[k]);
                hi[k] = std::max(hi[k], (*v)[k]);
            }
        }
    }
    bvh.nodes[index].lo = lo;
    bvh.nodes[index].hi = hi;
    bvh.nodes[index].triangles = count;
    if (count <= kLeafSize) {
        bvh.nodes[index].first = first;
        bvh.nodes[index].count = count;
        return index;
    }
    const int half = count / 2;
    // Split at the median of the triangle centres along the longest axis of their bounds (a spatial median: the
    // Morton order's halves can be two separated clusters whose box covers the space between them).
    Vec3 clo(SimTK::Infinity), chi(-SimTK::Infinity);
    for (int i = first; i < first + count; ++i) {
        const Vec3& c = centre[bvh.order[i]];
        for (int k = 0; k < 3; ++k) {
            clo[k] = std::min(clo[k], c[k]);
            chi[k] = std::max(chi[k], c[k]);
        }
    }
    const Vec3 ext = chi - clo;
    const int axis = ext[0] >= ext[1] && ext[0] >= ext[2] ? 0 : (ext[1] >= ext[2] ? 1 : 2);
    std::nth_element(bvh.order.begin() + first, bvh.order.begin() + first + half, bvh.order.begin() + first + count,
                     [&](int x, int y) {
                         const double cx = centre[x][axis], cy = centre[y][axis];
                         return cx != cy ? cx < cy : x < y;
                     });
    buildNode(bvh, centre, first, half);
    const int right = buildNode(bvh, centre, first + half, count - half);
    bvh.nodes[index].right = right;
    return index;
}

// The per-block data of the casting mesh for one proximity range: bounds of the segments c - s n, s in [lo, hi]
// (both ends of every non-degenerate triangle's segment), in C.
void prepareBlocks(const MeshCullData& cd, double lo, double hi, MeshRayCache& cache) {
    const int n = static_cast<int>(cd.order.size());
    cache.blockSize = cd.blockSize;
    const int rb = (n + cd.blockSize - 1) / cd.blockSize;
    cache.rayBlocks = rb;
    cache.parts = lo < kSplitDepth && kSplitDepth < hi ? 2 : 1;
    cache.partLo[0] = lo;
    cache.partHi[0] = cache.parts == 2 ? kSplitDepth : hi;
    cache.partLo[1] = cache.partHi[0];
    cache.partHi[1] = hi;
    const int nb = cache.parts * rb;
    cache.hullLo_C.assign(nb, Vec3(SimTK::Infinity));
    cache.hullHi_C.assign(nb, Vec3(-SimTK::Infinity));
    cache.centre_C.assign(nb, Vec3(0));
    cache.radius.assign(nb, 0.0);
    Vec3 allLo(SimTK::Infinity), allHi(-SimTK::Infinity);
    for (int part = 0; part < cache.parts; ++part) {
        for (int i = 0; i < n; ++i) {
            const int b = part * rb + i / cd.blockSize, t = cd.order[i];
            if (cd.normal_M[t] == Vec3(0)) continue;
            for (double s : {cache.partLo[part], cache.partHi[part]}) {
                const Vec3 p = cd.centre_M[t] - s * cd.normal_M[t];
                for (int k = 0; k < 3; ++k) {
                    cache.hullLo_C[b][k] = std::min(cache.hullLo_C[b][k], p[k]);
                    cache.hullHi_C[b][k] = std::max(cache.hullHi_C[b][k], p[k]);
                    allLo[k] = std::min(allLo[k], p[k]);
                    allHi[k] = std::max(allHi[k], p[k]);
                }
            }
        }
    }
    for (int b = 0; b < nb; ++b) {
        if (!(cache.hullLo_C[b][0] <= cache.hullHi_C[b][0])) {  // only degenerate triangles: never casts
            cache.hullLo_C[b] = cache.hullHi_C[b] = Vec3(0);
        }
        cache.centre_C[b] = 0.5 * (cache.hullLo_C[b] + cache.hullHi_C[b]);
        cache.radius[b] = 0.5 * (cache.hullHi_C[b] - cache.hullLo_C[b]).norm() * (1 + 1e-12);
    }
    if (!(allLo[0] <= allHi[0])) allLo = allHi = Vec3(0);
    cache.allCentre_C = 0.5 * (allLo + allHi);
    cache.allRadius = 0.5 * (allHi - allLo).norm() * (1 + 1e-12);
    cache.blocks.resize(nb);
    for (MeshRayCache::Block& blk : cache.blocks) {
        blk.near = false;
        blk.anchor = -1;
        blk.witness = -1;
    }
    cache.anchors.clear();
    cache.firstFreeAnchor = 0;
    cache.classified = false;
    cache.haveLastPose = false;
}

// Motion bound of block b's segment points since its anchor (m).
double blockMotion(const Transform& X_TC, int b, MeshRayCache& cache) {
    const MeshRayCache::Anchor& an = anchorMotion(X_TC, cache.blocks[b].anchor, cache);
    return (an.dR * cache.centre_C[b] + an.dp).norm() + an.dRnorm * cache.radius[b];
}

// The frontier of box [lo, hi] grown by `grow`: in depth-first order (left child first, as the descents), the
// nodes whose grown boxes overlap it and that are leaves or hold at most kFrontierTriangles triangles. Returns the
// number of boxes tested.
long long collectFrontier(const TargetBvh& bvh, const Vec3& lo, const Vec3& hi, double grow, std::vector<int>& out) {
    out.clear();
    long long tested = 0;
    if (bvh.nodes.empty()) return tested;
    int stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const int i = stack[--top];
        const TargetBvh::Node& node = bvh.nodes[i];
        ++tested;
        if (!boxesOverlap(lo, hi, node.lo, node.hi, grow)) continue;
        if (node.count > 0 || node.triangles <= kFrontierTriangles) {
            out.push_back(i);
            continue;
        }
        stack[top++] = node.right;
        stack[top++] = i + 1;
    }
    return tested;
}

// Rebuilds block b's candidate lists for the call at pose X_TC, at a predicted anchor pose (see
// MeshMeshQueryCache.h) or at X_TC: per triangle every target triangle whose gap to the segment at the anchor
// pose is at most margin + kSlack, sorted by (gap, index).
void rebuildBlock(const MeshCullData& cd, const Transform& X_TC, int b, MeshRayCache& cache) {
    MeshRayCache::Block& blk = cache.blocks[b];
    const int old = blk.anchor;
    int a = old >= 0 ? predictedAnchor(X_TC, old, b, cache) : -1;
    if (a >= 0) {  // the block's own motion bound from the predicted pose to X_TC must leave room
        blk.anchor = a;
        if (!(blockMotion(X_TC, b, cache) < 0.75 * cache.margin)) a = -1;
    }
    if (a < 0) a = anchorFor(X_TC, cache);
    else ++cache.predictedRebuilds;
    blk.anchor = a;
    ++cache.anchors[a].users;
    if (old >= 0) releaseAnchor(old, cache);
    const Transform X_TC_anchor = cache.anchors[a].X_TC;  // the lists are built at the anchor's pose
    const int n = static_cast<int>(cd.order.size());
    const int part = b / cache.rayBlocks;
    const double sLo = cache.partLo[part], sHi = cache.partHi[part];
    const int begin = (b % cache.rayBlocks) * cache.blockSize, end = std::min(n, begin + cache.blockSize);
    // How far beyond the margin to look: a block that had no entries looks up to the far margin for the
    // nearest unlisted triangle, so that it stays valid for as long as it is clear (see validFor below).
    const bool wasEmpty = blk.near && blk.entries.empty();
    const TargetBvh& bvh = cache.bvh;
    const double reach = cache.margin + kSlack;  // listed: gap <= reach
    double search = wasEmpty ? cache.farMargin : cache.margin;
    blk.start.resize(end - begin + 1);
    blk.entries.clear();
    // The block's segments' bounds in T: a block with no target leaf near them has no candidates at all.
    Vec3 hullLo, hullHi;
    movedBox(X_TC_anchor, cache.hullLo_C[b], cache.hullHi_C[b], hullLo, hullHi);
    const bool anyNear = bvh.anyLeafOverlaps(hullLo, hullHi, search + 2 * kSlack);
    // Smallest gap bound of the triangles found within `search` but not listed (gap > reach), and the triangle.
    double nextGap = SimTK::Infinity;
    int nextTarget = -1;
    long long nodeTests = 0, prismTests = 0, gapTests = 0;
    const RigidMap map_TC(X_TC_anchor);
    // A block that searches beyond the margin starts from the gaps of its segments to the triangle that was
    // nearest unlisted at its last rebuild (usually still about as near): a gap of a triangle that is not listed,
    // so an upper bound of the smallest one, and the descents below need only look that far. Used only below the
    // search radius, where the descents would have found it too: the same nextGap and validFor.
    const int witness = blk.witness;
    if (anyNear && search > cache.margin && witness >= 0 && bvh.tri[witness].n != Vec3(0)) {
        const RayTargetTriangle& T = bvh.tri[witness];
        for (int i = begin; i < end; ++i) {
            if (cd.normalOrdered_M[i] == Vec3(0)) continue;
            const Vec3 o = map_TC.apply(cd.centreOrdered_M[i]), dir = -map_TC.rotate(cd.normalOrdered_M[i]);
            ++gapTests;
            const double gap = segmentTriangleGap(T, o, dir, sLo, sHi);
            if (gap > reach && gap < search && gap < nextGap) {
                nextGap = gap;
                nextTarget = witness;
            }
        }
        if (nextTarget >= 0) search = std::max(cache.margin, std::min(search, nextGap));
    }
    bool frontierReady = false;
    for (int i = begin; i < end; ++i) {
        blk.start[i - begin] = static_cast<int>(blk.entries.size());
        // The casting data in Morton order (the same values as centre_M/normal_M of cd.order[i], read in sequence).
        if (cd.normalOrdered_M[i] == Vec3(0) || !anyNear) continue;
        const Vec3 o = map_TC.apply(cd.centreOrdered_M[i]), dir = -map_TC.rotate(cd.normalOrdered_M[i]);
        const Segment seg(o, dir, sLo, sHi);
        const auto first = blk.entries.size();
        if (!frontierReady) {  // once per block, when a segment is first cast (one more kSlack for rounding)
            nodeTests += collectFrontier(bvh, hullLo, hullHi, search + 3 * kSlack, cache.frontier);
            cache.stack.resize(cache.frontier.size() + 64);
            // The frontier's boxes two by two (an odd last one paired with itself, its second bit ignored).
            const int nf = static_cast<int>(cache.frontier.size());
            cache.frontierBoxes.resize((nf + 1) / 2);
            for (int q = 0; q < static_cast<int>(cache.frontierBoxes.size()); ++q) {
                for (int c = 0; c < 2; ++c) {
                    const TargetBvh::Node& fn = bvh.nodes[cache.frontier[std::min(2 * q + c, nf - 1)]];
                    for (int k = 0; k < 3; ++k) {
                        cache.frontierBoxes[q].lo[k][c] = fn.lo[k];
                        cache.frontierBoxes[q].hi[k][c] = fn.hi[k];
                    }
                }
            }
            frontierReady = true;
        }
        // Descend the BVH along the segment: a node's box contains its children's, so a grown box the segment
        // misses (the same slab test, monotone in the bounds) prunes exactly the leaves a flat scan would skip.
        // The search radius shrinks to the nearest unlisted gap found so far (never below the margin): only
        // the block's smallest unlisted gap is needed.
        // Every node the descent from the root would reach lies under a frontier node (its ancestors' grown boxes
        // meet the segment, which lies in the block's bounds), and the frontier is in the descent's order.
        // The stack holds nodes whose grown boxes meet the segment: the frontier's, tested two by two and pushed
        // so that the first is taken first, then each inner node's children, tested together when it is taken (at
        // a search radius no smaller than the one at which the test would otherwise have been made: the same
        // nodes or more).
        int* stack = cache.stack.data();
        int top = 0;
        {
            const int nf = static_cast<int>(cache.frontier.size());
            for (int p = static_cast<int>(cache.frontierBoxes.size()) - 1; p >= 0; --p) {
                const int meets = segmentMeetsPair(seg, cache.frontierBoxes[p], search + 2 * kSlack);
                const bool second = 2 * p + 1 < nf;
                nodeTests += second ? 2 : 1;
                if (second && (meets & 2)) stack[top++] = cache.frontier[2 * p + 1];
                if (meets & 1) stack[top++] = cache.frontier[2 * p];
            }
        }
        while (top > 0) {
            const int ni = stack[--top];
            const TargetBvh::Node& node = bvh.nodes[ni];
            if (node.count == 0) {
                nodeTests += 2;
                const int meets = segmentMeetsPair(seg, bvh.childBoxes[ni], search + 2 * kSlack);
                if (meets & 2) stack[top++] = node.right;
                if (meets & 1) stack[top++] = ni + 1;
                continue;
            }
            for (int j = node.first; j < node.first + node.count; ++j) {
                const RayTargetTriangle& T = bvh.tri[j];
                if (T.n == Vec3(0)) continue;
                ++prismTests;
                if (!segmentMeetsPrism(T, o, dir, sLo, sHi, search + 2 * kSlack)) continue;
                ++gapTests;
                const double gap = segmentTriangleGap(T, o, dir, sLo, sHi);
                if (gap <= reach) {
                    blk.entries.push_back({j, roundedDown(std::max(0.0, gap - kSlack))});
                } else if (gap < nextGap) {
                    nextGap = gap;
                    nextTarget = j;
                    search = std::max(cache.margin, std::min(search, nextGap));
                }
            }
        }
        std::sort(blk.entries.begin() + first, blk.entries.end(),
                  [](const MeshRayCache::Entry& x, const MeshRayCache::Entry& y) {
                      return x.gap != y.gap ? x.gap < y.gap : x.target < y.target;
                  });
    }
    blk.start[end - begin] = static_cast<int>(blk.entries.size());
    blk.minGap = SimTK::Infinity;
    for (const MeshRayCache::Entry& e : blk.entries) blk.minGap = std::min(blk.minGap, e.gap);
    // Valid while the segments move by less than the smallest gap bound of an unlisted triangle: every
    // triangle not listed either was found with a gap above nextGap or lies farther than `search` (its box,
    // grown by search, misses the segment). Both exceed the margin. A block with no target leaf box within
    // `search` of its bounds: while they move by less than their distance to the nearest leaf box (capped at
    // the far margin).
    blk.validFor = std::max(cache.margin, std::min(search, nextGap - kSlack));
    blk.witness = nextTarget;
    if (!anyNear) {
        blk.validFor = std::max(search, bvh.boxClearance(hullLo, hullHi, cache.farMargin) - kSlack);
    }
    blk.near = true;
    ++cache.blockRebuilds;
    cache.nodeTests += nodeTests;
    cache.prismTests += prismTests;
    cache.gapTests += gapTests;
}

// Far/near classification of every block at X_TC: near blocks get lists (kept if they already had valid ones).
void classify(const MeshCullData& cd, const Transform& X_TC, MeshRayCache& cache) {
    const int nb = static_cast<int>(cache.blocks.size());
    for (int b = 0; b < nb; ++b) {
        MeshRayCache::Block& blk = cache.blocks[b];
        Vec3 lo, hi;
        movedBox(X_TC, cache.hullLo_C[b], cache.hullHi_C[b], lo, hi);
        const bool near = cache.bvh.anyLeafOverlaps(lo, hi, cache.farMargin + kSlack);
        if (!near) {
            blk.near = false;
            if (blk.anchor >= 0) releaseAnchor(blk.anchor, cache);
            blk.anchor = -1;
        } else if (!blk.near || !(blockMotion(X_TC, b, cache) < blk.validFor)) {
            rebuildBlock(cd, X_TC, b, cache);
        }
    }
    cache.classified = true;
    cache.X_TC_classified = X_TC;
    ++cache.classifications;
}

}  // namespace

RayTargetTriangle prepareRayTarget(const MeshScene::Triangle& t) {
    RayTargetTriangle r;
    r.a = t.a;
    r.n = t.n;
    if (t.n == Vec3(0)) return r;
    const Vec3 v[3] = {t.a, t.b, t.c};
    for (int i = 0; i < 3; ++i) {
        const Vec3 e = v[(i + 1) % 3] - v[i];
        const Vec3 u = SimTK::cross(e, t.n);
        const double len = u.norm();
        if (!(len > 0)) {  // cannot happen with a nonzero normal; keep the triangle unhittable if it does
            r.n = Vec3(0);
            return r;
        }
        r.u[i] = u / len;
        r.w[i] = SimTK::dot(r.u[i], v[i]);
    }
    return r;
}

double segmentTriangleGap(const RayTargetTriangle& T, const Vec3& o, const Vec3& dir, double lo, double hi) {
    // G(s) = max_j (alpha_j + beta_j s) over the plane distance (both signs) and the three edge distances: a
    // convex piecewise-linear function. Split its lines by slope: Inc(s), the largest rising line, and Dec(s), the
    // largest falling one, cross at s* = min over rising i of (max over falling d of s_id), s_id where lines i and
    // d cross (Inc <= Dec exactly when s <= s_id for some d, for every i). max(Inc, Dec) is smallest at s*, so over
    // [lo, hi] G is smallest at s* clamped into [lo, hi] (flat lines add a constant). At most 6 divisions and one
    // evaluation of G, where trying every crossing took 10 and up to 10.
    double alpha[5], beta[5];
    alpha[0] = SimTK::dot(T.n, o - T.a);
    beta[0] = SimTK::dot(T.n, dir);
    alpha[1] = -alpha[0];
    beta[1] = -beta[0];
    for (int i = 0; i < 3; ++i) {
        alpha[2 + i] = SimTK::dot(T.u[i], o) - T.w[i];
        beta[2 + i] = SimTK::dot(T.u[i], dir);
    }
    int rising[5], falling[5], nr = 0, nf = 0;
    for (int j = 0; j < 5; ++j) {
        if (beta[j] > 0) rising[nr++] = j;
        else if (beta[j] < 0) falling[nf++] = j;
    }
    double s = lo;  // no falling line: G never falls, smallest at lo
    if (nf > 0 && nr == 0) {
        s = hi;  // never rises: smallest at hi
    } else if (nf > 0) {
        double crossing = SimTK::Infinity;
        for (int a = 0; a < nr; ++a) {
            const int i = rising[a];
            double last = -SimTK::Infinity;  // where line i rises above every falling line
            for (int b = 0; b < nf; ++b) {
                const int d = falling[b];
                last = std::max(last, (alpha[d] - alpha[i]) / (beta[i] - beta[d]));
            }
            crossing = std::min(crossing, last);
        }
        s = std::clamp(crossing, lo, hi);
    }
    double g = alpha[0] + beta[0] * s;
    for (int j = 1; j < 5; ++j) g = std::max(g, alpha[j] + beta[j] * s);
    return std::max(0.0, g);
}

void TargetBvh::build(const MeshScene& target, const std::vector<int>& mortonOrder) {
    scene = &target;
    order = mortonOrder;
    nodes.clear();
    nodes.reserve(2 * (order.size() / kLeafSize + 1));
    std::vector<Vec3> centre(target.triangleCount());
    for (int t = 0; t < target.triangleCount(); ++t) {
        const MeshScene::Triangle& T = target.triangle(t);
        centre[t] = (T.a + T.b + T.c) / 3.0;
    }
    if (!order.empty()) buildNode(*this, centre, 0, static_cast<int>(order.size()));
    childBoxes.assign(nodes.size(), ChildBoxes{});
    for (std::size_t i = 0; i < nodes.size(); ++i) {
        if (nodes[i].count > 0) continue;
        const Node* child[2] = {&nodes[i + 1], &nodes[nodes[i].right]};
        for (int c = 0; c < 2; ++c) {
            for (int k = 0; k < 3; ++k) {
                childBoxes[i].lo[k][c] = child[c]->lo[k];
                childBoxes[i].hi[k][c] = child[c]->hi[k];
            }
        }
    }
    tri.resize(order.size());
    for (std::size_t j = 0; j < order.size(); ++j) tri[j] = prepareRayTarget(target.triangle(order[j]));
}

bool TargetBvh::anyLeafOverlaps(const Vec3& lo, const Vec3& hi, double grow) const {
    if (nodes.empty() || !boxesOverlap(lo, hi, nodes[0].lo, nodes[0].hi, grow)) return false;
    // The stack holds nodes whose grown boxes overlap; an inner node's two children are tested together.
    int stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const int i = stack[--top];
        const Node& node = nodes[i];
        if (node.count > 0) return true;
        const int overlaps = boxOverlapsPair(lo, hi, childBoxes[i], grow);
        if (overlaps & 2) stack[top++] = node.right;
        if (overlaps & 1) stack[top++] = i + 1;
    }
    return false;
}

void TargetBvh::leavesNear(const Vec3& lo, const Vec3& hi, double grow, std::vector<int>& leaves) const {
    leaves.clear();
    if (nodes.empty()) return;
    int stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const int i = stack[--top];
        const Node& node = nodes[i];
        if (!boxesOverlap(lo, hi, node.lo, node.hi, grow)) continue;
        if (node.count > 0) {
            leaves.push_back(i);
            continue;
        }
        stack[top++] = node.right;
        stack[top++] = i + 1;
    }
}

double TargetBvh::boxClearance(const Vec3& lo, const Vec3& hi, double cap) const {
    auto distance = [&](const Node& node) {
        double s = 0;
        for (int k = 0; k < 3; ++k) {
            const double g = std::max({0.0, node.lo[k] - hi[k], lo[k] - node.hi[k]});
            s += g * g;
        }
        return std::sqrt(s);
    };
    double best = cap;
    if (nodes.empty()) return best;
    int stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const int i = stack[--top];
        const Node& node = nodes[i];
        const double d = distance(node);
        if (d >= best) continue;
        if (node.count > 0) {
            best = d;
            continue;
        }
        stack[top++] = node.right;
        stack[top++] = i + 1;
    }
    return best;
}

void findMeshOverlapsCached(const MeshScene& casting, const MeshScene& target, const Transform& X_TC,
                            const MeshOverlapOptions& opt, MeshOverlapWorkspace& ws) {
    MeshRayCache& cache = ws.cache;
    const MeshCullData& cd = ws.casting;
    if (cache.target != &target) {
        cache.bvh.build(target, ws.target.order);
        cache.target = &target;
        cache.casting = nullptr;
    }
    if (cache.casting != &casting || cache.lo != opt.min_proximity || cache.hi != opt.max_proximity ||
        cache.margin != opt.cache_margin || cache.farMargin != opt.far_margin) {
        cache.casting = &casting;
        cache.lo = opt.min_proximity;
        cache.hi = opt.max_proximity;
        cache.margin = opt.cache_margin;
        cache.farMargin = opt.far_margin;
        prepareBlocks(cd, cache.lo, cache.hi, cache);
    }
    ++cache.calls;
    cache.callAnchor = -1;
    cache.callPredicted = -1;
    // The motion since the previous call, in whole kStepUnits rounded up (+1 for the rounding of the bound); a
    // step of a metre or more (or not finite) instead makes every anchor's bound unknown.
    if (cache.haveLastPose) {
        const double step = motionBound(X_TC, cache.X_TC_last, cache.allCentre_C, cache.allRadius);
        if (step < 1.0) {
            cache.stepSum += static_cast<long long>(std::ceil(step / MeshRayCache::kStepUnit)) + 1;
        } else {
            for (MeshRayCache::Anchor& an : cache.anchors) an.movedAt = SimTK::Infinity;
        }
    }
    cache.X_TC_last = X_TC;
    cache.haveLastPose = true;
    if (!cache.classified ||
        !(motionBound(X_TC, cache.X_TC_classified, cache.allCentre_C, cache.allRadius) < cache.farMargin)) {
        classify(cd, X_TC, cache);
    }
    const std::vector<RayTargetTriangle>& tri = cache.bvh.tri;
    const int n = static_cast<int>(cd.order.size());
    const RigidMap map_TC(X_TC);
    int tested = 0, nearBlocks = 0, tests = 0;
    // Brings block b's lists up to date for X_TC (rebuilt if its motion bound has reached validFor) and returns
    // how far its entries need testing (the motion bound plus kSlack), or -1 if none of them needs it.
    auto reachOf = [&](int b) -> double {
        MeshRayCache::Block& blk = cache.blocks[b];
        if (!blk.near) return -1;
        ++nearBlocks;
        // Cheapest first: an upper bound of the anchor's allMoved from its last computed value and the steps
        // since (no per-anchor work). If it already shows the block valid with nothing to test, so would allMoved.
        {
            const MeshRayCache::Anchor& an = cache.anchors[blk.anchor];
            if (an.stamp != cache.calls) {
                const double bound =
                    an.movedAt + static_cast<double>(cache.stepSum - an.stepSumAt) * MeshRayCache::kStepUnit;
                if (bound < blk.validFor && static_cast<double>(blk.minGap) > bound + kSlack) {
                    ++cache.boundSkips;
                    return -1;
                }
            }
        }
        // Cheap next: the bound over the whole casting mesh; per block only where it decides something.
        const double allMoved = anchorMotion(X_TC, blk.anchor, cache).allMoved;
        double moved = allMoved;
        if (allMoved < blk.validFor) {
            if (static_cast<double>(blk.minGap) > allMoved + kSlack) return -1;  // valid, nothing to test
            moved = blockMotion(X_TC, b, cache);
        } else {
            moved = blockMotion(X_TC, b, cache);
            if (!(moved < blk.validFor)) {
                rebuildBlock(cd, X_TC, b, cache);
                moved = blockMotion(X_TC, b, cache);  // < 3/4 margin from a predicted anchor, else 0
            }
            if (static_cast<double>(blk.minGap) > moved + kSlack) return -1;
        }
        return moved + kSlack;  // test every entry whose gap bound is within the motion
    };
    for (int r = 0; r < cache.rayBlocks; ++r) {
        // The parts of this casting block's segments that have entries to test, and how far.
        const MeshRayCache::Block* part[2];
        double reach[2];
        int active = 0;
        for (int p = 0; p < cache.parts; ++p) {
            const int b = p * cache.rayBlocks + r;
            const double rch = reachOf(b);
            if (rch < 0) continue;
            part[active] = &cache.blocks[b];
            reach[active] = rch;
            ++active;
        }
        if (active == 0) continue;
        const int begin = r * cache.blockSize, end = std::min(n, begin + cache.blockSize);
        for (int i = begin; i < end; ++i) {
            bool any = false;
            for (int q = 0; q < active; ++q) {
                const int e0 = part[q]->start[i - begin], e1 = part[q]->start[i - begin + 1];
                if (e0 != e1 && static_cast<double>(part[q]->entries[e0].gap) <= reach[q]) any = true;
            }
            if (!any) continue;
            const Vec3 o = map_TC.apply(cd.centreOrdered_M[i]), dir = -map_TC.rotate(cd.normalOrdered_M[i]);
            ++tested;
            // The nearest accepted hit over the whole depth range among both parts' candidates (a triangle in
            // both is tested twice, with the same answer).
            int bestJ = -1;  // position in the BVH order
            double bestD = SimTK::Infinity;
            for (int q = 0; q < active; ++q) {
                const int e0 = part[q]->start[i - begin], e1 = part[q]->start[i - begin + 1];
                for (int e = e0; e < e1; ++e) {
                    const MeshRayCache::Entry& en = part[q]->entries[e];
                    if (static_cast<double>(en.gap) > reach[q]) break;  // sorted by gap
                    ++tests;
                    double d;
                    if (!exactRayHit(tri[en.target], o, dir, cache.lo, cache.hi, d)) continue;
                    if (d < bestD || (d == bestD && cache.bvh.order[en.target] < cache.bvh.order[bestJ])) {
                        bestD = d;
                        bestJ = en.target;
                    }
                }
            }
            if (bestJ < 0) continue;
            const int t = cd.order[i];
            TriangleOverlap ov;
            ov.casting_triangle = t;
            ov.casting_position = i;
            ov.target_triangle = cache.bvh.order[bestJ];
            ov.depth = bestD;
            ov.hit_point_T = o + bestD * dir;
            ov.hit_normal_T = tri[bestJ].n;
            ws.overlaps.push_back(ov);
            ws.depth[t] = bestD;
        }
    }
    ws.candidates = tested;
    cache.lastNearBlocks = nearBlocks;
    cache.lastExactTests = tests;
}

}  // namespace trochlea
