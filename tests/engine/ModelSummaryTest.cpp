// summarizeModel: the default model's summary states its key values in file units.
#include "ModelFileTestUtil.h"
#include "engine/ModelSummary.h"

namespace trochlea {
namespace {

void expectContains(const std::string& text, const std::string& part) {
    EXPECT_NE(text.find(part), std::string::npos) << "missing '" << part << "' in:\n" << text;
}

TEST(ModelSummary, DefaultModelInFileUnits) {
    const std::string s = summarizeModel(test::parseAsDefault(test::defaultModelText()));
    expectContains(s, "Model: built-in TKA knee (right)\n");
    expectContains(s, "Side: right\n");
    expectContains(s, "Gravity: [0, -9810, 0] mm/s^2");
    expectContains(s,
                   "tibia: free (6 DOF), mass 3.5 kg, centre of mass [0, -180, 0] mm, principal inertia "
                   "[45000, 3500, 45000] kg mm^2");
    expectContains(s, "      medial_edge [2, 0, -22] mm\n");
    expectContains(s, "Tibia path: flexion about femoral Z through [0, 0, 0] mm; tibial origin at [0, -20.2, 0] mm");
    expectContains(s, "patella flexion 0 deg, spin 0 deg, tilt 0 deg, at [48, 22, 0] mm");
    expectContains(s, "sulcus angle 140 deg");
    expectContains(s,
                   "built-in dome: base diameter 35 mm, dome height 8 mm, base thickness 2 mm, sphere radius "
                   "23.1406 mm");
    expectContains(s, "material: E 193000 MPa, Poisson ratio 0.29");
    // 1/E* = (1 - 0.29^2)/193000 + (1 - 0.46^2)/550 MPa^-1  ->  E* = 695.314 MPa
    expectContains(s, "E* 695.314 MPa");
    expectContains(s, "Hunt-Crossley c_H 0.5 s/m");
    expectContains(s,
                   "Quadriceps: 40 N, inserted at [8, 21, 0] mm on the patella, pulling toward femoral point "
                   "[20, 250, 0] mm");
    expectContains(s, "radius 34 mm");
    expectContains(s,
                   "Ligaments: 21 bundles\n  patellar_tendon (3 bundles)\n    PT_medial: Blankevoort, k 30000 "
                   "N/strain, transition strain 0.06, damping 0.003 N s, reference strain 0.01\n"
                   "      path: patella [5, -20, -8] -> tibia [32, -22, -4] mm\n");
    expectContains(s, "  MPFL (3 bundles)\n");
    expectContains(s, "Activity: sweep, flexion 0 to 120 deg in steps of 1 deg, tibia prescribed\n");
    expectContains(s, "TF contact: elastic foundation femoral component vs tibial insert, E 46.3 MPa");
}

TEST(ModelSummary, MeshPfContactIsNamedWithItsLayer) {
    const char* pf = "  use_mesh_curvature: true\n";
    const std::string s = summarizeModel(test::parseAsDefault(test::editedDefault(
        pf, std::string(pf) + "  model: mesh\n  layer_thickness_mm: 8\n  max_proximity_mm: 1.5\n  law: nonlinear\n")));
    expectContains(s,
                   "PF contact: elastic foundation, button mesh (casting) on the femoral component (rigid), the "
                   "button's layer E 550 MPa, Poisson ratio 0.46, thickness 8 mm, nonlinear law, depths 0 to 1.5 mm, "
                   "Hunt-Crossley c_H 0.5 s/m\n");
    EXPECT_EQ(s.find("Hertz"), std::string::npos) << s;
    const std::string d =
        summarizeModel(test::parseAsDefault(test::editedDefault(pf, std::string(pf) + "  model: mesh\n")));
    expectContains(d, "thickness the button mesh's extent along its cap axis, linear law, depths 0 to 2 mm");
}

TEST(ModelSummary, ShowsEditedPlacementAndSpringDamper) {
    std::string t = test::editedDefault("  thickness_mm: 0\n", "  thickness_mm: 2\n");
    t.replace(t.find("\n  tilt_deg: 0\n"), 15, "\n  tilt_deg: -5\n");
    t.replace(t.find("law: blankevoort, stiffness_N: 2000, reference_strain: 0.01"), 59,
              "law: spring_damper, stiffness_N_per_mm: 50, slack_length_mm: 31.5");
    const std::string s = summarizeModel(test::parseAsDefault(t));
    expectContains(s, "thickness 2 mm");
    expectContains(s, "tilt -5 deg");
    expectContains(s, "LPFL_proximal: spring-damper, k 50 N/mm, damping 0 N s/mm, slack length 31.5 mm");
}

}  // namespace
}  // namespace trochlea
