// The summary of a study run, from the case tables in OUT/cases: per case and output, the peak (largest
// magnitude, sign kept) and the flexion where it is, the % change of the peak against the nominal case, and the
// RMSE and MAD against the nominal curve over the flexion range; written to OUT/summary.csv, and every case
// resampled on the study's flexion grid to OUT/curves_<output>.csv. Outputs keep their column units (N, mm,
// deg, BOI dimensionless); flexion in deg.
#pragma once

#include "studies/CurveMetrics.h"
#include "studies/StudyFile.h"

#include <string>
#include <vector>

namespace trochlea {

struct OutputSummary {
    std::string case_name, output;
    bool complete = false;         // false: the case has no complete table (failed); the numbers are NaN
    Peak peak;                     // value in the output's unit, x = flexion deg
    double peak_change_pct = 0;    // vs the nominal case's peak
    double rmse_vs_nominal = 0;    // on the common grid, output unit
    double mad_vs_nominal = 0;
};

// The common grid the cases are resampled on: the study's sweep angles (deg), or the sample times (s) of a dynamic
// activity (Study::axis_column says which).
std::vector<double> studyFlexionGridDeg(const Study& study);

// Reads the case tables, writes summary.csv and the curves files into `out_dir`, returns the summary rows
// (case-major, in the study's order, then the study's outputs).
std::vector<OutputSummary> summarizeStudy(const Study& study, const std::string& out_dir);

}  // namespace trochlea
