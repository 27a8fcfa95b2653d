// The "cartilage separator" (MPFL reconstruction report; issue 7 part 3): light patellofemoral contact for knees
// without an implant mesh. Points with outward unit normals fixed in the femur push a sphere fixed in the patella
// away along their normals when the sphere's surface, seen from a point along its normal, comes closer than a
// clearance. For a point p with normal n and the sphere's centre c, radius R (rho = distance of c from the normal
// line, t = n.(c - p)):
//     gap   = t - sqrt(R^2 - rho^2)              (distance from p along n to the sphere's surface)
//     delta = clearance - gap
//     F     = max(0, k delta^e (1 + c ddelta/dt))  for delta > 0, else 0   (tension-free, Hunt-Crossley form)
// F acts on the patella along +n at the surface point q = p + gap n (and -F n on the femur there). A point acts only
// while rho < R and |c - p| < R + clearance; at that boundary gap >= clearance, so the force is continuous.
// The points are binned in a uniform grid so that an evaluation visits only those near the sphere.
// SI: m, N, k in N/m^e per point, c in s/m, J.
#pragma once

#include "bodies/TriangleMesh.h"
#include "contact/SphereMeshContactForce.h"
#include "engine/ModelDescription.h"

#include <Simbody.h>

#include <vector>

namespace trochlea {

struct SeparatorLaw {
    double clearance = 0.001;  // m, > 0
    double stiffness = 0;      // N / m^exponent, > 0
    double exponent = 2;       // >= 1
    double damping = 0;        // s/m, >= 0
};

// Force magnitude (N) of one point at penetration delta = clearance - gap (m) and its rate (m/s).
double separatorForce(const SeparatorLaw& law, double delta, double deltaRate);

// Gap (m) from point p_F along its unit normal n_F to a sphere (centre c_F, radius R), and the surface point q_F;
// false when the point does not act (rho >= R or |c - p| >= R + clearance). All in one frame.
bool separatorGap(const SimTK::Vec3& p, const SimTK::Vec3& n, const SimTK::Vec3& c, double R, double clearance,
                  double& gap, SimTK::Vec3& q);

// Separator points from a mesh placed by X_FM in the femur frame: every vertex used by a triangle, with its
// area-weighted vertex normal (the triangles' outward side).
std::vector<SeparatorPoint> separatorPointsFromMesh(const TriangleMesh& mesh_M, const SimTK::Transform& X_FM);

class CartilageSeparatorForce : public SimTK::Force::Custom::Implementation {
public:
    // points in the femur body's frame (unit normals; normalised here); the sphere in the patella body's frame.
    // Throws std::invalid_argument on no points, a zero normal, R <= 0, clearance <= 0, k <= 0, e < 1, c < 0.
    CartilageSeparatorForce(const SimTK::SimbodyMatterSubsystem& matter, SimTK::MobilizedBodyIndex femurBody,
                            std::vector<SeparatorPoint> points, SimTK::MobilizedBodyIndex patellaBody,
                            const SimTK::Vec3& p_PC, double radius, const SeparatorLaw& law, bool lateral_is_plus_z);

    // The contact as calcForce applies it (state realized to Velocity): one region per acting point, point_G = q,
    // normal_G = n, depth = delta; medial/lateral by the side of the patellar XY plane q lies on.
    PfContactResult evaluate(const SimTK::State& state) const;

    void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                   SimTK::Vector_<SimTK::Vec3>& particleForces, SimTK::Vector& mobilityForces) const override;
    // Sum of k delta^(e+1) / (e+1): the exact potential only where rho = 0 (a plane-like patella); elsewhere the
    // force along n is not the gradient of the ray gap, so the field is only approximately conservative.
    SimTK::Real calcPotentialEnergy(const SimTK::State& state) const override;
    bool dependsOnlyOnPositions() const override { return false; }

    const std::vector<SeparatorPoint>& points() const { return points_; }
    const SeparatorLaw& law() const { return law_; }

private:
    void computeInto(const SimTK::State& state, bool withVelocity, PfContactResult& out) const;
    void buildGrid();  // the points binned in a uniform grid (femur frame), cells of a quarter of R + clearance


    const SimTK::SimbodyMatterSubsystem& matter_;
    SimTK::MobilizedBodyIndex femurBody_, patellaBody_;
    std::vector<SeparatorPoint> points_;
    SimTK::Vec3 p_PC_;
    double radius_;
    SeparatorLaw law_;
    bool lateralIsPlusZ_;
    // Uniform grid over the points: only cells within R + clearance of the sphere centre are visited (the same
    // points act as without it: each is still tested). Cell (i, j, k) holds order_[cellStart_[c] .. cellStart_[c+1]).
    SimTK::Vec3 gridMin_{0};
    double cellSize_ = 0;
    int dims_[3] = {1, 1, 1};
    std::vector<int> cellStart_, order_;
    mutable PfContactResult scratch_;  // one System per thread; not for concurrent use of one force
    mutable std::vector<int> scratchCells_;
};

}  // namespace trochlea
