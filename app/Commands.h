// The trochlea subcommands. Each returns the process exit status: 0 success, 1 usage error, 2 invalid input
// (model, mesh or option), 3 a failed solve.
#pragma once

#include <string>
#include <vector>

namespace trochlea::app {

int runCommand(const std::vector<std::string>& args);
int checkCommand(const std::vector<std::string>& args);
int geometryCommand(const std::vector<std::string>& args);
int studyCommand(const std::vector<std::string>& args);
int compareCommand(const std::vector<std::string>& args);
int plotCommand(const std::vector<std::string>& args);
int mpflCommand(const std::vector<std::string>& args);

// The built-in knee's model file (data/models/default.yaml in the source tree).
std::string defaultModelPath();

}  // namespace trochlea::app
