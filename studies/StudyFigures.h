// The figures of a study run, as SVG in OUT/figures/, drawn from its summary tables (studies/StudySummary.h):
// per output, every case's curve against flexion (the nominal highlighted) from OUT/curves_<output>.csv, and per
// output a radar chart of each case's RMSE against the nominal curve (Kebbach et al. 2020's radar chart), in the
// output's unit. A failed case appears in the legend as "(no data)" and on the radar as "n/a".
#pragma once

#include "studies/StudyFile.h"
#include "studies/StudySummary.h"

#include <string>
#include <vector>

namespace trochlea {

// "pf_contact_total_N" -> "PF contact total (N)"; "boi" -> "bisect offset index (-)": the axis label of an output.
std::string outputAxisLabel(const std::string& column);

// Writes OUT/figures/curves_<output>.svg and OUT/figures/radar_rmse_<output>.svg for each of the study's
// outputs (no radar when the study has only the nominal case); returns the paths written, in that order.
std::vector<std::string> writeStudyFigures(const Study& study, const std::vector<OutputSummary>& summary,
                                           const std::string& out_dir);

}  // namespace trochlea
