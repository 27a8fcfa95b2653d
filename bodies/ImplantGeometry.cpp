#include "bodies/ImplantGeometry.h"

#include "bodies/ImplantPlacement.h"
#include "bodies/MeshIO.h"
#include "bodies/MeshOps.h"
#include "bodies/ParametricDomeButton.h"
#include "bodies/ParametricFemoralComponent.h"
#include "bodies/ParametricTibialInsert.h"
#include "bodies/SphereFit.h"
#include "bodies/TrochlearGroove.h"

namespace trochlea {

namespace {

bool builtin(const MeshSource& m) { return m.kind == MeshSource::Kind::Builtin; }

TriangleMesh forSide(TriangleMesh mesh, Side side) { return side == Side::Left ? mirroredZ(mesh) : mesh; }

}  // namespace

ImplantGeometry buildImplantGeometry(const ModelDescription& model) {
    ImplantGeometry g;
    const Side side = model.side;

    const FemoralComponent& fc = model.femoral_component;
    const FemoralComponentParams fp = fc.builtin.value_or(FemoralComponentParams{});
    std::vector<SimTK::Vec3> sulcus_M = fc.trochlear_sulcus_M;
    if (builtin(fc.mesh)) {
        g.femoral_M = forSide(makeFemoralComponent(fp), side);
        if (sulcus_M.empty()) {
            sulcus_M = femoralSulcusLine(fp);
            if (side == Side::Left) sulcus_M = mirroredZ(sulcus_M);
        }
    } else {
        g.femoral_M = loadMesh(fc.mesh.path, fc.mesh.unit_to_m);
    }
    g.X_FM_femoral = femoralPlacementTransform(fc.placement, side) * fc.mesh.X_BM;
    for (const auto& p : sulcus_M) g.sulcus_F.push_back(g.X_FM_femoral * p);
    if (g.sulcus_F.empty() && !builtin(fc.mesh)) {
        // A mesh part without a given sulcus: find the groove on the mesh placed in the femur frame.
        TriangleMesh femoral_F = g.femoral_M;
        for (auto& v : femoral_F.vertices) v = g.X_FM_femoral * v;
        g.sulcus_F = findTrochlearSulcus(femoral_F);
    }

    const TibialInsert& ti = model.tibial_insert;
    g.tibial_M = builtin(ti.mesh) ? forSide(makeTibialInsert(ti.builtin.value_or(TibialInsertParams{})), side)
                                  : loadMesh(ti.mesh.path, ti.mesh.unit_to_m);
    g.X_TM_tibial = tibialPlacementTransform(ti.placement, side) * ti.mesh.X_BM;

    const PatellarButton& pb = model.patellar_button;
    g.X_PM_button = patellarPlacementTransform(pb.placement, pb.p_B_base_centre, side) * pb.mesh.X_BM;
    Sphere sphere_M;
    SimTK::Vec3 axis_M;
    if (builtin(pb.mesh)) {
        const DomeButtonParams bp = pb.builtin.value_or(DomeButtonParams{});
        g.button_M = makeDomeButton(bp);  // symmetric in Z: the same for both sides
        sphere_M = domeSphere(bp);
        axis_M = SimTK::Vec3(-1, 0, 0);
        g.button_cap_half_angle = domeCapHalfAngle(bp);
    } else {
        g.button_M = loadMesh(pb.mesh.path, pb.mesh.unit_to_m);
        const ArticularSphereFit fit = fitArticularSphere(g.button_M);
        sphere_M = fit.sphere;
        axis_M = fit.cap_axis;
        g.button_cap_half_angle = fit.cap_half_angle;
        g.button_cap_fitted = true;
    }
    g.button_sphere_P.centre = g.X_PM_button * sphere_M.centre;
    g.button_sphere_P.radius = sphere_M.radius;
    g.button_cap_axis_P = g.X_PM_button.R() * axis_M;
    return g;
}

}  // namespace trochlea
