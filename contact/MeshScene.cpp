// MeshScene: vertex welding, triangle adjacency, quadric-fit vertex curvature, and the Embree BVH of one mesh.
#include "contact/MeshScene.h"

#include "contact/EmbreeDevice.h"
#include "engine/Error.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <utility>

namespace trochlea {

using SimTK::Vec3;

namespace {

// A unit vector perpendicular to unit n (stable for any n).
Vec3 perpendicular(const Vec3& n) {
    const Vec3 other =
        std::abs(n[0]) < 0.6 ? Vec3(1, 0, 0) : (std::abs(n[1]) < 0.6 ? Vec3(0, 1, 0) : Vec3(0, 0, 1));
    const Vec3 t = other - SimTK::dot(other, n) * n;
    return t / t.norm();
}

// Fits h = a x^2 + b x y + c y^2 (+ d x + e y) to the neighbours of p in the frame (t1, t2, n). Returns false if
// the fit is not determined. With withSlope false, d = e = 0.
bool fitQuadric(const Vec3& p, const Vec3& t1, const Vec3& t2, const Vec3& n, const std::vector<Vec3>& pts,
                bool withSlope, double coef[5]) {
    const int nParams = withSlope ? 5 : 3;
    if (static_cast<int>(pts.size()) < nParams) return false;
    double L2 = 0;
    for (const Vec3& q : pts) L2 += (q - p).normSqr();
    const double L = std::sqrt(L2 / pts.size());  // scale the fit to unit size for conditioning
    if (!(L > 0)) return false;
    Eigen::Matrix<double, 5, 5> AtA = Eigen::Matrix<double, 5, 5>::Zero();
    Eigen::Matrix<double, 5, 1> Atb = Eigen::Matrix<double, 5, 1>::Zero();
    for (const Vec3& q : pts) {
        const Vec3 d = (q - p) / L;
        const double x = SimTK::dot(d, t1), y = SimTK::dot(d, t2), h = SimTK::dot(d, n);
        Eigen::Matrix<double, 5, 1> row;
        row << x * x, x * y, y * y, x, y;
        AtA.noalias() += row * row.transpose();
        Atb.noalias() += row * h;
    }
    Eigen::VectorXd sol;
    const Eigen::MatrixXd M = AtA.topLeftCorner(nParams, nParams);
    Eigen::LDLT<Eigen::MatrixXd> ldlt(M);
    if (ldlt.info() != Eigen::Success || ldlt.rcond() < 1e-12) return false;
    sol = ldlt.solve(Atb.head(nParams));
    for (int i = 0; i < 5; ++i) coef[i] = i < nParams ? sol[i] : 0.0;
    coef[0] /= L; coef[1] /= L; coef[2] /= L;  // h/L = a' (x/L)^2 ...  =>  a = a'/L; slopes are scale free
    return true;
}

}  // namespace

MeshScene::MeshScene(TriangleMesh mesh, const MeshSceneOptions& options) : mesh_(std::move(mesh)) {
    const std::string what = "mesh '" + mesh_.source + "'";
    if (mesh_.triangles.empty() || mesh_.vertices.empty()) throw InputError(what + ": no triangles");
    const int nv = static_cast<int>(mesh_.vertices.size());
    tri_.resize(mesh_.triangles.size());
    lo_ = hi_ = mesh_.vertices[0];
    for (const Vec3& v : mesh_.vertices) {
        for (int k = 0; k < 3; ++k) {
            if (!std::isfinite(v[k])) throw InputError(what + ": non-finite vertex coordinate");
            lo_[k] = std::min(lo_[k], v[k]);
            hi_[k] = std::max(hi_[k], v[k]);
        }
    }
    for (std::size_t t = 0; t < tri_.size(); ++t) {
        const auto& idx = mesh_.triangles[t];
        for (int k = 0; k < 3; ++k) {
            if (idx[k] < 0 || idx[k] >= nv) {
                throw InputError(what + ": triangle " + std::to_string(t) + " has vertex index " +
                                 std::to_string(idx[k]) + " out of range [0, " + std::to_string(nv) + ")");
            }
        }
        Triangle& T = tri_[t];
        T.a = mesh_.vertices[idx[0]];
        T.b = mesh_.vertices[idx[1]];
        T.c = mesh_.vertices[idx[2]];
        const Vec3 cr = SimTK::cross(T.b - T.a, T.c - T.a);
        const double len = cr.norm();
        const double scale = std::max({(T.b - T.a).normSqr(), (T.c - T.a).normSqr(), (T.c - T.b).normSqr()});
        T.n = (len > 1e-14 * scale && len > 0) ? cr / len : Vec3(0);
        T.maxEdgeSqr = scale;
        T.area = 0.5 * len;
    }
    weldAndConnect();
    findBoundary();
    if (options.fit_curvature) fitCurvatures(options);
    buildEmbree();
}

MeshScene::~MeshScene() {
    if (scene_) rtcReleaseScene(scene_);
}

void MeshScene::weldAndConnect() {
    const int nv = static_cast<int>(mesh_.vertices.size());
    const int nt = triangleCount();
    // Weld bit-identical positions: sort indices by position, groups of equal positions get one id, ids numbered
    // in order of the groups' first original vertex (deterministic).
    std::vector<int> order(nv);
    std::iota(order.begin(), order.end(), 0);
    const auto& V = mesh_.vertices;
    auto less = [&](int i, int j) {
        if (V[i][0] != V[j][0]) return V[i][0] < V[j][0];
        if (V[i][1] != V[j][1]) return V[i][1] < V[j][1];
        if (V[i][2] != V[j][2]) return V[i][2] < V[j][2];
        return i < j;
    };
    std::sort(order.begin(), order.end(), less);
    std::vector<int> canonical(nv);
    for (int k = 0; k < nv;) {
        int e = k + 1;
        while (e < nv && V[order[e]] == V[order[k]]) ++e;
        for (int m = k; m < e; ++m) canonical[order[m]] = order[k];  // smallest original index of the group
        k = e;
    }
    std::vector<int> weldedId(nv, -1);
    int nw = 0;
    for (int i = 0; i < nv; ++i) {
        if (canonical[i] == i) weldedId[i] = nw++;
    }
    weldedPos_.resize(nw);
    for (int i = 0; i < nv; ++i) {
        weldedId[i] = weldedId[canonical[i]];
        weldedPos_[weldedId[i]] = V[i];
    }
    weldedTri_.resize(nt);
    for (int t = 0; t < nt; ++t) {
        for (int k = 0; k < 3; ++k) weldedTri_[t][k] = weldedId[mesh_.triangles[t][k]];
    }
    // Welded vertex -> incident triangles.
    vtStart_.assign(nw + 1, 0);
    for (const auto& w : weldedTri_) {
        for (int k = 0; k < 3; ++k) ++vtStart_[w[k] + 1];
    }
    for (int v = 0; v < nw; ++v) vtStart_[v + 1] += vtStart_[v];
    vtTri_.resize(vtStart_[nw]);
    std::vector<int> fill(vtStart_.begin(), vtStart_.end() - 1);
    for (int t = 0; t < nt; ++t) {
        for (int k = 0; k < 3; ++k) {
            const int v = weldedTri_[t][k];
            if (k > 0 && weldedTri_[t][k - 1] == v) continue;
            if (k == 2 && weldedTri_[t][0] == v) continue;
            vtTri_[fill[v]++] = t;
        }
    }
    // Trim slots left unused by collapsed triangles (repeated vertex in one triangle).
    {
        std::vector<int> start(nw + 1, 0), tris;
        tris.reserve(vtTri_.size());
        for (int v = 0; v < nw; ++v) {
            start[v] = static_cast<int>(tris.size());
            for (int s = vtStart_[v]; s < fill[v]; ++s) tris.push_back(vtTri_[s]);
        }
        start[nw] = static_cast<int>(tris.size());
        vtStart_.swap(start);
        vtTri_.swap(tris);
    }
    // Triangle -> triangles sharing a vertex.
    triNbrStart_.assign(nt + 1, 0);
    triNbr_.clear();
    std::vector<int> scratch;
    for (int t = 0; t < nt; ++t) {
        triNbrStart_[t] = static_cast<int>(triNbr_.size());
        scratch.clear();
        for (int k = 0; k < 3; ++k) {
            const int v = weldedTri_[t][k];
            for (int s = vtStart_[v]; s < vtStart_[v + 1]; ++s) {
                if (vtTri_[s] != t) scratch.push_back(vtTri_[s]);
            }
        }
        std::sort(scratch.begin(), scratch.end());
        scratch.erase(std::unique(scratch.begin(), scratch.end()), scratch.end());
        triNbr_.insert(triNbr_.end(), scratch.begin(), scratch.end());
    }
    triNbrStart_[nt] = static_cast<int>(triNbr_.size());
}

void MeshScene::findBoundary() {
    // Undirected welded edges of the triangles with three distinct welded vertices, sorted: an edge that occurs
    // once is a free edge, and its two ends are boundary vertices.
    const int nt = triangleCount();
    std::vector<std::pair<int, int>> edges;
    edges.reserve(3 * static_cast<std::size_t>(nt));
    for (int t = 0; t < nt; ++t) {
        const auto& w = weldedTri_[t];
        if (w[0] == w[1] || w[1] == w[2] || w[2] == w[0]) continue;
        for (int k = 0; k < 3; ++k) {
            const int a = w[k], b = w[(k + 1) % 3];
            edges.emplace_back(std::min(a, b), std::max(a, b));
        }
    }
    std::sort(edges.begin(), edges.end());
    boundaryVertex_.assign(weldedPos_.size(), 0);
    for (std::size_t i = 0; i < edges.size();) {
        std::size_t j = i + 1;
        while (j < edges.size() && edges[j] == edges[i]) ++j;
        if (j - i == 1) {
            boundaryVertex_[edges[i].first] = 1;
            boundaryVertex_[edges[i].second] = 1;
        }
        i = j;
    }
    boundaryVertexCount_ = static_cast<int>(std::count(boundaryVertex_.begin(), boundaryVertex_.end(), 1));
    boundaryMask_.assign(nt, 0);
    for (int t = 0; t < nt; ++t) {
        unsigned m = 0;
        for (int k = 0; k < 3; ++k) m |= boundaryVertex_[weldedTri_[t][k]] ? (1u << k) : 0u;
        boundaryMask_[t] = static_cast<unsigned char>(m);
    }
}

double MeshScene::partialEdgeWeight(int t, const Vec3& p, unsigned mask) const {
    // Barycentric coordinates of p's projection onto the plane of (a, b, c) (Ericson, Real-Time Collision
    // Detection, 3.4): lambda_b, lambda_c from the normal equations of p - a = lambda_b (b - a) + lambda_c (c - a).
    const Triangle& T = tri_[t];
    const Vec3 e0 = T.b - T.a, e1 = T.c - T.a, q = p - T.a;
    const double d00 = SimTK::dot(e0, e0), d01 = SimTK::dot(e0, e1), d11 = SimTK::dot(e1, e1);
    const double d20 = SimTK::dot(q, e0), d21 = SimTK::dot(q, e1);
    const double det = d00 * d11 - d01 * d01;
    if (!(det > 0)) return 0.0;  // degenerate: never hit by a ray (zero normal), weight it as boundary
    const double lb = (d11 * d20 - d01 * d21) / det, lc = (d00 * d21 - d01 * d20) / det;
    const double lambda[3] = {1.0 - lb - lc, lb, lc};
    double w = 0;
    for (int k = 0; k < 3; ++k) {
        if (!(mask & (1u << k))) w += lambda[k];
    }
    return std::clamp(w, 0.0, 1.0);
}

std::vector<int> MeshScene::neighbours(int t) const {
    return std::vector<int>(neighboursBegin(t), neighboursEnd(t));
}

void MeshScene::fitCurvatures(const MeshSceneOptions& options) {
    const int nw = static_cast<int>(weldedPos_.size());
    vertexNormal_.assign(nw, Vec3(0));
    vertexShape_.assign(nw, SimTK::SymMat33(0));
    // Angle-weighted vertex normals from the faces.
    for (int t = 0; t < triangleCount(); ++t) {
        const Triangle& T = tri_[t];
        if (T.n == Vec3(0)) continue;
        const Vec3 P[3] = {T.a, T.b, T.c};
        for (int k = 0; k < 3; ++k) {
            const Vec3 e1 = P[(k + 1) % 3] - P[k], e2 = P[(k + 2) % 3] - P[k];
            const double angle = std::atan2(SimTK::cross(e1, e2).norm(), SimTK::dot(e1, e2));
            vertexNormal_[weldedTri_[t][k]] += angle * T.n;
        }
    }
    std::vector<int> stamp(nw, -1), ring, next;
    std::vector<Vec3> pts;
    const int maxRings = std::max(options.curvature_rings, 4);
    for (int v = 0; v < nw; ++v) {
        const double len = vertexNormal_[v].norm();
        if (!(len > 0)) continue;
        Vec3 n = vertexNormal_[v] / len;
        // Collect rings of neighbours by breadth-first search over triangles.
        pts.clear();
        ring.assign(1, v);
        stamp[v] = v;
        for (int r = 1; r <= maxRings; ++r) {
            next.clear();
            for (int u : ring) {
                for (int s = vtStart_[u]; s < vtStart_[u + 1]; ++s) {
                    for (int w : weldedTri_[vtTri_[s]]) {
                        if (stamp[w] == v) continue;
                        stamp[w] = v;
                        next.push_back(w);
                        pts.push_back(weldedPos_[w]);
                    }
                }
            }
            ring.swap(next);
            if (r >= options.curvature_rings && static_cast<int>(pts.size()) >= options.min_fit_vertices) break;
            if (ring.empty()) break;
        }
        const Vec3& p = weldedPos_[v];
        double coef[5];
        Vec3 t1 = perpendicular(n), t2 = SimTK::cross(n, t1);
        bool ok = fitQuadric(p, t1, t2, n, pts, true, coef);
        if (ok) {
            // Tilt the frame onto the fitted tangent plane (surface normal of h = d x + e y is (-d, -e, 1)),
            // refit.
            const Vec3 nFit = n - coef[3] * t1 - coef[4] * t2;
            n = nFit / nFit.norm();
            t1 = perpendicular(n);
            t2 = SimTK::cross(n, t1);
            ok = fitQuadric(p, t1, t2, n, pts, true, coef);
        }
        if (!ok) ok = fitQuadric(p, t1, t2, n, pts, false, coef);
        vertexNormal_[v] = n;
        if (!ok) continue;
        // h = a x^2 + b x y + c y^2: Hessian [2a b; b 2c]; convex (surface falls away from n) is + curvature.
        const double s11 = -2 * coef[0], s12 = -coef[1], s22 = -2 * coef[2];
        auto S = [&](int i, int j) {
            return s11 * t1[i] * t1[j] + s12 * (t1[i] * t2[j] + t2[i] * t1[j]) + s22 * t2[i] * t2[j];
        };
        vertexShape_[v] = SimTK::SymMat33(S(0, 0), S(1, 0), S(1, 1), S(2, 0), S(2, 1), S(2, 2));
    }
}

namespace {
[[noreturn]] __attribute__((noinline, cold)) void throwNoCurvature(const std::string& source) {
    throw std::logic_error("mesh '" + source + "': curvature asked of a scene built without it");
}
}  // namespace

SimTK::SymMat33 MeshScene::shapeOperatorAt(int t, const Vec3& w) const {
    if (vertexShape_.empty()) [[unlikely]] throwNoCurvature(mesh_.source);  // out of the hot path's code
    const auto& idx = weldedTri_[t];
    return w[0] * vertexShape_[idx[0]] + w[1] * vertexShape_[idx[1]] + w[2] * vertexShape_[idx[2]];
}

SurfaceCurvature MeshScene::curvatureAt(int t, const Vec3& w, const Vec3& normal_M) const {
    return principalCurvatures(shapeOperatorAt(t, w), normal_M);
}

SurfaceCurvature MeshScene::principalCurvatures(const SimTK::SymMat33& S, const Vec3& normal_M) {
    const Vec3 t1 = perpendicular(normal_M), t2 = SimTK::cross(normal_M, t1);
    const Vec3 St1 = S * t1, St2 = S * t2;
    const double m00 = SimTK::dot(t1, St1), m01 = SimTK::dot(t1, St2), m11 = SimTK::dot(t2, St2);
    const double mean = 0.5 * (m00 + m11);
    const double half = 0.5 * (m00 - m11);
    const double rad = std::sqrt(half * half + m01 * m01);
    SurfaceCurvature c;
    c.kappa1 = mean + rad;
    c.kappa2 = mean - rad;
    const double phi = 0.5 * std::atan2(2 * m01, m00 - m11);
    c.dir1_M = std::cos(phi) * t1 + std::sin(phi) * t2;
    return c;
}

void MeshScene::buildEmbree() {
    RTCDevice device = embreeDevice();
    scene_ = rtcNewScene(device);
    throwIfEmbreeError("MeshScene: rtcNewScene");
    rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
    RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    throwIfEmbreeError("MeshScene: rtcNewGeometry");
    const std::size_t nv = mesh_.vertices.size(), nt = mesh_.triangles.size();
    auto* vb = static_cast<float*>(
        rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), nv));
    auto* ib = static_cast<unsigned*>(
        rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), nt));
    if (!vb || !ib) {
        rtcReleaseGeometry(geom);
        throwIfEmbreeError("MeshScene: rtcSetNewGeometryBuffer");
        throw EmbreeError("MeshScene: rtcSetNewGeometryBuffer returned null");
    }
    for (std::size_t i = 0; i < nv; ++i) {
        for (int k = 0; k < 3; ++k) vb[3 * i + k] = static_cast<float>(mesh_.vertices[i][k]);
    }
    for (std::size_t t = 0; t < nt; ++t) {
        for (int k = 0; k < 3; ++k) ib[3 * t + k] = static_cast<unsigned>(mesh_.triangles[t][k]);
    }
    rtcSetGeometryBuildQuality(geom, RTC_BUILD_QUALITY_HIGH);
    rtcCommitGeometry(geom);
    rtcAttachGeometry(scene_, geom);
    rtcReleaseGeometry(geom);
    rtcCommitScene(scene_);
    throwIfEmbreeError("MeshScene: building the BVH");
}

}  // namespace trochlea
