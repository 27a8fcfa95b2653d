// Shortest path (geodesic) of a taut line from a point I over an infinite cylinder to a point O, pure geometry.
// Lengths in m; all points and directions in one frame (any), the cylinder given in that frame.
#pragma once

#include <SimTKcommon.h>

namespace trochlea {

struct WrapCylinder {
    SimTK::Vec3 centre{0};        // a point on the axis
    SimTK::Vec3 axis{0, 0, 1};    // need not be unit
    double radius = 0;
    // Zero: of the two ways around, the shorter. Nonzero: the way whose arc midpoint lies farther along `side`
    // (OpenSim's wrap quadrant, e.g. "+x" of the wrap frame), so the path does not jump to the other side of the
    // cylinder where the two ways are equally long. A straight segment that misses the cylinder stays straight
    // on either side (OpenSim would wrap a segment passing on the forbidden side; not done here).
    SimTK::Vec3 side{0};
};

struct WrapPath {
    bool wraps = false;            // false: the straight segment I-O does not pass through the cylinder
    SimTK::Vec3 u_I{0};            // unit direction of the line leaving I (toward T_I, or toward O if straight)
    SimTK::Vec3 u_O{0};            // unit direction of the line leaving O (toward T_O, or toward I if straight)
    SimTK::Vec3 p_TI{0}, p_TO{0};  // tangent points on the cylinder (wrapping only)
    SimTK::Vec3 p_arc_mid{0};      // midpoint of the helical arc (wrapping only)
    double length = 0;             // total path length
};

// The line wraps when the straight segment from I to O passes inside the cylinder and both points lie outside
// it (a point on or inside the cylinder gives the straight segment). Of the two ways around, the shorter is
// taken. In the plane normal to the axis the path is tangent - arc - tangent; along the axis it is the straight
// line of the unrolled cylinder (a helix on the surface), so all three pieces share one axial slope.
// I and O must differ.
WrapPath calcCylinderWrap(const SimTK::Vec3& p_I, const SimTK::Vec3& p_O, const WrapCylinder& cylinder);

}  // namespace trochlea
