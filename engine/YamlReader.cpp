#include "engine/YamlReader.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <sstream>

#include <yaml-cpp/eventhandler.h>

namespace trochlea {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string formatNumber(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
}

std::string joinList(const std::vector<std::string>& items, const std::string& sep = ", ") {
    std::string s;
    for (std::size_t i = 0; i < items.size(); ++i) s += (i ? sep : "") + items[i];
    return s;
}

// A scalar the user quoted ("5", '5') is a string, never a number or a boolean.
bool isQuoted(const YAML::Node& n) { return n.Tag() == "!"; }

std::string lower(std::string s) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

// YAML's and C's spellings of NaN and infinity, with an optional sign.
bool isNonFiniteSpelling(const std::string& s) {
    std::string t = lower(s);
    if (!t.empty() && (t[0] == '+' || t[0] == '-')) t.erase(0, 1);
    return t == ".nan" || t == ".inf" || t == "nan" || t == "inf" || t == "infinity";
}

// Strict parse of a whole string as a finite double; nullopt when it is not one.
std::optional<double> parseFinite(const std::string& s) {
    if (s.empty() || isNonFiniteSpelling(s)) return std::nullopt;
    const char* b = s.data();
    const char* e = s.data() + s.size();
    if (*b == '+') {
        ++b;  // YAML allows an explicit plus sign; from_chars does not
        if (b == e || *b == '+' || *b == '-') return std::nullopt;
    }
    double v = 0;
    const auto r = std::from_chars(b, e, v, std::chars_format::general);
    if (r.ec != std::errc() || r.ptr != e || !std::isfinite(v)) return std::nullopt;
    return v;
}

// Counts the documents of a YAML stream and notes where each starts. yaml-cpp 0.7's LoadAll never returns when a
// document cannot consume its first token (a stream starting with ',': jbeder/yaml-cpp issue 1040, fixed upstream
// by pull request 1319): the parser then reports document after document at the same place. This scan stops at the
// first document that starts where the previous one did.
class DocumentScan : public YAML::EventHandler {
public:
    std::vector<YAML::Mark> starts;
    void OnDocumentStart(const YAML::Mark& mark) override { starts.push_back(mark); }
    void OnDocumentEnd() override {}
    void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
    void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
    void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
    void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
    void OnSequenceEnd() override {}
    void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
    void OnMapEnd() override {}
    bool stalled() const { return starts.size() >= 2 && starts.back().pos == starts[starts.size() - 2].pos; }
};

// Throws InputError (file, line) where yaml-cpp would loop forever; YAML exceptions propagate to the caller.
void rejectStallingStream(const std::string& text, const std::string& file) {
    std::istringstream in(text);
    YAML::Parser parser(in);
    DocumentScan scan;
    while (parser.HandleNextDocument(scan)) {
        if (!scan.stalled()) continue;
        const YAML::Mark& m = scan.starts.back();
        const std::size_t pos = static_cast<std::size_t>(std::max(0, m.pos));
        const std::string found = pos < text.size() ? std::string("'") + text[pos] + "'" : "the end of the file";
        throw InputError(file, m.line + 1, "",
                         "YAML syntax error at column " + std::to_string(m.column + 1) + ": unexpected " + found +
                             " where a document's content should start");
    }
}

int lineOf(const YAML::Node& n, int fallback) {
    const YAML::Mark m = n.Mark();
    return m.is_null() || m.line < 0 ? fallback : m.line + 1;
}

}  // namespace

// ---- parsing -------------------------------------------------------------------------------------------------

YAML::Node parseYamlText(const std::string& text, const std::string& file) {
    std::vector<YAML::Node> docs;
    try {
        rejectStallingStream(text, file);
        docs = YAML::LoadAll(text);
    } catch (const YAML::Exception& e) {
        const int line = e.mark.is_null() || e.mark.line < 0 ? 0 : e.mark.line + 1;
        throw InputError(file, line, "", "YAML syntax error: " + e.msg);
    }
    if (docs.size() > 1)
        throw InputError(file, lineOf(docs[1], 0), "",
                         "expected one YAML document, found " + std::to_string(docs.size()));
    return docs.empty() ? YAML::Node() : docs.front();
}

// ---- NumberRange ---------------------------------------------------------------------------------------------

