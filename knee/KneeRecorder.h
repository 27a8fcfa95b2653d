// Samples the knee's outputs (DESIGN.md section 7) into CsvTable rows: tibial and patellar coordinates, BOI, PF
// contact, bundle lengths/strains/forces, quadriceps and patellar tendon forces, equilibrium residual.
// Column names carry file units (mm, deg, N); the header states conventions, model file, version and git hash.
#pragma once

#include "engine/CsvTable.h"
#include "knee/KneeModel.h"
#include "knee/PatellaEquilibrium.h"

#include <functional>
#include <string>
#include <vector>

namespace trochlea {

// Optional columns of a recorder (the defaults add none).
struct KneeRecorderOptions {
    // per muscle: <name>_activation, <name>_fibre_length_mm, <name>_force_N (along the tendon), <name>_moment_arm_mm
    // (of its pull on the patella about the knee's flexion axis, extension positive)
    bool muscles = false;
    double body_weight_N = 0;  // > 0: pf_contact_total_BW and (with TF contact) tf_contact_total_BW
    // Columns an activity adds at the end of each row, and the function giving their values at the working state.
    std::vector<std::string> extra_columns;
    std::function<std::vector<double>(const KneeModel&)> extra_values;
};

class KneeRecorder {
public:
    // dynamic: rows start with time_s (the quasi-static sweep has none). TF contact columns when the knee has it and
    // tfContact is set (a prescribed tibia's TF contact is an artefact of its path, so it is not recorded).
    explicit KneeRecorder(const KneeModel& knee, bool dynamic = false, bool tfContact = true);
    // The same with optional columns.
    KneeRecorder(const KneeModel& knee, bool dynamic, KneeRecorderOptions options, bool tfContact = true);
    CsvTable makeTable(const std::string& activity) const;  // columns and header comments
    // One row at the knee's current working state (realizes it to Dynamics).
    std::vector<double> sample(KneeModel& knee, const EquilibriumReport& eq) const;

    // The values of `column` in a row made by sample() (NaN if there is no such column).
    double value(const std::vector<double>& row, const std::string& column) const;

private:
    std::vector<std::string> columns_;
    bool dynamic_ = false;
    bool tf_ = false;
    bool pfMesh_ = false;  // pf_contact model: mesh (area and peak pressure columns)
    double rim_ = 0;  // the button's rim angle (rad)
    KneeRecorderOptions options_;
};

}  // namespace trochlea
