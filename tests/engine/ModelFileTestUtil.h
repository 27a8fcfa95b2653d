// Test helpers for the model-file reader: the default model's text, edits of it, and the error a parse gives.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>

#include "TestPaths.h"
#include "engine/Error.h"
#include "engine/ModelFile.h"

namespace trochlea::test {

inline std::string defaultModelDir() { return dataDir() + "/models"; }

inline std::string defaultModelText() {
    std::ifstream in(defaultModelDir() + "/default.yaml");
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

// The default text with the first occurrence of `from` replaced by `to`; fails the test if `from` is absent.
inline std::string editedDefault(const std::string& from, const std::string& to) {
    std::string text = defaultModelText();
    const auto pos = text.find(from);
    EXPECT_NE(pos, std::string::npos) << "test bug: '" << from << "' is not in default.yaml";
    if (pos != std::string::npos) text.replace(pos, from.size(), to);
    return text;
}

// 1-based line of the first occurrence of `what` in `text`; fails the test if `what` is absent.
inline int lineOf(const std::string& text, const std::string& what) {
    const auto pos = text.find(what);
    EXPECT_NE(pos, std::string::npos) << "test bug: '" << what << "' is not in the text";
    if (pos == std::string::npos) return 0;
    return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(pos), '\n'));
}

inline ModelDescription parseAsDefault(const std::string& text) {
    return parseModel(text, "default.yaml", defaultModelDir());
}

// The InputError message parsing `text` gives; "<no error>" if it parses, "<other: ...>" for any other exception.
inline std::string parseError(const std::string& text, const std::string& base_dir = defaultModelDir()) {
    try {
        parseModel(text, "default.yaml", base_dir);
    } catch (const InputError& e) {
        return e.what();
    } catch (const std::exception& e) {
        return std::string("<other: ") + e.what() + ">";
    }
    return "<no error>";
}

}  // namespace trochlea::test
