#include "app/FlexionRange.h"

#include "engine/Error.h"
#include "engine/Units.h"

#include <cmath>
#include <sstream>
#include <vector>

namespace trochlea::app {

SweepActivity parseFlexionRange(const std::string& text, bool dynamic) {
    std::vector<double> v;
    std::stringstream ss(text);
    std::string part;
    while (std::getline(ss, part, ':')) {
        std::size_t used = 0;
        double x = NAN;
        try {
            x = std::stod(part, &used);
        } catch (const std::exception&) {
            used = 0;
        }
        if (used == 0 || used != part.size() || !std::isfinite(x))
            throw InputError("--flexion '" + text + "': '" + part + "' is not a finite number of degrees");
        v.push_back(x);
    }
    if (dynamic) {
        if (v.size() != 2 && v.size() != 3) throw InputError("--flexion '" + text + "': expected FROM:TO in degrees");
        if (v.size() == 2) v.push_back(1.0);
        if (v[0] == v[1]) throw InputError("--flexion '" + text + "': FROM and TO must differ");
    } else {
        if (v.size() != 3) throw InputError("--flexion '" + text + "': expected FROM:TO:STEP in degrees");
        if (!(v[0] <= v[1])) throw InputError("--flexion '" + text + "': FROM must not exceed TO");
    }
    if (!(v[2] > 0)) throw InputError("--flexion '" + text + "': STEP must be > 0 degrees");
    SweepActivity s;
    s.flexion_from = units::deg(v[0]);
    s.flexion_to = units::deg(v[1]);
    s.flexion_step = units::deg(v[2]);
    return s;
}

}  // namespace trochlea::app
