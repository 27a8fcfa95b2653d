#include "engine/ModelLoader.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "engine/Error.h"
#include "engine/ModelFile.h"
#include "engine/ModelFileSections.h"
#include "engine/OsimImport.h"
#include "engine/YamlReader.h"

namespace fs = std::filesystem;

namespace trochlea {

namespace {

std::string lowerExtension(const std::string& path) {
    std::string e = fs::path(path).extension().string();
    std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
    return e;
}

ModelDescription loadOsimMapping(const std::string& path, const YAML::Node& root) {
    YamlMap doc = YamlMap::document(root, path);
    YamlMap o = doc.map("opensim");
    std::optional<YamlMap> landmarks = doc.optionalMap("landmarks");
    std::optional<YamlMap> graft = doc.optionalMap("mpfl_graft");
    std::optional<YamlMap> pfContact = doc.optionalMap("pf_contact");
    doc.finish();
    OsimMapping m;
    const YamlValue model = o.at("model", "the .osim model file, relative to this file");
    m.femur_body = o.optional<std::string>("femur_body").value_or(m.femur_body);
    m.tibia_body = o.optional<std::string>("tibia_body").value_or(m.tibia_body);
    m.patella_body = o.optional<std::string>("patella_body").value_or(m.patella_body);
    m.knee_flexion = o.optional<std::string>("knee_flexion").value_or(m.knee_flexion);
    m.quadriceps_muscle = o.optional<std::string>("quadriceps_muscle").value_or(m.quadriceps_muscle);
    m.quadriceps_force_N = o.number("quadriceps_force_N", "N", NumberRange::nonNegative(), m.quadriceps_force_N);
    o.finish();
    fs::path osim(model.text());
    if (osim.is_relative()) osim = fs::path(path).parent_path() / osim;
    if (!fs::is_regular_file(osim)) model.fail("model file '" + osim.string() + "' does not exist");
    ModelDescription desc = importOsimModel(osim.string(), m);
    if (landmarks) modelfile::parseLandmarkSection(*landmarks, desc);
    if (graft) desc.mpfl_graft = modelfile::parseMpflGraft(*graft);
    if (pfContact)
        desc.pf_contact = modelfile::parsePfContactSection(
            *pfContact, modelfile::Context{fs::path(path).parent_path().string()}, desc.pf_contact);
    return desc;
}

}  // namespace

ModelDescription loadAnyModel(const std::string& path) {
    if (lowerExtension(path) == ".osim") return importOsimModel(path);
    std::ifstream in(path, std::ios::binary);
    if (in) {
        std::ostringstream s;
        s << in.rdbuf();
        const YAML::Node root = parseYamlText(s.str(), path);
        if (root.IsMap() && root["opensim"]) return loadOsimMapping(path, root);
    }
    return loadModelFile(path);
}

}  // namespace trochlea
