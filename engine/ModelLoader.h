// One entry point for every model format: a trochlea YAML model file, an OpenSim model (.osim), or a small YAML
// file holding only an `opensim:` mapping section that names an .osim model and the bodies and coordinates that
// play femur, tibia, patella and knee flexion:
//   opensim:
//     model: DM.osim              # relative to this file
//     femur_body: femur_r         # these four are optional (defaults shown)
//     tibia_body: tibia_r
//     patella_body: patella_r
//     knee_flexion: knee_flex_r
//     quadriceps_muscle: vasint_r  # the sweep's quadriceps line (absent from the model: the vasti's mean)
//     quadriceps_force_N: 40
//   landmarks:                    # optional: added to (or replacing) the imported landmarks, mm, body frames
//     femur: {schoettle_point: [x, y, z], medial_epicondyle: [...], adductor_tubercle: [...]}
//     patella: {superior_pole: [...], inferior_pole: [...], medial_edge: [...]}
//   mpfl_graft: {...}             # optional: as in a model file (docs/mpfl.md)
//   pf_contact: {...}             # optional: a model file's pf_contact keys over the imported ones
#pragma once

#include <string>

#include "engine/ModelDescription.h"

namespace trochlea {

// Dispatches on the extension (.osim) and, for YAML, on a top-level `opensim` key. Throws InputError.
ModelDescription loadAnyModel(const std::string& path);

}  // namespace trochlea
