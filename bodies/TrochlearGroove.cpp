// findTrochlearSulcus: plane sections of the mesh through a medial-lateral axis, outer envelope r(z), most
// prominent valley per section.
#include "bodies/TrochlearGroove.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace trochlea {

using SimTK::Vec3;

namespace {

constexpr double kNoData = -std::numeric_limits<double>::infinity();

// Outer envelope of the section of the mesh by the half-plane {C + rho d + z e_z, rho > 0}: env[k] is the
// largest rho of the section at z = z0 + k dz (kNoData where the section has no point at that z).
// Only the triangles listed in `candidates` are looked at (sectionCandidates: every triangle the half-plane can cut).
void sectionEnvelope(const TriangleMesh& mesh, const std::vector<int>& candidates, const Vec3& C, const Vec3& d,
                     double z0, double dz, std::vector<double>& env) {
    std::fill(env.begin(), env.end(), kNoData);
    const Vec3 m(-d[1], d[0], 0);  // plane normal: e_z x d
    const int nz = static_cast<int>(env.size());
    for (const int t : candidates) {
        const auto& tri = mesh.triangles[t];
        const Vec3* P[3] = {&mesh.vertices[tri[0]], &mesh.vertices[tri[1]], &mesh.vertices[tri[2]]};
        double s[3];
        for (int k = 0; k < 3; ++k) s[k] = SimTK::dot(*P[k] - C, m);
        // The points where the edges cross the plane (a vertex exactly on it counts for both of its edges).
        Vec3 X[3];
        int nx = 0;
        for (int k = 0; k < 3 && nx < 2; ++k) {
            const int j = (k + 1) % 3;
            if ((s[k] < 0) == (s[j] < 0)) continue;
            const double t = s[k] / (s[k] - s[j]);
            X[nx++] = *P[k] + t * (*P[j] - *P[k]);
        }
        if (nx < 2) continue;
        double za = X[0][2], zb = X[1][2];
        double ra = SimTK::dot(X[0] - C, d), rb = SimTK::dot(X[1] - C, d);
        if (ra <= 0 && rb <= 0) continue;
        if (za > zb) std::swap(za, zb), std::swap(ra, rb);
        const int k0 = std::max(0, static_cast<int>(std::ceil((za - z0) / dz)));
        const int k1 = std::min(nz - 1, static_cast<int>(std::floor((zb - z0) / dz)));
        for (int k = k0; k <= k1; ++k) {
            const double z = z0 + k * dz;
            const double r = zb > za ? ra + (rb - ra) * (z - za) / (zb - za) : std::max(ra, rb);
            if (r > 0) env[k] = std::max(env[k], r);
        }
    }
}

// Per section i (the half-plane at polar angle phi_i = pi/2 - i step about the axis through C along Z), the
// triangles it may cut, in index order: those whose vertices' polar angles about the axis span phi_i, widened by
// one section and 1e-6 rad on each side (far more than the rounding of the angles), and every triangle that comes
// within 1e-9 m of the axis or spans half a turn or more around it. A triangle left out has all its vertices
// strictly on one side of the section's plane, or crosses the plane only on the far side of the axis, where the
// half-plane has no points: sectionEnvelope would skip it. Each triangle spans a few sections instead of all.
std::vector<std::vector<int>> sectionCandidates(const TriangleMesh& mesh, const Vec3& C, double step, int nSections) {
    std::vector<std::vector<int>> lists(nSections);
    const double twoPi = 2 * SimTK::Pi, eps = 1e-6;
    for (int t = 0; t < static_cast<int>(mesh.triangles.size()); ++t) {
        double theta[3];
        bool everywhere = false;
        for (int k = 0; k < 3; ++k) {
            const Vec3& P = mesh.vertices[mesh.triangles[t][k]];
            const double x = P[0] - C[0], y = P[1] - C[1];
            if (std::hypot(x, y) < 1e-9) everywhere = true;
            theta[k] = std::atan2(y, x);
        }
        double from = 0, width = 0;
        if (!everywhere) {
            std::sort(theta, theta + 3);
            // The span is the circle minus the largest gap between consecutive angles.
            const double gaps[3] = {theta[1] - theta[0], theta[2] - theta[1], theta[0] + twoPi - theta[2]};
            const int g = static_cast<int>(std::max_element(gaps, gaps + 3) - gaps);
            width = twoPi - gaps[g];
            from = theta[(g + 1) % 3];
            if (!(width < SimTK::Pi - 1e-3)) everywhere = true;
        }
        if (everywhere) {
            for (auto& list : lists) list.push_back(t);
            continue;
        }
        // phi_i in [from - eps, from + width + eps] + 2 pi k: i in [(pi/2 - hi) / step, (pi/2 - lo) / step]
        // (the larger k, the smaller i: in index order, each section once).
        int last = -1;
        for (int k = 1; k >= -2; --k) {
            const double lo = from - eps + twoPi * k, hi = from + width + eps + twoPi * k;
            const int i0 = std::max(0, static_cast<int>(std::floor((0.5 * SimTK::Pi - hi) / step)) - 1);
            const int i1 = std::min(nSections - 1, static_cast<int>(std::ceil((0.5 * SimTK::Pi - lo) / step)) + 1);
            for (int i = std::max(i0, last + 1); i <= i1; ++i) lists[i].push_back(t);
            last = std::max(last, i1);
        }
    }
    return lists;
}

struct Valley {
    bool found = false;
    double z = 0, r = 0;
};

// The bottom of the most prominent valley of env (prominence: the lower of the highest samples on its left and
// on its right, within the same gap-free run, minus its own value).
Valley deepestValley(const std::vector<double>& env, double z0, double dz, double min_crest_height) {
    const int n = static_cast<int>(env.size());
    std::vector<double> leftMax(n), rightMax(n);
    double best = 0;
    int bestK = -1;
    for (int a = 0; a < n;) {
        if (env[a] == kNoData) {
            ++a;
            continue;
        }
        int b = a;
        while (b + 1 < n && env[b + 1] != kNoData) ++b;
        leftMax[a] = env[a];
        for (int k = a + 1; k <= b; ++k) leftMax[k] = std::max(leftMax[k - 1], env[k]);
        rightMax[b] = env[b];
        for (int k = b - 1; k >= a; --k) rightMax[k] = std::max(rightMax[k + 1], env[k]);
        for (int k = a + 1; k < b; ++k) {
            const double prominence = std::min(leftMax[k], rightMax[k]) - env[k];
            if (prominence > best) {
                best = prominence;
                bestK = k;
            }
        }
        a = b + 1;
    }
    Valley v;
    if (bestK < 0 || best < min_crest_height) return v;
    const double em = env[bestK - 1], e0 = env[bestK], ep = env[bestK + 1];
    const double curv = em - 2 * e0 + ep;
    double offset = curv > 0 ? 0.5 * (em - ep) / curv : 0.0;
    offset = std::clamp(offset, -0.5, 0.5);
    v.found = true;
    v.z = z0 + (bestK + offset) * dz;
    v.r = e0 - 0.25 * (em - ep) * offset;
    return v;
}

}  // namespace

