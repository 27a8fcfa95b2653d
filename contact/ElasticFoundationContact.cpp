// evaluateElasticFoundation: overlaps -> pressures -> forces, compartment sums and centres of pressure.
#include "contact/ElasticFoundationContact.h"

#include "contact/ElasticFoundationLaw.h"

#include <algorithm>
#include <stdexcept>

namespace trochlea {

using SimTK::Vec3;

namespace {

// Running sums of one compartment (kept in locals so that the loop does not reload them through `out`).
struct Sums {
    Vec3 force{0}, moment{0}, weightedCentre{0};
    double load = 0, area = 0, maxPressure = 0;
    int triangles = 0;

    void add(const EfTriangleContact& t) {
        const double load_N = t.area * t.pressure;
        const Vec3 f = -load_N * t.normal;
        force += f;
        moment += SimTK::cross(t.centre, f);
        load += load_N;
        weightedCentre += load_N * t.centre;
        if (t.pressure > 0) area += t.area;
        maxPressure = std::max(maxPressure, t.pressure);
        ++triangles;
    }
    void writeTo(EfCompartment& c) const {
        c.force = force;
        c.moment = moment;
        c.load_N = load;
        c.centre_of_pressure = load > 0 ? weightedCentre / load : Vec3(SimTK::NaN);
        c.area = area;
        c.max_pressure = maxPressure;
        c.triangles = triangles;
    }
};

void moveCompartment(const SimTK::Transform& X_AT, const EfCompartment& in, EfCompartment& out) {
    out = in;
    out.force = X_AT.R() * in.force;
    // Moment about A's origin: rotate, then shift from T's origin (at p_AT) to A's origin.
    out.moment = X_AT.R() * in.moment + SimTK::cross(X_AT.p(), out.force);
    out.centre_of_pressure = in.load_N > 0 ? X_AT * in.centre_of_pressure : Vec3(SimTK::NaN);
}

}  // namespace

double foundationThickness(const ElasticFoundationOptions& o) {
    const double h = o.casting_thickness + o.target_thickness;
    if (!(h > 0) || o.casting_thickness < 0 || o.target_thickness < 0) {
        throw std::invalid_argument("elastic foundation: thicknesses must be >= 0 with a positive sum");
    }
    return h;
}

double foundationModulusOf(const ElasticFoundationOptions& o) { return foundationModulus(o.E, o.nu); }

void evaluateElasticFoundation(const MeshScene& casting, const MeshScene& target, const SimTK::Transform& X_TC,
                               const SimTK::Transform& X_TF, const ElasticFoundationOptions& opt,
                               MeshOverlapWorkspace& ws, EfContactResult& out) {
    evaluateElasticFoundation(casting, target, X_TC, X_TF, SimTK::Transform(), opt, ws, out);
}

void evaluateElasticFoundation(const MeshScene& casting, const MeshScene& target, const SimTK::Transform& X_TC,
                               const SimTK::Transform& X_TF, const SimTK::Transform& X_AT,
                               const ElasticFoundationOptions& opt, MeshOverlapWorkspace& ws, EfContactResult& out) {
    const double h = foundationThickness(opt), K = foundationModulusOf(opt);
    MeshOverlapOptions q;
    q.min_proximity = opt.min_proximity;
    q.max_proximity = opt.max_proximity;
    q.method = opt.overlap_method;
    q.packet_width = opt.packet_width;
    q.cache_margin = opt.cache_margin;
    q.far_margin = opt.far_margin;
    findMeshOverlaps(casting, target, X_TC, q, ws);

    if (static_cast<int>(out.pressure.size()) != casting.triangleCount()) {
        out.pressure.assign(casting.triangleCount(), 0.0);
    } else {
        for (const EfTriangleContact& t : out.triangles) out.pressure[t.triangle] = 0.0;  // sparse reset
    }
    out.triangles.clear();
    out.rays = ws.candidates;

    // Casting frame -> A for the results; only the z row of casting -> F for the compartment.
    const SimTK::Transform X_AC = X_AT * X_TC, X_FC = ~X_TF * X_TC;
    const SimTK::Mat33& R_FC = X_FC.R().asMat33();
    const SimTK::Vec3 zRow_FC(R_FC(2, 0), R_FC(2, 1), R_FC(2, 2));
    const double z0 = X_FC.p()[2];
    const MeshCullData& cd = ws.casting;
    const RigidMap map_AC(X_AC);
    Sums sums[2];  // medial, lateral
    double energy = 0;
    for (const TriangleOverlap& o : ws.overlaps) {
        EfTriangleContact t;
        t.triangle = o.casting_triangle;
        t.depth = o.depth;
        t.weight = opt.free_edge_taper ? target.freeEdgeWeight(o.target_triangle, o.hit_point_T) : 1.0;
        t.pressure = t.weight * (opt.linear ? linearFoundationPressure(K, h, o.depth)
                                            : nonlinearFoundationPressure(K, h, o.depth));
        const bool ordered = o.casting_position >= 0;  // sequential access when the query gave the position
        t.area = ordered ? cd.areaOrdered[o.casting_position] : cd.area[t.triangle];
        const Vec3& c_C = ordered ? cd.centreOrdered_M[o.casting_position] : cd.centre_M[t.triangle];
        t.centre = map_AC.apply(c_C);
        t.normal = map_AC.rotate(ordered ? cd.normalOrdered_M[o.casting_position] : cd.normal_M[t.triangle]);
        const double z = SimTK::dot(zRow_FC, c_C) + z0;
        t.lateral = opt.lateral_is_plus_z ? z > 0 : z < 0;
        energy += t.area * t.weight *
                  (opt.linear ? linearFoundationEnergyDensity(K, h, o.depth)
                              : nonlinearFoundationEnergyDensity(K, h, o.depth));
        out.pressure[t.triangle] = t.pressure;
        sums[t.lateral ? 1 : 0].add(t);
        out.triangles.push_back(t);
    }
    sums[0].writeTo(out.medial);
    sums[1].writeTo(out.lateral);
    // Total = medial + lateral (so the compartments sum to the total exactly, up to one rounding per field).
    Sums all;
    all.force = sums[0].force + sums[1].force;
    all.moment = sums[0].moment + sums[1].moment;
    all.weightedCentre = sums[0].weightedCentre + sums[1].weightedCentre;
    all.load = sums[0].load + sums[1].load;
    all.area = sums[0].area + sums[1].area;
    all.maxPressure = std::max(sums[0].maxPressure, sums[1].maxPressure);
    all.triangles = sums[0].triangles + sums[1].triangles;
    all.writeTo(out.total);
    out.energy = energy;
}

void reexpress(const SimTK::Transform& X_AT, const EfContactResult& in, EfContactResult& out) {
    out.triangles.resize(in.triangles.size());
    for (std::size_t i = 0; i < in.triangles.size(); ++i) {
        out.triangles[i] = in.triangles[i];
        out.triangles[i].centre = X_AT * in.triangles[i].centre;
        out.triangles[i].normal = X_AT.R() * in.triangles[i].normal;
    }
    out.pressure = in.pressure;
    moveCompartment(X_AT, in.total, out.total);
    moveCompartment(X_AT, in.medial, out.medial);
    moveCompartment(X_AT, in.lateral, out.lateral);
    out.energy = in.energy;
    out.rays = in.rays;
}

}  // namespace trochlea