NumberRange::NumberRange(double lo, bool lo_open, double hi, bool hi_open)
    : lo_(lo), hi_(hi), lo_open_(lo_open), hi_open_(hi_open) {}

NumberRange NumberRange::finite() { return {-kInf, true, kInf, true}; }
NumberRange NumberRange::positive() { return {0, true, kInf, true}; }
NumberRange NumberRange::nonNegative() { return {0, false, kInf, true}; }
NumberRange NumberRange::greaterThan(double a) { return {a, true, kInf, true}; }
NumberRange NumberRange::atLeast(double a) { return {a, false, kInf, true}; }
NumberRange NumberRange::inRange(double a, double b) { return {a, false, b, false}; }
NumberRange NumberRange::inHalfOpen(double a, double b) { return {a, false, b, true}; }

bool NumberRange::contains(double v) const {
    if (!std::isfinite(v)) return false;
    const bool above = lo_open_ ? v > lo_ : v >= lo_;
    const bool below = hi_open_ ? v < hi_ : v <= hi_;
    return above && below;
}

std::string NumberRange::describe() const {
    const bool has_lo = lo_ > -kInf, has_hi = hi_ < kInf;
    if (!has_lo && !has_hi) return "";
    if (!has_hi) return std::string(lo_open_ ? "> " : ">= ") + formatNumber(lo_);
    if (!has_lo) return std::string(hi_open_ ? "< " : "<= ") + formatNumber(hi_);
    return std::string("in ") + (lo_open_ ? "(" : "[") + formatNumber(lo_) + ", " + formatNumber(hi_) +
           (hi_open_ ? ")" : "]");
}

// ---- expected phrases ----------------------------------------------------------------------------------------

namespace {
std::string numberPhrase(const std::string& unit, const NumberRange& range, bool finite_word = false) {
    std::string s = finite_word ? "a finite number" : "a number";
    const std::string r = range.describe();
    if (!r.empty()) s += " " + r;
    if (!unit.empty()) s += " in " + unit;
    return s;
}
std::string vecPhrase(const std::string& unit) {
    return "[x, y, z]: three numbers" + (unit.empty() ? std::string() : " in " + unit);
}
}  // namespace

template <>
std::string expectedPhrase<double>(const std::string& what) {
    return numberPhrase(what, NumberRange::finite());
}
template <>
std::string expectedPhrase<int>(const std::string&) {
    return "an integer";
}
template <>
std::string expectedPhrase<bool>(const std::string&) {
    return "true or false";
}
template <>
std::string expectedPhrase<std::string>(const std::string& what) {
    return what.empty() ? "a text" : what;
}
template <>
std::string expectedPhrase<SimTK::Vec3>(const std::string& what) {
    return vecPhrase(what);
}

// ---- YamlValue -----------------------------------------------------------------------------------------------

YamlValue::YamlValue(const YAML::Node& node, std::string file, std::string key, int line)
    : node_(node), file_(std::move(file)), key_(std::move(key)), line_(line) {}

void YamlValue::fail(const std::string& message) const { throw InputError(file_, line_, key_, message); }

std::string YamlValue::found() const {
    if (!node_.IsDefined() || node_.IsNull()) return "nothing";
    if (node_.IsMap()) return "a mapping";
    if (node_.IsSequence()) {
        const std::size_t n = node_.size();
        return "a sequence of " + std::to_string(n) + (n == 1 ? " item" : " items");
    }
    // Keep the message on one line and short: escape line breaks, cut long texts.
    std::string shown;
    for (char c : node_.Scalar()) shown += c == '\n' ? std::string("\\n") : std::string(1, c);
    if (shown.size() > 60) shown = shown.substr(0, 57) + "...";
    return (isQuoted(node_) ? "the string '" : "'") + shown + "'";
}

double YamlValue::number(const std::string& unit, const NumberRange& range) const {
    if (!node_.IsScalar() || isQuoted(node_)) fail("expected " + numberPhrase(unit, range) + ", got " + found());
    const std::string& s = node_.Scalar();
    if (isNonFiniteSpelling(s)) fail("expected " + numberPhrase(unit, range, true) + ", got " + found());
    const auto v = parseFinite(s);
    if (!v) fail("expected " + numberPhrase(unit, range) + ", got " + found());
    if (!range.contains(*v)) fail("expected " + numberPhrase(unit, range) + ", got " + found());
    return *v;
}

