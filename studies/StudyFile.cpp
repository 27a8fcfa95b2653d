#include "studies/StudyFile.h"

#include "engine/Error.h"
#include "engine/ModelFile.h"
#include "engine/YamlReader.h"
#include "knee/Activity.h"
#include "knee/KneeModel.h"
#include "knee/KneeRecorder.h"
#include "studies/ParameterPath.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

namespace fs = std::filesystem;

namespace trochlea {

namespace {

// A setting before its label is known: `suffix` is "+2" or "=80".
struct Draft {
    std::string path, suffix;
    YAML::Node value;
    std::string file, key;
    int line = 0;
    std::vector<std::string> also_paths;  // a linked factor (`paths`): the same value set at these too
    std::string name;                     // the linked factor's label stem (its `name`)
    bool in_case_name = true;             // false: a named case's further settings (the name says it once)
};
using Combination = std::vector<Draft>;

std::string readText(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

std::string sanitize(const std::string& s) {
    std::string out;
    for (const char c : s) {
        const bool ok = std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '+' || c == '-' || c == '_';
        out += ok ? c : '_';
    }
    return out;
}

std::string valueText(const YAML::Node& n, const std::string& sep) {
    if (n.IsScalar()) return n.Scalar();
    if (n.IsSequence()) {
        std::string s;
        for (std::size_t i = 0; i < n.size(); ++i) s += (i ? sep : "") + valueText(n[i], sep);
        return sep == "_" ? s : "[" + s + "]";
    }
    return emitYaml(n);
}

// The path is a known parameter of the base model (its parent, when `may_be_new`).
std::string checkedPath(const YamlValue& v, const YAML::Node& base, bool may_be_new) {
    const std::string path = v.text();
    try {
        if (may_be_new) {
            YAML::Node copy = YAML::Clone(base);
            setParameter(copy, path, YAML::Node(0));
        } else {
            findParameter(base, path);
        }
    } catch (const std::invalid_argument& e) {
        v.fail(std::string("not a parameter of the base model: ") + e.what());
    }
    return path;
}

double baseNumber(const YamlValue& path_value, const YAML::Node& base, const std::string& path) {
    const YAML::Node n = findParameter(base, path);
    if (n.IsScalar() && n.Tag() != "!") {
        const std::string& s = n.Scalar();
        char* end = nullptr;
        const double v = std::strtod(s.c_str(), &end);
        if (!s.empty() && end == s.c_str() + s.size() && std::isfinite(v)) return v;
    }
    path_value.fail("an offset needs a number in the base model, but '" + path + "' is " +
                    (n.IsScalar() ? "'" + n.Scalar() + "'" : std::string("not a single number")));
}

Draft offsetDraft(const std::string& path, double base, const YamlValue& at) {
    const double offset = at.number();
    Draft d{path, (offset < 0 ? "-" : "+") + shortestNumberText(std::abs(offset)),
            YAML::Node(shortestNumberText(base + offset)), at.file(), at.key(), at.line(), {}, "", true};
    return d;
}

Draft valueDraft(const std::string& path, const YamlValue& at) {
    if (at.node().IsMap() || !at.node().IsDefined() || at.node().IsNull())
        at.fail("expected a model-file value (a number, text or [x, y, z]), got " + at.found());
    return Draft{path, "=" + sanitize(valueText(at.node(), "_")), YAML::Clone(at.node()), at.file(), at.key(),
                 at.line(), {}, "", true};
}

// A linked factor: `paths` (>= 2, distinct) all set to each of `values`, labelled by `name`.
std::vector<Draft> parseLinkedFactor(YamlMap& f) {
    const std::string name = sanitize(f.require<std::string>("name"));
    if (name.empty()) f.at("name", "a label").fail("expected a non-empty label");
    std::vector<std::string> paths;
    for (const YamlValue& pv : f.sequence("paths", 2)) {
        std::string p = pv.text();
        if (std::find(paths.begin(), paths.end(), p) != paths.end()) pv.fail("'" + p + "' is listed twice");
        paths.push_back(std::move(p));
    }
    std::vector<Draft> drafts;
    for (const YamlValue& item : f.sequence("values", 1)) {
        Draft d = valueDraft(paths.front(), item);
        d.also_paths.assign(paths.begin() + 1, paths.end());
        d.name = name;
        drafts.push_back(std::move(d));
    }
    return drafts;
}

// A factor: path and exactly one of delta (-d, +d), offsets [...] (from the base value) or values [...]; or a
// linked factor: paths, name and values.
std::vector<Draft> parseFactor(const YamlValue& v, const YAML::Node& base) {
    YamlMap f(v);
    if (f.exactlyOne({"path", "paths"}) == "paths") {
        f.forbid("delta", "a factor with 'paths' takes 'values' only");
        f.forbid("offsets", "a factor with 'paths' takes 'values' only");
        for (const YamlValue& pv : f.sequence("paths", 2)) checkedPath(pv, base, true);
        std::vector<Draft> drafts = parseLinkedFactor(f);
        f.finish();
        return drafts;
    }
    const std::string kind = f.exactlyOne({"delta", "offsets", "values"});
    const YamlValue pv = f.at("path", "a model parameter path");
    const std::string path = checkedPath(pv, base, kind == "values");
    std::vector<Draft> drafts;
    if (kind == "values") {
        for (const YamlValue& item : f.sequence("values", 1)) drafts.push_back(valueDraft(path, item));
    } else {
        const double b = baseNumber(pv, base, path);
        if (kind == "delta") {
            const YamlValue dv = f.at("delta", "a number > 0");
            const double d = dv.number("", NumberRange::positive());
            YAML::Node minus(-d), plus(d);
            drafts.push_back(offsetDraft(path, b, YamlValue(minus, dv.file(), dv.key(), dv.line())));
            drafts.push_back(offsetDraft(path, b, dv));
        } else {
            for (const YamlValue& item : f.sequence("offsets", 1)) drafts.push_back(offsetDraft(path, b, item));
        }
    }
    f.finish();
    return drafts;
}

// A held setting: path and exactly one of offset or value.
Draft parseHold(const YamlValue& v, const YAML::Node& base) {
    YamlMap h(v);
    const std::string kind = h.exactlyOne({"offset", "value"});
    const YamlValue pv = h.at("path", "a model parameter path");
    const std::string path = checkedPath(pv, base, kind == "value");
    const Draft d = kind == "value" ? valueDraft(path, h.at("value", "a value"))
                                    : offsetDraft(path, baseNumber(pv, base, path), h.at("offset", "a number"));
    h.finish();
    return d;
}

// A named case: `name` and `set`, a mapping of parameter paths to model-file values, all in that one case.
Combination parseNamedCase(const YamlValue& v, const YAML::Node& base) {
    YamlMap m(v);
    const std::string name = sanitize(m.require<std::string>("name"));
    if (name.empty()) m.at("name", "a label").fail("expected a non-empty case name");
    YamlMap set = m.map("set");
    Combination c;
    for (const auto& [path, value] : set.entries()) {
        try {
            YAML::Node copy = YAML::Clone(base);
            setParameter(copy, path, YAML::Node(0));
        } catch (const std::invalid_argument& e) {
            value.fail(std::string("not a parameter of the base model: ") + e.what());
        }
        Draft d = valueDraft(path, value);
        d.name = name;
        d.suffix = "";
        d.in_case_name = c.empty();
        c.push_back(std::move(d));
    }
    if (c.empty()) set.fail("expected at least one 'path: value' entry");
    m.finish();
    return c;
}

std::vector<Combination> parseVariation(const YamlValue& item, const YAML::Node& base) {
    YamlMap m(item);
    const std::string kind = m.exactlyOne({"ofat", "grid", "couple", "case"});
    std::vector<Combination> out;
    if (kind == "case") {
        out.push_back(parseNamedCase(m.at("case", "a named case: {name, set: {path: value, ...}}"), base));
    } else if (kind == "ofat") {
        for (const Draft& d : parseFactor(m.at("ofat", "a factor"), base)) out.push_back({d});
    } else if (kind == "grid") {
        out.push_back({});
        std::set<std::string> paths;
        for (const YamlValue& fv : m.sequence("grid", 2)) {
            const std::vector<Draft> settings = parseFactor(fv, base);
            if (!paths.insert(settings.front().path).second)
                fv.fail("'" + settings.front().path + "' is already a factor of this grid");
            std::vector<Combination> next;
            for (const Combination& c : out)
                for (const Draft& d : settings) {
                    next.push_back(c);
                    next.back().push_back(d);
                }
            out = std::move(next);
        }
    } else {
        YamlMap c = m.map("couple");
        const Draft hold = parseHold(c.at("hold", "a held setting"), base);
        for (const YamlValue& fv : c.sequence("vary", 1)) {
            const std::vector<Draft> settings = parseFactor(fv, base);
            if (settings.front().path == hold.path) fv.fail("'" + hold.path + "' is the held parameter");
            for (const Draft& d : settings) out.push_back({hold, d});
        }
        c.finish();
    }
    m.finish();
    return out;
}

// Labels: the shortest tail of each path's steps that no other path of the study shares.
std::map<std::string, std::string> pathLabels(const std::set<std::string>& paths) {
    std::map<std::string, std::vector<std::string>> steps;
    for (const auto& p : paths) {
        for (std::string s : parameterPathSteps(p)) {
            if (s.front() == '[') s = s.substr(1, s.size() - 2);
            steps[p].push_back(s);
        }
    }
    const auto tail = [](const std::vector<std::string>& s, std::size_t k) {
        std::string t;
        for (std::size_t i = s.size() > k ? s.size() - k : 0; i < s.size(); ++i) t += (t.empty() ? "" : ".") + s[i];
        return t;
    };
    std::map<std::string, std::string> labels;
    for (const auto& [p, s] : steps) {
        for (std::size_t k = 1; k <= s.size(); ++k) {
            bool unique = true;
            for (const auto& [q, t] : steps)
                if (q != p && tail(t, k) == tail(s, k)) unique = false;
            if (unique || k == s.size()) {
                labels[p] = sanitize(tail(s, k));
                break;
            }
        }
    }
    return labels;
}

// "base.yaml:12: key 'a.b': msg" from the re-parsed text -> "key 'a.b': msg" (its lines are not the user's).
std::string withoutLocation(const std::string& message, const std::string& source) {
    if (message.compare(0, source.size() + 1, source + ":") != 0) return message;
    const std::size_t colon = message.find(": ", source.size() + 1);
    return colon == std::string::npos ? message : message.substr(colon + 2);
}

}  // namespace

std::vector<std::string> defaultStudyOutputs() {
    return {"pf_contact_total_N", "pf_contact_medial_N", "pf_contact_lateral_N", "patella_shift_mm",
            "patella_tilt_deg",   "patella_spin_deg",    "boi",                  "patellar_tendon_force_N"};
}

std::string StudyCase::describeSettings() const {
    if (settings.empty()) return "base model";
    std::string s;
    for (const auto& p : settings) s += (s.empty() ? "" : "; ") + p.path + " = " + valueText(p.value, ", ");
    return s;
}

Study loadStudyFile(const std::string& path) {
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) throw InputError(path, 0, "", "study file does not exist");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, 0, "", "cannot open the study file for reading");
    fs::path dir = fs::path(path).parent_path();
    if (dir.empty()) dir = ".";
    return parseStudy(readText(path), path, fs::absolute(dir, ec).lexically_normal().string());
}

