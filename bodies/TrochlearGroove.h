// Trochlear groove finder: the sulcus line of a femoral component mesh given in the femur frame (m; X anterior,
// Y superior, Z medial-lateral). Sections by half-planes through a medial-lateral axis (so perpendicular to the
// trochlear arc), each section's deepest point between the facet crests, proximal to distal.
#pragma once

#include "bodies/TriangleMesh.h"

#include <SimTKcommon.h>

#include <vector>

namespace trochlea {

struct TrochlearGrooveOptions {
    double angle_step = SimTK::convertDegreesToRadians(2.0);  // between sections (rad)
    double ml_sample = 0.25e-3;     // spacing of the samples across each section (m)
    double min_crest_height = 1e-3;  // both crests must rise this far above the groove bottom (m)
    // Look only at the triangles a section can cut, by their polar angles about the axis (false: at every
    // triangle for every section, as a check; the line is the same bit for bit).
    bool angular_prefilter = true;
};

// The section half-planes contain the axis through the centre of the mesh's sagittal (X-Y) bounding box along Z,
// at angles from the anterior-superior flange top over the anterior and distal surface to posterior. On each
// section, the outer surface's radial distance from the axis r(z) is sampled across the width; the groove point
// is the bottom of the most prominent valley of r(z) (refined by a parabola through the three samples around
// it), kept when both crests stand min_crest_height above it. The line runs from the first section with a groove
// to the last one before the groove ends (the intercondylar notch opens a gap, or the valley flattens out).
// Works for either side (it does not assume which crest is lateral). Empty when no section has a groove.
std::vector<SimTK::Vec3> findTrochlearSulcus(const TriangleMesh& mesh_F, const TrochlearGrooveOptions& options = {});

}  // namespace trochlea
