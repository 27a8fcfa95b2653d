// YamlReader: typed getters on small inline YAML, with file, 1-based line and dotted key in every message.
#include <gtest/gtest.h>

#include <limits>

#include "engine/YamlReader.h"

namespace trochlea {
namespace {

YamlMap doc(const std::string& text) { return YamlMap::document(parseYamlText(text, "s.yaml"), "s.yaml"); }

template <class F>
std::string errorOf(F&& f) {
    try {
        f();
    } catch (const InputError& e) {
        return e.what();
    }
    return "<no error>";
}

TEST(NumberRange, DescribesAndChecksBounds) {
    EXPECT_EQ(NumberRange::finite().describe(), "");
    EXPECT_EQ(NumberRange::positive().describe(), "> 0");
    EXPECT_EQ(NumberRange::nonNegative().describe(), ">= 0");
    EXPECT_EQ(NumberRange::inHalfOpen(0, 0.5).describe(), "in [0, 0.5)");
    EXPECT_EQ(NumberRange::inRange(-90, 90).describe(), "in [-90, 90]");
    EXPECT_FALSE(NumberRange::positive().contains(0));
    EXPECT_TRUE(NumberRange::nonNegative().contains(0));
    EXPECT_FALSE(NumberRange::inHalfOpen(0, 0.5).contains(0.5));
    EXPECT_TRUE(NumberRange::inRange(-90, 90).contains(90));
    EXPECT_FALSE(NumberRange::finite().contains(std::numeric_limits<double>::quiet_NaN()));
}

TEST(YamlReader, NumbersIntegersBooleansAndTexts) {
    YamlMap m = doc("a: +1.5\nb: -2e-3\nc: 12\nd: true\ne: hello\nf: 0x10\ng: 3.0\n");
    EXPECT_DOUBLE_EQ(m.require<double>("a"), 1.5);
    EXPECT_DOUBLE_EQ(m.number("b", "mm", NumberRange::finite()), -2e-3);
    EXPECT_EQ(m.integer("c", NumberRange::positive(), 0), 12);
    EXPECT_TRUE(m.require<bool>("d"));
    EXPECT_EQ(m.require<std::string>("e"), "hello");
    EXPECT_EQ(errorOf([&] { m.require<double>("f", "mm"); }),
              "s.yaml:6: key 'f': expected a number in mm, got '0x10'");
    EXPECT_EQ(errorOf([&] { m.integer("g", NumberRange::finite(), 0); }),
              "s.yaml:7: key 'g': expected an integer, got '3.0'");
    EXPECT_EQ(errorOf([&] { m.require<bool>("c"); }), "s.yaml:3: key 'c': expected true or false, got '12'");
    EXPECT_EQ(m.optional<double>("missing"), std::nullopt);
    EXPECT_DOUBLE_EQ(m.number("missing2", "", NumberRange::positive(), 7), 7);
    EXPECT_NO_THROW(m.finish());
}

TEST(YamlReader, NestedKeysSequencesAndLines) {
    YamlMap m = doc("# comment\nouter:\n  list:\n    - {p: [1, 2, 3]}\n    - {p: [1, 2, x]}\n");
    YamlMap outer = m.map("outer");
    const auto items = outer.sequence("list", 1);
    ASSERT_EQ(items.size(), 2u);
    YamlMap first = items[0].map();
    const SimTK::Vec3 p = first.vec3("p", "mm");
    EXPECT_EQ(p, SimTK::Vec3(1, 2, 3));
    YamlMap second = items[1].map();
    EXPECT_EQ(errorOf([&] { second.vec3("p", "mm"); }),
              "s.yaml:5: key 'outer.list[1].p[2]': expected a number in mm, got 'x'");
    EXPECT_EQ(errorOf([&] { outer.sequence("list", 3); }),
              "s.yaml:3: key 'outer.list': expected a sequence of at least 3 items, got a sequence of 2 items");
    EXPECT_EQ(errorOf([&] { outer.map("list"); }),
              "s.yaml:3: key 'outer.list': expected a mapping of keys, got a sequence of 2 items");
}

TEST(YamlReader, FoundTextStaysOnOneShortLine) {
    YamlMap m = doc("a: |\n  line one\n  line two\nb: " + std::string(100, 'x') + "\n");
    EXPECT_EQ(errorOf([&] { m.require<double>("a"); }),
              "s.yaml:1: key 'a': expected a number, got the string 'line one\\nline two\\n'");
    EXPECT_EQ(errorOf([&] { m.require<double>("b"); }),
              "s.yaml:4: key 'b': expected a number, got '" + std::string(57, 'x') + "...'");
}

TEST(YamlReader, FinishListsAllowedKeysInAskedOrder) {
    YamlMap m = doc("x: 1\nz: 2\ny: 3\n");
    m.number("x", "", NumberRange::finite());
    m.has("y");
    m.find("w");
    EXPECT_EQ(errorOf([&] { m.finish(); }), "s.yaml:2: key 'z': unknown key; allowed at the top level: x, y, w");
}

TEST(YamlReader, ChoicesAndExclusiveKeys) {
    YamlMap m = doc("kind: box\na: 1\nb: 2\n");
    EXPECT_EQ(errorOf([&] {
                  m.choice("kind", {"sphere", "cylinder"});
              }),
              "s.yaml:1: key 'kind': expected one of sphere, cylinder, got 'box'");
    EXPECT_EQ(errorOf([&] {
                  m.exactlyOne({"a", "b"});
              }),
              "s.yaml:3: key 'b': give only one of a, b, not both a and b");
    EXPECT_EQ(m.atMostOne({"c", "d"}), "");
    EXPECT_EQ(errorOf([&] { m.exactlyOne({"c", "d"}); }), "s.yaml:1: expected exactly one of 'c', 'd', got none");
}

TEST(YamlReader, SyntaxErrorsAndNonMappings) {
    EXPECT_EQ(errorOf([] { parseYamlText("a: [1, 2\nb: 3\n", "s.yaml"); }),
              "s.yaml:2: YAML syntax error: end of sequence flow not found");
    EXPECT_EQ(errorOf([] { doc("- 1\n- 2\n"); }),
              "s.yaml:1: expected a mapping of keys, got a sequence of 2 items");
    EXPECT_EQ(errorOf([] { doc("? [1, 2]\n: 3\n"); }),
              "s.yaml:1: expected text keys, got a key that is a sequence of 2 items");
    YamlMap m = doc("a:\n");
    EXPECT_EQ(errorOf([&] { m.require<double>("a", "N"); }),
              "s.yaml:1: key 'a': expected a number in N, got nothing");
}

// yaml-cpp 0.7's LoadAll loops without end (allocating until out of memory) on a stream whose document starts with
// a ','; the reader must answer with a located error instead. Each input below hung before the guard.
TEST(YamlReader, StrayCommaAtADocumentStartIsAnErrorNotAHang) {
    EXPECT_EQ(errorOf([] { parseYamlText(",\nb\n", "s.yaml"); }),
              "s.yaml:1: YAML syntax error at column 1: unexpected ',' where a document's content should start");
    EXPECT_EQ(errorOf([] { parseYamlText("# comment\n# another\n,ame: knee\nside: right\n", "s.yaml"); }),
              "s.yaml:3: YAML syntax error at column 1: unexpected ',' where a document's content should start");
    // Well-formed streams are untouched: one document parses, two are still counted.
    EXPECT_NO_THROW(parseYamlText("a: 1\nb: [1, 2]\n", "s.yaml"));
    EXPECT_EQ(errorOf([] { parseYamlText("a: 1\n---\nb: 2\n", "s.yaml"); }),
              "s.yaml:3: expected one YAML document, found 2");
}

}  // namespace
}  // namespace trochlea
