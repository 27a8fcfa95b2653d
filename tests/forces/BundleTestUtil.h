// A bundle description for the force tests: name, law, stiffness (N or N/m by law), damping (N s/m), path; group
// "test".
#pragma once

#include "engine/ModelDescription.h"

#include <string>
#include <utility>
#include <vector>

namespace trochlea::test {

inline BundleDescription bundle(const std::string& name, BundleDescription::Law law, double k, double c,
                                std::vector<PathPoint> path) {
    BundleDescription b;
    b.name = name;
    b.group = "test";
    b.law = law;
    b.stiffness = k;
    b.damping = c;
    b.path = std::move(path);
    return b;
}

}  // namespace trochlea::test
