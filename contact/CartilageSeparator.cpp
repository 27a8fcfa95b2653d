// CartilageSeparator: ray gap from each femoral point along its normal to the patellar sphere, a power-law penalty
// with Hunt-Crossley-form damping, equal and opposite forces along the point's normal.
#include "contact/CartilageSeparator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace trochlea {

using SimTK::Vec3;

double separatorForce(const SeparatorLaw& law, double delta, double deltaRate) {
    if (!(delta > 0)) return 0;
    const double elastic = law.stiffness * std::pow(delta, law.exponent);
    return std::max(0.0, elastic * (1 + law.damping * deltaRate));
}

bool separatorGap(const Vec3& p, const Vec3& n, const Vec3& c, double R, double clearance, double& gap, Vec3& q) {
    const Vec3 d = c - p;
    const double reach = R + clearance;
    const double d2 = d.normSqr();
    if (!(d2 < reach * reach)) return false;
    const double t = SimTK::dot(n, d);
    const double rho2 = std::max(0.0, d2 - t * t);
    if (!(rho2 < R * R)) return false;
    gap = t - std::sqrt(R * R - rho2);
    q = p + gap * n;
    return true;
}

std::vector<SeparatorPoint> separatorPointsFromMesh(const TriangleMesh& mesh_M, const SimTK::Transform& X_FM) {
    std::vector<Vec3> normal(mesh_M.vertices.size(), Vec3(0));
    std::vector<char> used(mesh_M.vertices.size(), 0);
    for (const auto& t : mesh_M.triangles) {
        const Vec3& a = mesh_M.vertices[t[0]];
        const Vec3 areaNormal = SimTK::cross(mesh_M.vertices[t[1]] - a, mesh_M.vertices[t[2]] - a);  // 2 A n
        for (const int i : t) {
            normal[i] += areaNormal;
            used[i] = 1;
        }
    }
    std::vector<SeparatorPoint> out;
    for (std::size_t i = 0; i < normal.size(); ++i) {
        const double len = normal[i].norm();
        if (!used[i] || !(len > 0)) continue;
        out.push_back({X_FM * mesh_M.vertices[i], X_FM.R() * (normal[i] / len)});
    }
    return out;
}

CartilageSeparatorForce::CartilageSeparatorForce(const SimTK::SimbodyMatterSubsystem& matter,
                                                 SimTK::MobilizedBodyIndex femurBody,
                                                 std::vector<SeparatorPoint> points,
                                                 SimTK::MobilizedBodyIndex patellaBody, const Vec3& p_PC,
                                                 double radius, const SeparatorLaw& law, bool lateral_is_plus_z)
    : matter_(matter), femurBody_(femurBody), patellaBody_(patellaBody), points_(std::move(points)), p_PC_(p_PC),
      radius_(radius), law_(law), lateralIsPlusZ_(lateral_is_plus_z) {
    if (points_.empty()) throw std::invalid_argument("CartilageSeparatorForce: no points");
    for (SeparatorPoint& sp : points_) {
        const double len = sp.n_F.norm();
        if (!(len > 0)) throw std::invalid_argument("CartilageSeparatorForce: a point has a zero normal");
        sp.n_F /= len;
    }
    if (!(radius_ > 0)) throw std::invalid_argument("CartilageSeparatorForce: sphere radius must be > 0");
    if (!(law_.clearance > 0)) throw std::invalid_argument("CartilageSeparatorForce: clearance must be > 0");
    if (!(law_.stiffness > 0)) throw std::invalid_argument("CartilageSeparatorForce: stiffness must be > 0");
    if (!(law_.exponent >= 1)) throw std::invalid_argument("CartilageSeparatorForce: exponent must be >= 1");
    if (!(law_.damping >= 0)) throw std::invalid_argument("CartilageSeparatorForce: damping must be >= 0");
    buildGrid();
}

void CartilageSeparatorForce::buildGrid() {
    Vec3 lo(SimTK::Infinity), hi(-SimTK::Infinity);
    for (const SeparatorPoint& sp : points_)
        for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], sp.p_F[a]), hi[a] = std::max(hi[a], sp.p_F[a]);
    cellSize_ = 0.25 * (radius_ + law_.clearance);
    // At most 2^21 cells: a wider point set gets larger cells.
    for (;;) {
        long total = 1;
        for (int a = 0; a < 3; ++a) {
            dims_[a] = 1 + static_cast<int>((hi[a] - lo[a]) / cellSize_);
            total *= dims_[a];
        }
        if (total <= (1L << 21)) break;
        cellSize_ *= 2;
    }
    gridMin_ = lo;
    const std::size_t cells = static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2];
    std::vector<int> cellOf(points_.size());
    cellStart_.assign(cells + 1, 0);
    for (std::size_t i = 0; i < points_.size(); ++i) {
        int idx[3];
        for (int a = 0; a < 3; ++a)
            idx[a] = std::min(dims_[a] - 1, static_cast<int>((points_[i].p_F[a] - lo[a]) / cellSize_));
        cellOf[i] = (idx[2] * dims_[1] + idx[1]) * dims_[0] + idx[0];
        ++cellStart_[cellOf[i] + 1];
    }
    for (std::size_t c = 0; c < cells; ++c) cellStart_[c + 1] += cellStart_[c];
    order_.resize(points_.size());
    std::vector<int> fill(cellStart_.begin(), cellStart_.end() - 1);
    for (std::size_t i = 0; i < points_.size(); ++i) order_[fill[cellOf[i]]++] = static_cast<int>(i);
}

