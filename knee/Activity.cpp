#include "knee/Activity.h"

#include "engine/Error.h"
#include "knee/PassiveFlexion.h"
#include "knee/QuasiStaticSweep.h"
#include "knee/SeatedExtension.h"
#include "knee/Squat.h"

#include <functional>
#include <map>

namespace trochlea {

namespace {
using Maker = std::function<std::unique_ptr<Activity>(const ModelDescription&)>;
const std::map<std::string, Maker>& registry() {
    static const std::map<std::string, Maker> r = {
        {"sweep", [](const ModelDescription& m) { return std::make_unique<QuasiStaticSweep>(m.sweep, m.activity.tibia_free); }},
        {"passive-flexion", [](const ModelDescription& m) { return std::make_unique<PassiveFlexion>(m); }},
        {"seated-extension", [](const ModelDescription& m) { return std::make_unique<SeatedExtension>(m); }},
        {"squat", [](const ModelDescription& m) { return std::make_unique<Squat>(m); }},
    };
    return r;
}
}  // namespace

std::vector<std::string> activityNames() {
    std::vector<std::string> names;
    for (const auto& [name, maker] : registry()) names.push_back(name);
    return names;
}

std::unique_ptr<Activity> makeActivity(const std::string& name, const ModelDescription& model) {
    const auto it = registry().find(name);
    if (it == registry().end()) {
        std::string known;
        for (const auto& n : activityNames()) known += (known.empty() ? "" : ", ") + n;
        throw InputError("unknown activity '" + name + "' (known: " + known + ")");
    }
    return it->second(model);
}

}  // namespace trochlea
