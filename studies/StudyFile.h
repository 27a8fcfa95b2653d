// A study file (YAML, schema in docs/studies.md): a base model file, an activity with its flexion range (deg) and
// variations of model parameters named by their model-file path (studies/ParameterPath.h), in the model file's
// units. Expanded into cases (the nominal first) whose models are parsed and validated by the model reader up
// front; every problem is an InputError naming the study file, line and key.
#pragma once

#include "engine/ModelDescription.h"

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

namespace trochlea {

// One parameter of one case set to one value.
struct ParameterSetting {
    std::string path;   // model-file path, e.g. patellar_button.thickness_mm
    std::string label;  // short and unique in the study: "thickness_mm+2", "force_N=80"
    YAML::Node value;   // the model-file value that replaces the base one
    std::string file;   // where the study asked for it
    int line = 0;
    std::string key;
};

struct StudyCase {
    std::string name;  // "nominal", or the labels of its settings joined by "__"
    std::vector<ParameterSetting> settings;
    ModelDescription model;  // the base model with the settings applied, validated, SI
    // "patellar_button.thickness_mm = 2; ..." in model-file values ("base model" for the nominal).
    std::string describeSettings() const;
};

struct Study {
    std::string file;        // the study file, as given
    std::string name;
    std::string description;
    std::string base_model;  // the base model file's path
    std::string activity;    // an activity name (knee/Activity.h)
    SweepActivity sweep;     // its flexion range (rad)
    std::string axis_column = "flexion_deg";  // what the cases' samples are ordered by: flexion_deg or time_s
    std::vector<double> axis;                 // its values in a complete case table (file units)
    std::vector<std::string> outputs;  // recorder columns summarised (studies/StudySummary.h)
    std::vector<StudyCase> cases;      // cases[0] is the nominal
    double case_time_limit_s = 0;      // a case running longer fails (s); 0: no limit
};

// The outputs summarised when a study names none.
std::vector<std::string> defaultStudyOutputs();

// Reads a study file; its base_model path is relative to the study file's folder.
Study loadStudyFile(const std::string& path);
// Parses study text; `file` is used in messages, relative paths are resolved against `base_dir`.
Study parseStudy(const std::string& text, const std::string& file, const std::string& base_dir);

}  // namespace trochlea
