// Fuzz-style robustness of the model-file reader: truncated and mutated default files either parse or give an
// InputError, never another exception or a crash.
#include <random>

#include "ModelFileTestUtil.h"

namespace trochlea {
namespace {

// Counts outcomes; records a failure for anything other than success or InputError.
struct Outcomes {
    int parsed = 0, input_errors = 0;
    void run(const std::string& text, const std::string& what) {
        try {
            parseModel(text, "fuzz.yaml", test::defaultModelDir());
            ++parsed;
        } catch (const InputError& e) {
            ++input_errors;
            EXPECT_EQ(std::string(e.what()).rfind("fuzz.yaml", 0), 0u) << what << ": " << e.what();
        } catch (const std::exception& e) {
            ADD_FAILURE() << what << ": not an InputError: " << e.what();
        } catch (...) {
            ADD_FAILURE() << what << ": unknown exception";
        }
    }
};

TEST(ModelFileFuzz, TruncatedDefaultEitherParsesOrThrowsInputError) {
    const std::string text = test::defaultModelText();
    ASSERT_GT(text.size(), 1000u);
    std::mt19937 rng(20240611u);
    std::uniform_int_distribution<std::size_t> at(0, text.size());
    Outcomes out;
    for (int i = 0; i < 200; ++i) {
        const std::size_t n = at(rng);
        out.run(text.substr(0, n), "truncated at " + std::to_string(n));
    }
    EXPECT_EQ(out.parsed + out.input_errors, 200);
    EXPECT_GT(out.input_errors, 150);  // almost every truncation loses a required section
}

TEST(ModelFileFuzz, MutatedDefaultEitherParsesOrThrowsInputError) {
    const std::string text = test::defaultModelText();
    const std::string alphabet = "{}[]:,-#&*!|>'\"%@` \t\n0123456789.eE+xyz~";
    std::mt19937 rng(7u);
    std::uniform_int_distribution<std::size_t> at(0, text.size() - 1), pick(0, alphabet.size() - 1);
    Outcomes out;
    for (int i = 0; i < 300; ++i) {
        std::string t = text;
        const std::size_t n = at(rng);
        t[n] = alphabet[pick(rng)];
        out.run(t, "byte " + std::to_string(n) + " set to '" + std::string(1, t[n]) + "'");
    }
    EXPECT_EQ(out.parsed + out.input_errors, 300);
    EXPECT_GT(out.input_errors, 0);
}

// The single-byte mutation that once hung yaml-cpp 0.7 (LoadAll without end): a ',' replacing the first letter of
// the first key. It must be an InputError on that line.
TEST(ModelFileFuzz, CommaAtTheFirstKeyIsALocatedError) {
    std::string t = test::defaultModelText();
    const std::size_t at = t.find("\nname:");
    ASSERT_NE(at, std::string::npos);
    t[at + 1] = ',';
    const int line = test::lineOf(t, "\n,ame:") + 1;
    try {
        parseModel(t, "fuzz.yaml", test::defaultModelDir());
        ADD_FAILURE() << "parsed";
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()).rfind("fuzz.yaml:" + std::to_string(line) + ": YAML syntax error", 0), 0u)
            << e.what();
    }
}

TEST(ModelFileFuzz, MutatedMusclesSectionEitherParsesOrThrowsInputError) {
    const std::string text = test::defaultModelText();
    const std::size_t start = text.find("\nmuscles:");
    ASSERT_NE(start, std::string::npos);
    const std::string alphabet = "{}[]:,-#&*!|>'\"%@` \t\n0123456789.eE+xyz~";
    std::mt19937 rng(11u);
    std::uniform_int_distribution<std::size_t> at(start, text.size() - 1), pick(0, alphabet.size() - 1);
    Outcomes out;
    for (int i = 0; i < 300; ++i) {
        std::string t = text;
        const std::size_t n = at(rng);
        t[n] = alphabet[pick(rng)];
        out.run(t, "byte " + std::to_string(n) + " set to '" + std::string(1, t[n]) + "'");
    }
    EXPECT_EQ(out.parsed + out.input_errors, 300);
    EXPECT_GT(out.input_errors, 0);
}

}  // namespace
}  // namespace trochlea
