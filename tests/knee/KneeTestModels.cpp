#include "KneeTestModels.h"

#include "TestPaths.h"
#include "engine/ModelFile.h"
#include "engine/Units.h"
#include "knee/KneeModel.h"
#include "knee/QuasiStaticSweep.h"
#include "knee/Squat.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace trochlea::test {

namespace {
void replaceOnce(std::string& s, const std::string& from, const std::string& to) {
    const auto pos = s.find(from);
    if (pos == std::string::npos) throw std::runtime_error("test model: text not found: " + from);
    s.replace(pos, from.size(), to);
}
}  // namespace

std::string defaultModelText() {
    std::ifstream in(dataDir() + "/models/default.yaml");
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

ModelDescription defaultModel() { return loadModelFile(dataDir() + "/models/default.yaml"); }

namespace {
std::string symmetricText(bool freeTibia) {
    std::string t = defaultModelText();
    replaceOnce(t, "medial_facet_height_mm: 5", "medial_facet_height_mm: 7");
    const auto ligaments = t.find("\nligaments:") + 1;
    const auto activity = t.find("\nactivity:") + 1;
    t.replace(ligaments, activity - ligaments, R"(ligaments:
  - {name: PT_medial,  group: patellar_tendon, law: blankevoort, stiffness_N: 30000, reference_strain: 0.01,
     path: [{body: patella, point_mm: [5, -20, -8]}, {body: tibia, point_mm: [32, -22, -8]}]}
  - {name: PT_central, group: patellar_tendon, law: blankevoort, stiffness_N: 30000, reference_strain: 0.01,
     path: [{body: patella, point_mm: [5, -21, 0]}, {body: tibia, point_mm: [32, -22, 0]}]}
  - {name: PT_lateral, group: patellar_tendon, law: blankevoort, stiffness_N: 30000, reference_strain: 0.01,
     path: [{body: patella, point_mm: [5, -20, 8]}, {body: tibia, point_mm: [32, -22, 8]}]}
  - {name: MPFL, group: MPFL, law: blankevoort, stiffness_N: 2000, reference_strain: 0.01,
     path: [{body: femur, point_mm: [0, 4, -39]}, {body: patella, point_mm: [2, 2, -22]}]}
  - {name: LPFL, group: LPFL, law: blankevoort, stiffness_N: 2000, reference_strain: 0.01,
     path: [{body: femur, point_mm: [0, 4, 39]}, {body: patella, point_mm: [2, 2, 22]}]}
)" + std::string(freeTibia ? R"(  - {name: MCL, group: MCL, law: blankevoort, stiffness_N: 2000, reference_strain: 0.04,
     path: [{body: femur, point_mm: [0, 2, -40]}, {body: tibia, point_mm: [2, -48, -34]}]}
  - {name: LCL, group: LCL, law: blankevoort, stiffness_N: 2000, reference_strain: 0.04,
     path: [{body: femur, point_mm: [0, 2, 40]}, {body: tibia, point_mm: [2, -48, 34]}]}
  - {name: PCL, group: PCL, law: blankevoort, stiffness_N: 3000, reference_strain: -0.05,
     path: [{body: femur, point_mm: [2, -4, 0]}, {body: tibia, point_mm: [-20, -6, 0]}]}
  - {name: pCAP_medial, group: pCAP, law: blankevoort, stiffness_N: 2500, reference_strain: 0.05,
     path: [{body: femur, point_mm: [-18, 18, -22]}, {body: tibia, point_mm: [-24, -8, -22]}]}
  - {name: pCAP_lateral, group: pCAP, law: blankevoort, stiffness_N: 2500, reference_strain: 0.05,
     path: [{body: femur, point_mm: [-18, 18, 22]}, {body: tibia, point_mm: [-24, -8, 22]}]}
tf_contact: {youngs_modulus_MPa: 46.3, poisson_ratio: 0.46, femoral_thickness_mm: 5, insert_thickness_mm: 5}
)" : "") + "\n");
    return t;
}
}  // namespace

ModelDescription symmetricModel() { return parseModel(symmetricText(false), "symmetric-test-model", dataDir() + "/models"); }

ModelDescription symmetricFreeTibiaModel() {
    return parseModel(symmetricText(true), "symmetric-free-tibia-test-model", dataDir() + "/models");
}

ActivityResult runSweep(ModelDescription d, double from_deg, double to_deg, double step_deg, bool freeTibia) {
    d.sweep.flexion_from = units::deg(from_deg);
    d.sweep.flexion_to = units::deg(to_deg);
    d.sweep.flexion_step = units::deg(step_deg);
    KneeModel knee(d);
    QuasiStaticSweep sweep(d.sweep, freeTibia);
    return sweep.run(knee);
}

ActivityResult runSquat(const ModelDescription& d) {
    KneeModel knee(d);
    Squat squat(d);
    return squat.run(knee);
}

double largestTrackingErrorDeg(const ActivityResult& r) {
    const auto flex = r.table.column("flexion_deg"), target = r.table.column("target_flexion_deg");
    double worst = 0;
    for (std::size_t i = 0; i < flex.size(); ++i) worst = std::max(worst, std::abs(flex[i] - target[i]));
    return worst;
}

void expectConvergedInTheGroove(const ActivityResult& r) {
    const auto res = r.table.column("eq_residual_force_N"), conv = r.table.column("eq_converged"),
               pf = r.table.column("pf_contact_total_N"), tilt = r.table.column("patella_tilt_deg"),
               shift = r.table.column("patella_shift_mm"), boi = r.table.column("boi");
    for (std::size_t i = 0; i < res.size(); ++i) {
        EXPECT_EQ(conv[i], 1.0) << "row " << i;
        EXPECT_LE(res[i], 1e-6) << "row " << i;
        EXPECT_GT(pf[i], 1.0) << "row " << i;  // the patella presses on the femoral component
        EXPECT_LT(std::abs(tilt[i]), 20.0) << "row " << i;
        EXPECT_LT(std::abs(shift[i]), 10.0) << "row " << i;
        EXPECT_GT(boi[i], 0.3) << "row " << i;  // 0.75 is subluxation
        EXPECT_LT(boi[i], 0.7) << "row " << i;
    }
}

void expectSymmetricTracking(const ActivityResult& sweep, double angle_deg, double shift_mm, double boi) {
    const auto tilt = sweep.table.column("patella_tilt_deg");
    const auto spin = sweep.table.column("patella_spin_deg");
    const auto shift = sweep.table.column("patella_shift_mm");
    const auto index = sweep.table.column("boi");
    for (std::size_t i = 0; i < tilt.size(); ++i) {
        EXPECT_NEAR(tilt[i], 0.0, angle_deg) << "row " << i;
        EXPECT_NEAR(spin[i], 0.0, angle_deg) << "row " << i;
        EXPECT_NEAR(shift[i], 0.0, shift_mm) << "row " << i;
        EXPECT_NEAR(index[i], 0.5, boi) << "row " << i;
    }
}

}  // namespace trochlea::test