int YamlValue::integer(const NumberRange& range) const {
    const std::string phrase = "an integer" + (range.describe().empty() ? "" : " " + range.describe());
    if (!node_.IsScalar() || isQuoted(node_)) fail("expected " + phrase + ", got " + found());
    std::string s = node_.Scalar();
    if (!s.empty() && s[0] == '+') s.erase(0, 1);
    long long v = 0;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size() || v < std::numeric_limits<int>::min() ||
        v > std::numeric_limits<int>::max() || !range.contains(static_cast<double>(v)))
        fail("expected " + phrase + ", got " + found());
    return static_cast<int>(v);
}

bool YamlValue::boolean() const {
    if (node_.IsScalar() && !isQuoted(node_)) {
        const std::string& s = node_.Scalar();
        if (s == "true" || s == "True" || s == "TRUE") return true;
        if (s == "false" || s == "False" || s == "FALSE") return false;
    }
    fail("expected true or false, got " + found());
}

std::string YamlValue::text() const {
    if (!node_.IsScalar() || node_.Scalar().empty()) fail("expected a text, got " + found());
    return node_.Scalar();
}

SimTK::Vec3 YamlValue::vec3(const std::string& unit) const {
    if (!node_.IsSequence() || node_.size() != 3) fail("expected " + vecPhrase(unit) + ", got " + found());
    SimTK::Vec3 v;
    const auto items = sequence();
    for (int i = 0; i < 3; ++i) v[i] = items[i].number(unit);
    return v;
}

std::string YamlValue::choice(const std::vector<std::string>& allowed) const {
    const std::string expected = "one of " + joinList(allowed, ", ");
    if (!node_.IsScalar() || isQuoted(node_)) fail("expected " + expected + ", got " + found());
    if (std::find(allowed.begin(), allowed.end(), node_.Scalar()) == allowed.end())
        fail("expected " + expected + ", got " + found());
    return node_.Scalar();
}

std::vector<YamlValue> YamlValue::sequence(std::size_t min_items) const {
    const std::string expected =
        min_items > 0 ? "a sequence of at least " + std::to_string(min_items) + " items" : "a sequence";
    if (!node_.IsSequence() || node_.size() < min_items) fail("expected " + expected + ", got " + found());
    std::vector<YamlValue> items;
    items.reserve(node_.size());
    std::size_t i = 0;
    for (const auto& item : node_) {
        items.emplace_back(item, file_, key_ + "[" + std::to_string(i) + "]", lineOf(item, line_));
        ++i;
    }
    return items;
}

YamlMap YamlValue::map() const { return YamlMap(*this); }

template <>
double YamlValue::as<double>(const std::string& what) const {
    return number(what);
}
template <>
int YamlValue::as<int>(const std::string&) const {
    return integer();
}
template <>
bool YamlValue::as<bool>(const std::string&) const {
    return boolean();
}
template <>
std::string YamlValue::as<std::string>(const std::string&) const {
    return text();
}
template <>
SimTK::Vec3 YamlValue::as<SimTK::Vec3>(const std::string& what) const {
    return vec3(what);
}

// ---- YamlMap -------------------------------------------------------------------------------------------------

YamlMap::YamlMap(const YamlValue& value) : self_(value) {
    if (!value.node().IsMap()) value.fail("expected a mapping of keys, got " + value.found());
    for (auto it = value.node().begin(); it != value.node().end(); ++it) {
        const int line = lineOf(it->first, value.line());
        if (!it->first.IsScalar())
            throw InputError(value.file(), line, value.key(),
                             "expected text keys, got a key that is " + YamlValue(it->first, "", "", 0).found());
        const std::string k = it->first.Scalar();
        if (entry(k)) throw InputError(value.file(), line, childKey(k), "duplicate key");
        entries_.push_back({k, line, it->second});
    }
}

YamlMap YamlMap::document(const YAML::Node& root, const std::string& file) {
    return YamlMap(YamlValue(root, file, "", lineOf(root, 1)));
}

std::string YamlMap::childKey(const std::string& key) const {
    return self_.key().empty() ? key : self_.key() + "." + key;
}

const YamlMap::Entry* YamlMap::entry(const std::string& key) const {
    for (const auto& e : entries_)
        if (e.key == key) return &e;
    return nullptr;
}