std::vector<Vec3> findTrochlearSulcus(const TriangleMesh& mesh_F, const TrochlearGrooveOptions& opt) {
    std::vector<Vec3> line;
    if (mesh_F.vertices.empty() || mesh_F.triangles.empty() || !(opt.angle_step > 0) || !(opt.ml_sample > 0))
        return line;
    Vec3 lo = mesh_F.vertices[0], hi = lo;
    for (const Vec3& v : mesh_F.vertices) {
        for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], v[k]), hi[k] = std::max(hi[k], v[k]);
    }
    const Vec3 C(0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0);
    const double dz = opt.ml_sample;
    const int nz = static_cast<int>(std::floor((hi[2] - lo[2]) / dz)) + 1;
    if (nz < 3) return line;
    std::vector<double> env(nz);
    // Polar angle in the sagittal plane from anterior (+X) toward superior (+Y): from straight up (+90 deg) over
    // anterior and distal (-90 deg) to straight posterior (-180 deg).
    const int nSections = static_cast<int>(std::floor(SimTK::Pi * 1.5 / opt.angle_step)) + 1;
    std::vector<std::vector<int>> candidates;
    if (opt.angular_prefilter) {
        candidates = sectionCandidates(mesh_F, C, opt.angle_step, nSections);
    } else {
        candidates.assign(nSections, std::vector<int>(mesh_F.triangles.size()));
        for (auto& list : candidates) std::iota(list.begin(), list.end(), 0);
    }
    for (int i = 0; i < nSections; ++i) {
        const double phi = 0.5 * SimTK::Pi - i * opt.angle_step;
        const Vec3 d(std::cos(phi), std::sin(phi), 0);
        sectionEnvelope(mesh_F, candidates[i], C, d, lo[2], dz, env);
        const Valley v = deepestValley(env, lo[2], dz, opt.min_crest_height);
        if (!v.found) {
            if (!line.empty()) break;  // the groove has ended
            continue;
        }
        line.push_back(C + v.r * d + Vec3(0, 0, v.z));
    }
    return line;
}

}  // namespace trochlea