Study parseStudy(const std::string& text, const std::string& file, const std::string& base_dir) {
    const YAML::Node root = parseYamlText(text, file);
    YamlMap top = YamlMap::document(root, file);
    Study study;
    study.file = file;
    study.name = top.require<std::string>("name");
    study.description = top.optional<std::string>("description").value_or("");

    const YamlValue bm = top.at("base_model", "a model file path, relative to the study file");
    const fs::path model_path = (fs::path(base_dir) / bm.text()).lexically_normal();
    std::error_code ec;
    if (!fs::is_regular_file(model_path, ec)) bm.fail("model file '" + model_path.string() + "' does not exist");
    study.base_model = model_path.string();
    const std::string model_dir = model_path.parent_path().string();
    YAML::Node base = parseYamlText(readText(study.base_model), study.base_model);
    parseModel(readText(study.base_model), study.base_model, model_dir);  // the base itself must be valid

    // The activity replaces the base model's; the model reader checks it again with the model's own rules.
    const YamlValue av = top.at("activity", "a mapping: type, flexion_deg {from, to, step}");
    {
        YamlMap a(av);
        study.activity = a.choice("type", activityNames());
        const bool sweep = study.activity == "sweep";
        YamlMap f = a.map("flexion_deg");
        const double from = f.number("from", "deg", NumberRange::inRange(-90, 180));
        const double to = f.number("to", "deg", NumberRange::inRange(-90, 180));
        if (sweep || f.has("step")) [[maybe_unused]] const double step = f.number("step", "deg", NumberRange::positive());
        if (sweep && !(to > from))
            f.fail("expected 'to' > 'from', got from " + shortestNumberText(from) + ", to " + shortestNumberText(to));
        if (!sweep && to == from) f.fail("expected 'to' other than 'from' (" + shortestNumberText(from) + ")");
        f.finish();
        // The activity's other settings are the model file's (docs/model-file.md); the model reader checks them.
        for (const char* key : {"tibia", "speed_deg_per_s", "sample_interval_s", "stop_on_lift_off", "integrator",
                                "accuracy"})
            a.find(key);
        a.finish();
                base["activity"] = YAML::Clone(av.node());
    }

    study.case_time_limit_s = top.number("case_time_limit_s", "s", NumberRange::positive(), 0.0);

    std::vector<YamlValue> output_values;
    if (const auto outs = top.find("outputs")) {
        output_values = outs->sequence(1);
        for (const YamlValue& o : output_values) study.outputs.push_back(o.text());
    } else {
        study.outputs = defaultStudyOutputs();
    }

    std::vector<Combination> combos{{}};
    for (const YamlValue& item : top.sequence("variations"))
        for (Combination& c : parseVariation(item, base)) combos.push_back(std::move(c));
    top.finish();

    std::set<std::string> paths;
    for (const auto& c : combos)
        for (const auto& d : c)
            if (d.name.empty()) paths.insert(d.path);
    const auto labels = pathLabels(paths);

    const auto parseCase = [&](const std::vector<ParameterSetting>& settings) {
        YAML::Node tree = YAML::Clone(base);
        for (const auto& s : settings) setParameter(tree, s.path, YAML::Clone(s.value));
        return parseModel(emitYaml(tree), study.base_model, model_dir);
    };
    std::set<std::string> names, checked;
    for (const Combination& c : combos) {
        StudyCase sc;
        for (const Draft& d : c) {
            const std::string label = (d.name.empty() ? labels.at(d.path) : d.name) + d.suffix;
            sc.settings.push_back({d.path, label, d.value, d.file, d.line, d.key});
            for (const auto& p : d.also_paths) sc.settings.push_back({p, label, d.value, d.file, d.line, d.key});
            if (d.in_case_name) sc.name += (sc.name.empty() ? "" : "__") + label;
        }
        if (sc.settings.empty()) sc.name = "nominal";
        if (!names.insert(sc.name).second) continue;  // the same case from two variations
        for (const auto& s : sc.settings) {
            if (sc.settings.size() > 1 && s.label == sc.name) continue;  // a named case: checked as a whole
            if (!checked.insert(s.path + " " + s.label).second) continue;
            try {
                parseCase({s});
            } catch (const InputError& e) {
                throw InputError(s.file, s.line, s.key, "the model rejects " + s.path + " = " +
                                 valueText(s.value, ", ") + ": " + withoutLocation(e.what(), study.base_model));
            }
        }
        try {
            sc.model = parseCase(sc.settings);
        } catch (const InputError& e) {
            if (sc.settings.empty())
                throw InputError(av.file(), av.line(), av.key(),
                                 "the model rejects this activity: " + withoutLocation(e.what(), study.base_model));
            const auto& s = sc.settings.back();
            throw InputError(s.file, s.line, s.key, "case '" + sc.name + "': the model rejects " +
                             sc.describeSettings() + ": " + withoutLocation(e.what(), study.base_model));
        }
        sc.model.source_file = study.base_model;
        study.cases.push_back(std::move(sc));
    }
    study.sweep = study.cases.front().model.sweep;  // as the model reader converted it
    {
        const auto act = makeActivity(study.activity, study.cases.front().model);
        study.axis_column = act->axisColumn();
        study.axis = act->axisValues();
    }
    if (!output_values.empty()) {  // the recorder's columns of the nominal knee
        KneeModel knee(study.cases.front().model);
        const std::vector<std::string> columns = KneeRecorder(knee).makeTable(study.activity).columns();
        for (const YamlValue& o : output_values)
            if (std::find(columns.begin(), columns.end(), o.text()) == columns.end())
                o.fail("not an output column of this model (e.g. pf_contact_total_N, patella_tilt_deg, "
                       "<bundle>_force_N)");
    }
    return study;
}

}  // namespace trochlea
