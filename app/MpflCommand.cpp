// trochlea mpfl: the MPFL graft isometry map of a knee (studies/MpflIsometry.h) and, for the most isometric
// candidate and the Schoettle point, the quasi-static sweep with the graft in place (studies/MpflGraft.h) beside
// the MPFL-deficient knee and the native MPFL.
#include "app/CommandLine.h"
#include "app/Commands.h"
#include "app/FlexionRange.h"

#include "bodies/ImplantGeometry.h"
#include "engine/Error.h"
#include "engine/ModelLoader.h"
#include "engine/Units.h"
#include "studies/MpflGraft.h"
#include "studies/MpflIsometry.h"
#include "studies/SvgPlot.h"

#include <boost/program_options.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

namespace po = boost::program_options;

namespace trochlea::app {

namespace {

using units::toMm;

std::string fmt(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
}

void writeIsometryCsv(const std::string& path, const IsometryMap& map, const std::string& model, const char* knee) {
    std::ostringstream os;
    const FixationPlane& p = map.plane;
    os << "# trochlea mpfl: graft isometry map; model " << model << "; patella tracked on the " << knee
       << " knee\n"
       << "# candidates in the plane through the Schoettle point (" << fmt(toMm(p.origin_F[0])) << ", "
       << fmt(toMm(p.origin_F[1])) << ", " << fmt(toMm(p.origin_F[2])) << ") mm, normal (" << fmt(p.normal_F[0])
       << ", " << fmt(p.normal_F[1]) << ", " << fmt(p.normal_F[2]) << "); plane axes anterior ("
       << fmt(p.anterior_F[0]) << ", " << fmt(p.anterior_F[1]) << ", " << fmt(p.anterior_F[2]) << ") and proximal ("
       << fmt(p.proximal_F[0]) << ", " << fmt(p.proximal_F[1]) << ", " << fmt(p.proximal_F[2]) << ")\n"
       << "# femur frame: X anterior, Y superior, Z lateral (mm); straight-line graft length over the tracked flexion\n"
       << "# range_mm = max - min length; score_rms_mm = RMS deviation from the length at the fixation angle "
       << fmt(units::toDeg(map.grid.fixation_flexion)) << " deg (lower = more isometric)\n";
    os << "attachment,anterior_mm,proximal_mm,x_mm,y_mm,z_mm,distance_from_schoettle_mm,length_min_mm,"
          "length_max_mm,length_at_fixation_mm,range_mm,score_rms_mm\n";
    for (const IsometryCell& c : map.cells) {
        os << map.attachments[c.attachment].name << ',' << fmt(toMm(c.anterior_m)) << ',' << fmt(toMm(c.proximal_m))
           << ',' << fmt(toMm(c.p_F[0])) << ',' << fmt(toMm(c.p_F[1])) << ',' << fmt(toMm(c.p_F[2])) << ','
           << fmt(toMm((c.p_F - p.origin_F).norm())) << ',' << fmt(toMm(c.length_min_m)) << ','
           << fmt(toMm(c.length_max_m)) << ',' << fmt(toMm(c.length_at_fixation_m)) << ',' << fmt(toMm(c.range_m))
           << ',' << fmt(toMm(c.score_m)) << '\n';
    }
    writeTextFileAtomically(path, os.str());
}

void writeHeatMaps(const std::string& dir, const IsometryMap& map) {
    const int n = map.grid.n;
    for (std::size_t a = 0; a < map.attachments.size(); ++a) {
        HeatMapPlot h;
        h.title = "MPFL graft isometry, " + map.attachments[a].name + " third of the medial patellar edge";
        h.x_label = "anterior of the Schoettle point (mm)";
        h.y_label = "proximal of the Schoettle point (mm)";
        h.value_label = "RMS length change from " + fmt(units::toDeg(map.grid.fixation_flexion)) + " deg (mm)";
        for (const double o : map.offsets_m) h.x.push_back(toMm(o));
        h.y = h.x;
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) h.values.push_back(toMm(map.cell(int(a), j, i).score_m));
        h.has_mark = true;
        h.mark_x = 0;
        h.mark_y = 0;
        h.mark_label = "Schoettle point";
        writeTextFileAtomically(dir + "/isometry_" + map.attachments[a].name + ".svg", renderHeatMapSvg(h));
    }
}

struct Case {
    std::string name;
    PatellaTrack track;
    bool graft = false;
};

void writeGraftSweeps(const std::string& dir, const std::vector<Case>& cases, Side side) {
    std::vector<std::string> cols = {"flexion_deg"};
    for (const Case& c : cases) {
        for (const char* q : {"_tilt_deg", "_shift_mm", "_button_shift_mm", "_boi"}) cols.push_back(c.name + q);
        if (c.graft) cols.push_back(c.name + "_graft_force_N");
    }
    CsvTable t(cols);
    t.addComment("trochlea mpfl: quasi-static sweeps (tibia prescribed) with and without an MPFL graft");
    t.addComment("tilt + lateral; shift = lateral position of the patellar origin, button_shift = of the button's "
                 "sphere centre (mm, + lateral); boi = bisect offset index");
    std::vector<std::vector<double>> colData;
    const std::size_t rows = cases.front().track.flexion.size();
    std::vector<LinePlot> plots(4);
    const char* quantity[] = {"patella_tilt_deg", "patella_shift_mm", "button", "boi"};
    const char* ylabel[] = {"patellar tilt (deg, + lateral)", "patellar shift (mm, + lateral)",
                            "button centre shift (mm, + lateral)", "bisect offset index"};
    LinePlot force{"MPFL graft force", "flexion (deg)", "graft force (N)", {}};
    for (int k = 0; k < 4; ++k) plots[k] = LinePlot{ylabel[k], "flexion (deg)", ylabel[k], {}};
    const std::vector<double> flex = cases.front().track.table.column("flexion_deg");
    colData.push_back(flex);
    for (const Case& c : cases) {
        for (int k = 0; k < 4; ++k) {
            std::vector<double> v = k == 2 ? buttonCentreShift(c.track, side) : c.track.table.column(quantity[k]);
            if (k == 2)
                for (double& x : v) x = toMm(x);
            v.resize(rows, NAN);
            colData.push_back(v);
            plots[k].series.push_back(PlotSeries{c.name, flex, v, c.name == "deficient"});
        }
        if (c.graft) {
            std::vector<double> v = c.track.table.column("MPFL_graft_force_N");
            v.resize(rows, NAN);
            colData.push_back(v);
            force.series.push_back(PlotSeries{c.name, flex, v, false});
        }
    }
    for (std::size_t r = 0; r < rows; ++r) {
        std::vector<double> row;
        for (const auto& col : colData) row.push_back(col[r]);
        t.addRow(row);
    }
    t.write(dir + "/graft_sweeps.csv");
    const char* file[] = {"graft_tilt.svg", "graft_shift.svg", "graft_button_shift.svg", "graft_boi.svg"};
    for (int k = 0; k < 4; ++k) writeTextFileAtomically(dir + "/" + file[k], renderLinePlotSvg(plots[k]));
    writeTextFileAtomically(dir + "/graft_force.svg", renderLinePlotSvg(force));
}

}  // namespace

