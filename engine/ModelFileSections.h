// Internal to the model-file reader (ModelFile.cpp): one parser per section of a model file, file units (mm, deg,
// N, kg, MPa) in, SI out. Each parser rejects the section's unknown keys before it returns.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "engine/ModelDescription.h"
#include "engine/YamlReader.h"

namespace trochlea::modelfile {

struct Context {
    std::string base_dir;  // mesh paths are relative to this directory
};

// The absolute, normalised path of the existing regular file named by `file` (relative paths are relative to
// ctx.base_dir); fails at `file` with "<what> '<path>' does not exist" or "... is not a file".
std::string existingFile(const YamlValue& file, const Context& ctx, const std::string& what);

// Optional length (mm in the file, default in m) and angle (deg in the file, default in rad); range in file units.
double lengthMm(YamlMap& map, const std::string& key, const NumberRange& range, double default_m);
double angleDeg(YamlMap& map, const std::string& key, const NumberRange& range, double default_rad);
// A nonzero direction, normalised.
Vec3 unitVector(const YamlValue& value);

void parseBodies(YamlMap bodies, ModelDescription& model);
TibiaPath parseTibiaPath(YamlMap path);
void parseReferencePose(YamlMap pose, ModelDescription& model);

FemoralComponent parseFemoralComponent(YamlMap component, const Context& ctx);
TibialInsert parseTibialInsert(YamlMap insert, const Context& ctx);
PatellarButton parsePatellarButton(YamlMap button, const Context& ctx);
// The pf_contact keys of the PF contact's model (model: sphere | mesh | separator, the sphere's pressure, the
// mesh's layer, proximity and law).
void parsePfContactModelKeys(YamlMap& pf, PfContactModel& c);
// The whole `pf_contact:` section over `base` (the values its keys leave as they are), e.g. an imported model's.
PfContactModel parsePfContactSection(YamlMap pf, const Context& ctx, PfContactModel base);

// A path of at least two points {body, point_mm} joining at least two bodies (mm in the file, m out).
std::vector<PathPoint> parsePath(const YamlValue& path);
std::vector<BundleDescription> parseLigaments(const std::vector<YamlValue>& items);
std::vector<MuscleDescription> parseMuscles(const std::vector<YamlValue>& items);
// With a shared wrap for muscles without their own `wrap` key (`quadriceps` resolves to the quadriceps' cylinder).
std::vector<MuscleDescription> parseMuscles(const std::vector<YamlValue>& items, const QuadricepsLoad& quadriceps,
                                            const std::optional<FemoralWrapCylinder>& shared_wrap);
// The muscles section: a sequence of muscles, or a mapping {wrap, line_of_action, bundles}; needs model.quadriceps
// parsed first. Fills model.muscles, model.muscle_line_of_action and model.muscle_force_law.
void parseMuscleSection(const YamlValue& section, ModelDescription& model);
QuadricepsLoad parseQuadriceps(YamlMap quadriceps);

// pf_contact's `separator:` mapping (engine/ModelFileSeparator.cpp): law, sphere and points (inline, a CSV file
// relative to the model file, or generated from the femoral component).
CartilageSeparatorModel parseSeparator(YamlMap separator, const Context& ctx);
// Reads separator points from a CSV file: header x_mm,y_mm,z_mm,nx,ny,nz, '#' comments; InputError names the file,
// the line and the column of a bad value.
std::vector<SeparatorPoint> readSeparatorPointsCsv(const std::string& path);
// A `landmarks:` mapping with optional `femur`, `tibia`, `patella` maps of name: [x, y, z] (mm, that body's
// frame), merged into the model's landmarks (a name already there is replaced). For files that add landmarks to an
// imported model (engine/ModelLoader.h).
void parseLandmarkSection(YamlMap landmarks, ModelDescription& model);
// The top-level `mpfl_graft:` section (engine/ModelFileMpfl.cpp).
MpflGraftDescription parseMpflGraft(YamlMap graft);

}  // namespace trochlea::modelfile