void YamlMap::allow(const std::string& key) {
    if (std::find(allowed_.begin(), allowed_.end(), key) == allowed_.end()) allowed_.push_back(key);
}

bool YamlMap::has(const std::string& key) {
    allow(key);
    return entry(key) != nullptr;
}

std::optional<YamlValue> YamlMap::find(const std::string& key) {
    allow(key);
    const Entry* e = entry(key);
    if (!e) return std::nullopt;
    return YamlValue(e->value, file(), childKey(key), e->line);
}

YamlValue YamlMap::at(const std::string& key, const std::string& expected) {
    auto v = find(key);
    if (!v) throw InputError(file(), line(), childKey(key), "missing required key (expected " + expected + ")");
    return *v;
}

double YamlMap::number(const std::string& key, const std::string& unit, const NumberRange& range) {
    return at(key, numberPhrase(unit, range)).number(unit, range);
}

double YamlMap::number(const std::string& key, const std::string& unit, const NumberRange& range,
                       double fallback) {
    const auto v = find(key);
    return v ? v->number(unit, range) : fallback;
}

int YamlMap::integer(const std::string& key, const NumberRange& range, int fallback) {
    const auto v = find(key);
    return v ? v->integer(range) : fallback;
}

SimTK::Vec3 YamlMap::vec3(const std::string& key, const std::string& unit) {
    return at(key, vecPhrase(unit)).vec3(unit);
}

SimTK::Vec3 YamlMap::vec3(const std::string& key, const std::string& unit, const SimTK::Vec3& fallback) {
    const auto v = find(key);
    return v ? v->vec3(unit) : fallback;
}

std::string YamlMap::choice(const std::string& key, const std::vector<std::string>& allowed) {
    return at(key, "one of " + joinList(allowed)).choice(allowed);
}

YamlMap YamlMap::map(const std::string& key) { return at(key, "a mapping of keys").map(); }

std::optional<YamlMap> YamlMap::optionalMap(const std::string& key) {
    const auto v = find(key);
    if (!v) return std::nullopt;
    return v->map();
}

std::vector<YamlValue> YamlMap::sequence(const std::string& key, std::size_t min_items) {
    return at(key, min_items ? "a sequence of at least " + std::to_string(min_items) + " items" : "a sequence")
        .sequence(min_items);
}

std::string YamlMap::atMostOne(const std::vector<std::string>& keys) {
    std::vector<std::string> present;
    for (const auto& k : keys)
        if (has(k)) present.push_back(k);
    if (present.size() > 1) {
        const Entry* second = entry(present[1]);
        throw InputError(
            file(), second->line, childKey(present[1]),
            "give only one of " + joinList(keys, ", ") + ", not both " + present[0] + " and " + present[1]);
    }
    return present.empty() ? std::string() : present.front();
}

std::string YamlMap::exactlyOne(const std::vector<std::string>& keys) {
    const std::string k = atMostOne(keys);
    if (k.empty()) {
        std::vector<std::string> full;
        for (const auto& key : keys) full.push_back("'" + childKey(key) + "'");
        throw InputError(file(), line(), key(), "expected exactly one of " + joinList(full, ", ") + ", got none");
    }
    return k;
}

void YamlMap::forbid(const std::string& key, const std::string& reason) {
    allow(key);
    if (const Entry* e = entry(key)) throw InputError(file(), e->line, childKey(key), "not allowed: " + reason);
}

std::vector<std::pair<std::string, YamlValue>> YamlMap::entries() {
    std::vector<std::pair<std::string, YamlValue>> out;
    for (const auto& e : entries_) {
        allow(e.key);
        out.emplace_back(e.key, YamlValue(e.value, file(), childKey(e.key), e.line));
    }
    return out;
}

void YamlMap::finish() const {
    for (const auto& e : entries_) {
        if (std::find(allowed_.begin(), allowed_.end(), e.key) != allowed_.end()) continue;
        const std::string where = key().empty() ? "at the top level" : "in '" + key() + "'";
        throw InputError(file(), e.line, childKey(e.key),
                         "unknown key; allowed " + where + ": " +
                             (allowed_.empty() ? std::string("none") : joinList(allowed_)));
    }
}

}  // namespace trochlea
