#pragma once
// Where afford's shipped data is found at run time: robot models, affordance rules, scenes,
// scenarios and statecharts. The data folder has the source tree's layout (components/robot/
// models/..., scenarios/..., statecharts/...), so the files' relative references to each other
// (a scenario's "${scenario_dir}/../components/...") hold in a build and in an installed system.
#include <string>
#include <string_view>

namespace afford {

/// The data folder: $AFFORD_DATA_DIR when set; else <prefix>/share/afford when the running
/// executable is an installed one (<prefix>/bin/NAME, that folder present); else the source tree
/// this build was made from. Consumers of the installed libraries get it from CMake as
/// ${afford_DATA_DIR}.
std::string data_dir();

/// data_dir() + "/" + relative.
std::string data_file(std::string_view relative);

}  // namespace afford