int mpflCommand(const std::vector<std::string>& args) {
    po::options_description opts(
        "usage: trochlea mpfl [MODEL.yaml] --out DIR [--grid N] [--spacing MM] [--fixation-angle DEG]\n"
        "                     [--pretension N] [--stiffness N_PER_MM] [--knee deficient|native] [--flexion F:T:S]\n\n"
        "MPFL graft isometry map: tracks the patella once (quasi-static sweep), then for N x N candidate femoral\n"
        "fixation points in a plane tangent to the medial femur at the Schoettle point and each patellar attachment\n"
        "(proximal, central, distal third of the medial edge) the straight graft length over flexion, its range and\n"
        "an isometry score (RMS deviation from the length at the fixation angle). Writes DIR/isometry.csv,\n"
        "DIR/isometry_<attachment>.svg, and the sweeps with a spring-damper graft at the most isometric point and\n"
        "at the Schoettle point beside the MPFL-deficient and native knees: DIR/graft_sweeps.csv, DIR/graft_*.svg.\n"
        "A model with an mpfl_graft section gives the graft's law, stiffness, damping, fixation angle and\n"
        "pretension (the options below override them) and adds its own graft as a third case (graft_model).\n"
        "Exit status: 0 ok, 2 invalid input, 3 solve failed.\n\noptions");
    std::string model, out, knee = "deficient", flexion;
    int gridN = 15;
    double spacing_mm = 2, fixation_deg = 30, pretension_N = 10, stiffness_N_per_mm = 20;
    opts.add_options()("help,h", "show this help")("out", po::value<std::string>(&out), "output directory")(
        "grid", po::value<int>(&gridN), "candidate points per side of the grid (default 15)")(
        "spacing", po::value<double>(&spacing_mm), "grid spacing in mm (default 2)")(
        "fixation-angle", po::value<double>(&fixation_deg), "flexion at which the graft is fixed, deg (default 30)")(
        "pretension", po::value<double>(&pretension_N), "graft tension at the fixation angle, N (default 10)")(
        "stiffness", po::value<double>(&stiffness_N_per_mm), "graft stiffness, N/mm (default 20)")(
        "knee", po::value<std::string>(&knee), "track the patella on the 'deficient' (MPFL removed, default) or "
                                               "'native' knee")(
        "flexion", po::value<std::string>(&flexion), "tracked flexion FROM:TO:STEP in deg (default 0:120:1)")(
        "model", po::value<std::string>(&model), "model file (positional; default the built-in knee)");
    po::positional_options_description pos;
    pos.add("model", 1);
    po::variables_map vm;
    if (const auto stop = parseCommandLine("mpfl", args, opts, pos, vm)) return *stop;
    if (out.empty()) {
        std::cerr << "trochlea mpfl: --out DIR is required (see trochlea mpfl --help)\n";
        return 1;
    }
    if (model.empty()) model = defaultModelPath();
    try {
        if (knee != "deficient" && knee != "native")
            throw InputError("--knee '" + knee + "': expected 'deficient' or 'native'");
        if (!(pretension_N >= 0)) throw InputError("--pretension: expected a tension >= 0 N");
        if (!(stiffness_N_per_mm > 0)) throw InputError("--stiffness: expected a stiffness > 0 N/mm");
        const ModelDescription desc = loadAnyModel(model);
        SweepActivity sweep;  // 0-120 deg, 1 deg
        if (!flexion.empty()) sweep = parseFlexionRange(flexion);
        // The graft's law and parameters: the model's mpfl_graft section when it has one (options given on the
        // command line override it), else the command's defaults.
        GraftSpec graftTemplate;
        if (desc.mpfl_graft) graftTemplate = graftSpecOf(desc);
        if (!desc.mpfl_graft || vm.count("fixation-angle")) graftTemplate.fixation_flexion = units::deg(fixation_deg);
        if (!desc.mpfl_graft || vm.count("pretension")) graftTemplate.pretension_N = pretension_N;
        if (!desc.mpfl_graft || vm.count("stiffness")) {
            graftTemplate.law = BundleDescription::Law::SpringDamper;
            graftTemplate.stiffness = stiffness_N_per_mm * 1e3;
        }
        IsometryGridSpec grid;
        grid.n = gridN;
        grid.spacing_m = units::mm(spacing_mm);
        grid.fixation_flexion = graftTemplate.fixation_flexion;
        const FixationPlane plane = fixationPlaneOf(desc);
        const auto attachments = medialEdgeThirds(desc);

        using Clock = std::chrono::steady_clock;
        const auto t0 = Clock::now();
        const TrackingKnee which = knee == "native" ? TrackingKnee::Native : TrackingKnee::MpflDeficient;
        const PatellaTrack track = trackPatella(desc, sweep, which);
        const auto t1 = Clock::now();
        const IsometryMap map = computeIsometryMap(track, plane, attachments, grid);
        const auto t2 = Clock::now();

        std::filesystem::create_directories(out);
        writeIsometryCsv(out + "/isometry.csv", map, std::filesystem::absolute(model).string(), knee.c_str());
        writeHeatMaps(out, map);

        std::printf("patella tracked on the %s knee over %zu angles in %.3f s; map of %d x %d x %zu candidates "
                    "in %.4f s\n",
                    knee.c_str(), track.flexion.size(), std::chrono::duration<double>(t1 - t0).count(), grid.n,
                    grid.n, attachments.size(), std::chrono::duration<double>(t2 - t1).count());
        std::printf("%-10s %12s %12s %12s %10s %10s %s\n", "attachment", "anterior_mm", "proximal_mm",
                    "from_S_mm", "range_mm", "rms_mm", "(Schoettle point: range, rms)");
        for (std::size_t a = 0; a < attachments.size(); ++a) {
            const IsometryCell& b = map.cells[map.best[a]];
            // The Schoettle point itself (not on the grid for an even N).
            IsometryGridSpec one = grid;
            one.n = 1;
            const IsometryMap s = computeIsometryMap(track, plane, {attachments[a]}, one, false);
            std::printf("%-10s %12.2f %12.2f %12.2f %10.3f %10.3f (%.3f, %.3f)\n", attachments[a].name.c_str(),
                        toMm(b.anterior_m), toMm(b.proximal_m), toMm((b.p_F - plane.origin_F).norm()),
                        toMm(b.range_m), toMm(b.score_m), toMm(s.cells[0].range_m), toMm(s.cells[0].score_m));
            if (b.i == 0 || b.j == 0 || b.i == grid.n - 1 || b.j == grid.n - 1)
                std::printf("  note: the %s minimum lies on the grid's edge: a wider grid may find a more isometric "
                            "point\n",
                            attachments[a].name.c_str());
        }

        // Sweeps with the graft (its attachment: the overall best candidate's) beside deficient and native.
        const IsometryCell& best = map.cells[map.bestOverall];
        const PatellarAttachment& att = attachments[best.attachment];
        std::vector<Case> cases;
        const ModelDescription deficientModel = withoutMpfl(desc);
        cases.push_back({"deficient", which == TrackingKnee::MpflDeficient ? track
                                                                              : trackPatella(deficientModel, sweep,
                                                                                             TrackingKnee::Native),
                         false});
        if (deficientModel.bundles.size() != desc.bundles.size())
            cases.push_back({"native", which == TrackingKnee::Native ? track
                                                                      : trackPatella(desc, sweep, TrackingKnee::Native),
                             false});
        struct GraftCase {
            const char* name;
            Vec3 p_F, p_P;
            std::string attachment;
        };
        std::vector<GraftCase> grafts = {{"graft_best", best.p_F, att.p_P, att.name},
                                         {"graft_schoettle", plane.origin_F, att.p_P, att.name}};
        if (desc.mpfl_graft)  // the model's own graft, where its section puts it
            grafts.push_back({"graft_model", graftTemplate.p_F_femur, graftTemplate.p_P_patella,
                              desc.mpfl_graft->p_P_patella ? std::string("given") : desc.mpfl_graft->attachment});
        const ImplantGeometry implants = buildImplantGeometry(desc);
        for (const auto& gc : grafts) {
            GraftSpec g = graftTemplate;
            g.p_F_femur = gc.p_F;
            g.p_P_patella = gc.p_P;
            ModelDescription m = deficientModel;
            m.mpfl_graft.reset();
            const double l0 = addGraft(m, g, track);
            std::printf("%s: femur (%.2f, %.2f, %.2f) mm to the %s attachment, rest length %.3f mm\n", gc.name,
                        toMm(gc.p_F[0]), toMm(gc.p_F[1]), toMm(gc.p_F[2]), gc.attachment.c_str(), toMm(l0));
            const auto wraps = graftWrapAngles(track, implants.femoral_M, implants.X_FM_femoral, gc.p_F, gc.p_P);
            if (!wraps.empty())
                std::printf("  warning: %s's straight line passes through the femoral component at %zu tracked angles "
                            "(%.1f to %.1f deg): it would wrap over the femur there (not modelled)\n",
                            gc.name, wraps.size(), units::toDeg(wraps.front()), units::toDeg(wraps.back()));
            try {
                cases.push_back({gc.name, trackPatella(m, sweep, TrackingKnee::Native), true});
            } catch (const SolveError& e) {
                std::cerr << "trochlea mpfl: " << gc.name << ": " << e.what() << "\n";
            }
        }
        writeGraftSweeps(out, cases, desc.side);
        std::printf("written: %s/isometry.csv, isometry_<attachment>.svg, graft_sweeps.csv, graft_*.svg\n",
                    out.c_str());
        return 0;
    } catch (const InputError& e) {
        std::cerr << "trochlea mpfl: " << e.what() << "\n";
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "trochlea mpfl: " << e.what() << "\n";
        return 3;
    }
}

}  // namespace trochlea::app
