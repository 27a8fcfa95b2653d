// The figures of a study run, as SVG in OUT/figures/, drawn from its summary tables (studies/StudySummary.h):
// per output, every case's curve against flexion (the nominal highlighted) from OUT/curves_<output>.csv, and per
// output a radar chart of each case's RMSE against the nominal curve (Kebbach et al. 2020's radar chart) and a
// bar chart of the peak's % change, and per factor the nominal with that factor's cases. A failed case appears in the legend as "(no data)" and on the radar as "n/a".
#pragma once

#include "studies/StudyFile.h"
#include "studies/StudySummary.h"

#include <string>
#include <vector>

namespace trochlea {

// "pf_contact_total_N" -> "PF contact total (N)"; "boi" -> "bisect offset index (-)": the axis label of an output.
std::string outputAxisLabel(const std::string& column);

// Writes, for each of the study's outputs, OUT/figures/curves_<output>.svg, radar_rmse_<output>.svg and
// bars_peak_change_<output>.svg (% change of the peak vs nominal per case; neither when the study has only the
// nominal), and for PF contact force, shift, tilt and spin OUT/figures/factors/<factor>__<output>.svg: the
// nominal and the cases of one factor (as in the papers' figures). Returns the paths written.
std::vector<std::string> writeStudyFigures(const Study& study, const std::vector<OutputSummary>& summary,
                                           const std::string& out_dir);

}  // namespace trochlea
