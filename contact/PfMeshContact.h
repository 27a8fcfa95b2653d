// The patellofemoral contact as a mesh-to-mesh elastic foundation (pf_contact model: mesh): the button mesh casts
// rays into the femoral component mesh (ElasticFoundationContactForce, the same model as the TF contact), the
// button's polyethylene layer on a rigid metal component; and the summary of that contact in the sphere model's
// terms (PfContactResult), so that both PF models are recorded in the same columns. SI: m, Pa, N, J.
#pragma once

#include "bodies/TriangleMesh.h"
#include "contact/ElasticFoundationContact.h"
#include "contact/SphereMeshContactForce.h"

#include <SimTKcommon.h>

namespace trochlea {

// The button's layer: polyethylene modulus E (Pa) and Poisson ratio, its thickness h (m) over a rigid femoral
// component (target thickness 0, so the lumped h is the button's), the rays' depth window [0, max_proximity] (m),
// the pressure law, Hunt-Crossley c_H (s/m) and the side convention (a triangle with z > 0 in the patella frame
// is lateral on a right knee).
struct PfMeshLayer {
    double E = 550e6, nu = 0.46, thickness = 0.010, max_proximity = 0.002;
    bool nonlinear = false;
    double hunt_crossley_damping = 0;
    bool lateral_is_plus_z = true;
};
ElasticFoundationOptions pfMeshContactOptions(const PfMeshLayer& layer);

// Extent (m) of a mesh along a direction: max - min of vertex . unit(axis). For the button along its cap axis,
// the polyethylene's thickness at the apex (built-in dome: base_thickness + dome_height). 0 for an empty mesh.
double meshExtentAlong(const TriangleMesh& mesh, const SimTK::Vec3& axis);

// The elastic-foundation result (in ground, the button casting) as a PF result: one "region" per loaded
// compartment (medial, lateral) at its centre of pressure, its force the compartment's load sum(A P), its normal
// the direction of the compartment's force on the button, its depth the compartment's deepest ray; totals are
// the sums of load, centre_of_force_G the centre of pressure of all triangles, force_on_sphere_G the vector
// force on the button, elastic_energy the foundation's energy. Loads are the elastic part (no damping).
PfContactResult summarizePfMeshContact(const EfContactResult& result_G);

}  // namespace trochlea
