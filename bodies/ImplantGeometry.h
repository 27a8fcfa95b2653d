// The implant geometry of a model: each part's mesh in its own frame M (m), where M sits in its body after the
// placement offsets, the button's sphere in the patella frame, and the trochlear sulcus line in the femur frame.
#pragma once

#include <vector>

#include "bodies/Sphere.h"
#include "bodies/TriangleMesh.h"
#include "engine/ModelDescription.h"

namespace trochlea {

struct ImplantGeometry {
    TriangleMesh femoral_M, tibial_M, button_M;  // meshes in their own frames (m)
    SimTK::Transform X_FM_femoral;               // femoral mesh frame in the femur frame, placement applied
    SimTK::Transform X_TM_tibial;                // tibial mesh frame in the tibia frame, placement applied
    SimTK::Transform X_PM_button;                // button mesh frame in the patella frame, placement applied
    Sphere button_sphere_P;                      // the dome's sphere in the patella frame
    SimTK::Vec3 button_cap_axis_P{-1, 0, 0};     // unit, from the sphere centre toward the dome
    double button_cap_half_angle = 0;            // rad: the dome's rim (built-in), or its fitted vertices' (file)
    bool button_cap_fitted = false;              // the sphere and rim were fitted to a mesh
    std::vector<SimTK::Vec3> sulcus_F;  // trochlear sulcus, proximal to distal, femur frame (may be empty)
};

// Generates the built-in parts (mirrored in Z for a left knee; default parameters when none are given) or loads
// the files (MeshSource), and places them: X_BM_placed = placement * mesh.X_BM. The button's sphere is analytic
// for the built-in part and fitted (fitArticularSphere) for a file. The sulcus is the model's trochlear_sulcus_M
// when given, else the built-in one, else found on the mesh (findTrochlearSulcus; empty if it finds no groove).
// Throws InputError for bad files or parameters.
ImplantGeometry buildImplantGeometry(const ModelDescription& model);

}  // namespace trochlea
