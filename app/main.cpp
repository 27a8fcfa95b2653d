// trochlea command line: a thin shell over the libraries. Subcommands: run, check, geometry, study, compare, plot.
#include "app/Commands.h"
#include "trochlea_git_hash.h"

#include <cstring>
#include <iostream>
#include <string>
#include <vector>

namespace {

void printUsage(std::ostream& os) {
    os << "trochlea " << TROCHLEA_VERSION << ": patellar tracking and patellofemoral contact of a knee after TKA\n"
       << "\n"
       << "usage: trochlea <command> [options]\n"
       << "\n"
       << "commands:\n"
       << "  run [MODEL.yaml] --out DIR   run an activity (default: quasi-static passive flexion sweep) on a\n"
       << "                               model (default: the built-in knee) and write DIR/results.csv\n"
       << "  check MODEL.yaml             validate a model file and summarise it\n"
       << "  geometry [--out DIR]         write the built-in implant parts as STL (mm)\n"
       << "  study STUDY.yaml --out DIR   run the cases of a parametric study in parallel and summarise them\n"
       << "  compare RESULT REFERENCE     agreement (MAD, RMSE, r, r^2, R^2) of a result and a reference curve\n"
       << "  plot TABLE.csv --out F.svg   draw columns of a CSV table against flexion (or another column)\n"
       << "  mpfl [MODEL.yaml] --out DIR  MPFL graft isometry map and the sweeps with a graft in place\n"
       << "\n"
       << "'trochlea <command> --help' explains each command. Files use mm, degrees, N, kg.\n";
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h") || !std::strcmp(argv[1], "help")) {
        printUsage(std::cout);
        return argc < 2 ? 1 : 0;
    }
    if (!std::strcmp(argv[1], "--version")) {
        std::cout << "trochlea " << TROCHLEA_VERSION << " (git " << TROCHLEA_GIT_HASH << ")\n";
        return 0;
    }
    const std::string command = argv[1];
    const std::vector<std::string> args(argv + 2, argv + argc);
    if (command == "run") return trochlea::app::runCommand(args);
    if (command == "check") return trochlea::app::checkCommand(args);
    if (command == "geometry") return trochlea::app::geometryCommand(args);
    if (command == "study") return trochlea::app::studyCommand(args);
    if (command == "compare") return trochlea::app::compareCommand(args);
    if (command == "plot") return trochlea::app::plotCommand(args);
    if (command == "mpfl") return trochlea::app::mpflCommand(args);
    std::cerr << "trochlea: unknown command '" << command
              << "' (commands: run, check, geometry, study, compare, plot; see --help)\n";
    return 1;
}
