// The PF elastic-foundation contact's options and its summary as a PF result (see PfMeshContact.h).
#include "contact/PfMeshContact.h"

#include <algorithm>
#include <limits>

namespace trochlea {

using SimTK::Vec3;

ElasticFoundationOptions pfMeshContactOptions(const PfMeshLayer& layer) {
    ElasticFoundationOptions o;
    o.E = layer.E;
    o.nu = layer.nu;
    o.casting_thickness = layer.thickness;  // the button casts
    o.target_thickness = 0;                 // CoCr is ~350 times stiffer than UHMWPE: taken as rigid
    o.min_proximity = 0;
    o.max_proximity = layer.max_proximity;
    o.linear = !layer.nonlinear;
    o.lateral_is_plus_z = layer.lateral_is_plus_z;
    o.hunt_crossley_damping = layer.hunt_crossley_damping;
    return o;
}

double meshExtentAlong(const TriangleMesh& mesh, const Vec3& axis) {
    if (mesh.vertices.empty() || !(axis.norm() > 0)) return 0;
    const Vec3 u = axis / axis.norm();
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const Vec3& v : mesh.vertices) {
        const double s = SimTK::dot(v, u);
        lo = std::min(lo, s);
        hi = std::max(hi, s);
    }
    return hi - lo;
}

PfContactResult summarizePfMeshContact(const EfContactResult& r) {
    PfContactResult out;
    out.total_N = r.total.load_N;
    out.medial_N = r.medial.load_N;
    out.lateral_N = r.lateral.load_N;
    out.force_on_sphere_G = r.total.force;
    out.elastic_energy = r.energy;
    if (r.total.load_N > 0) out.centre_of_force_G = r.total.centre_of_pressure;
    double depth[2] = {0, 0};  // medial, lateral
    for (const EfTriangleContact& t : r.triangles)
        if (t.pressure > 0) depth[t.lateral ? 1 : 0] = std::max(depth[t.lateral ? 1 : 0], t.depth);
    const EfCompartment* comps[2] = {&r.medial, &r.lateral};
    for (int side = 0; side < 2; ++side) {
        const EfCompartment& c = *comps[side];
        if (!(c.load_N > 0)) continue;
        PfRegionResult reg;
        reg.point_G = c.centre_of_pressure;
        const double f = c.force.norm();
        reg.normal_G = f > 0 ? c.force / f : Vec3(0);
        reg.depth = depth[side];
        reg.force_N = c.load_N;
        reg.lateral = side == 1;
        out.regions.push_back(reg);
    }
    return out;
}

}  // namespace trochlea