void CartilageSeparatorForce::computeInto(const SimTK::State& state, bool withVelocity, PfContactResult& out) const {
    out.regions.clear();
    out.total_N = out.medial_N = out.lateral_N = 0;
    out.force_on_sphere_G = Vec3(0);
    out.centre_of_force_G = Vec3(SimTK::NaN);
    out.elastic_energy = 0;

    const SimTK::MobilizedBody& femurMB = matter_.getMobilizedBody(femurBody_);
    const SimTK::MobilizedBody& patellaMB = matter_.getMobilizedBody(patellaBody_);
    const SimTK::Transform& X_GF = femurMB.getBodyTransform(state);
    const SimTK::Transform& X_GP = patellaMB.getBodyTransform(state);
    const Vec3 c_F = ~X_GF * (X_GP * p_PC_);  // the sphere centre in the femur frame, where the points are
    const SimTK::SpatialVec still(Vec3(0), Vec3(0));
    const SimTK::SpatialVec V_GP = withVelocity ? patellaMB.getBodyVelocity(state) : still;  // angular, linear
    const SimTK::SpatialVec V_GF = withVelocity ? femurMB.getBodyVelocity(state) : still;

    if (!c_F.isFinite()) return;
    const double reach = radius_ + law_.clearance;
    int lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
        lo[a] = std::max(0, static_cast<int>(std::floor((c_F[a] - reach - gridMin_[a]) / cellSize_)));
        hi[a] = std::min(dims_[a] - 1, static_cast<int>(std::floor((c_F[a] + reach - gridMin_[a]) / cellSize_)));
    }
    // Visits the cells overlapping the centre's reach in a fixed order (deterministic sums), each cell's points in
    // their given order.
    std::vector<int>& cells = scratchCells_;
    cells.clear();
    for (int k = lo[2]; k <= hi[2]; ++k)
        for (int j = lo[1]; j <= hi[1]; ++j)
            for (int i = lo[0]; i <= hi[0]; ++i) {
                const int cell[3] = {i, j, k};
                double d2 = 0;  // squared distance from the centre to the cell's box
                for (int a = 0; a < 3; ++a) {
                    const double b0 = gridMin_[a] + cell[a] * cellSize_, b1 = b0 + cellSize_;
                    const double d = c_F[a] < b0 ? b0 - c_F[a] : (c_F[a] > b1 ? c_F[a] - b1 : 0.0);
                    d2 += d * d;
                }
                if (d2 < reach * reach) cells.push_back((k * dims_[1] + j) * dims_[0] + i);
            }
    Vec3 weighted(0);
    for (const int c : cells)
        for (int n = cellStart_[c]; n < cellStart_[c + 1]; ++n) {
            const SeparatorPoint& sp = points_[order_[n]];
            double gap;
            Vec3 q_F;
            if (!separatorGap(sp.p_F, sp.n_F, c_F, radius_, law_.clearance, gap, q_F)) continue;
            const double delta = law_.clearance - gap;
            if (!(delta > 0)) continue;
            PfRegionResult r;
            r.point_G = X_GF * q_F;
            r.normal_G = X_GF.R() * sp.n_F;
            r.depth = delta;
            double deltaRate = 0;
            if (withVelocity) {  // velocities of both bodies' material points at q, from their spatial velocities
                const Vec3 vP = V_GP[1] + SimTK::cross(V_GP[0], r.point_G - X_GP.p());
                const Vec3 vF = V_GF[1] + SimTK::cross(V_GF[0], r.point_G - X_GF.p());
                deltaRate = -SimTK::dot(vP - vF, r.normal_G);
            }
            r.force_N = separatorForce(law_, delta, deltaRate);
            const double z_P = (~X_GP * r.point_G)[2];
            r.lateral = lateralIsPlusZ_ ? z_P > 0 : z_P < 0;
            out.total_N += r.force_N;
            (r.lateral ? out.lateral_N : out.medial_N) += r.force_N;
            out.force_on_sphere_G += r.force_N * r.normal_G;
            out.elastic_energy += law_.stiffness * std::pow(delta, law_.exponent + 1) / (law_.exponent + 1);
            weighted += r.force_N * r.point_G;
            out.regions.push_back(r);
        }
    if (out.total_N > 0) out.centre_of_force_G = weighted / out.total_N;
}

PfContactResult CartilageSeparatorForce::evaluate(const SimTK::State& state) const {
    PfContactResult result;
    computeInto(state, true, result);
    return result;
}

void CartilageSeparatorForce::calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                                        SimTK::Vector_<SimTK::Vec3>& /*particleForces*/,
                                        SimTK::Vector& /*mobilityForces*/) const {
    computeInto(state, true, scratch_);
    const SimTK::MobilizedBody& femurMB = matter_.getMobilizedBody(femurBody_);
    const SimTK::MobilizedBody& patellaMB = matter_.getMobilizedBody(patellaBody_);
    const SimTK::Transform& X_GF = femurMB.getBodyTransform(state);
    const SimTK::Transform& X_GP = patellaMB.getBodyTransform(state);
    for (const PfRegionResult& r : scratch_.regions) {
        const Vec3 f_G = r.force_N * r.normal_G;  // on the patella, away from the trochlea
        patellaMB.applyForceToBodyPoint(state, ~X_GP * r.point_G, f_G, bodyForces);
        femurMB.applyForceToBodyPoint(state, ~X_GF * r.point_G, -f_G, bodyForces);
    }
}

SimTK::Real CartilageSeparatorForce::calcPotentialEnergy(const SimTK::State& state) const {
    computeInto(state, false, scratch_);
    return scratch_.elastic_energy;
}

}  // namespace trochlea
