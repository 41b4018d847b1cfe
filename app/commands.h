#pragma once
// One function per subcommand; each takes the arguments after the subcommand name,
// prints its own usage on bad arguments and returns the process exit code.
#include <string>
#include <vector>

namespace incise::app {

using Args = std::vector<std::string>;
int runRender(const Args& args);   // app/cmd_render.cpp
int runPhantom(const Args& args);  // app/cmd_phantom.cpp
int runInfo(const Args& args);     // app/cmd_info.cpp
int runMesh(const Args& args);     // app/cmd_mesh.cpp
int runSdf(const Args& args);      // app/cmd_sdf.cpp
int runStudy(const Args& args);    // app/study/cmd_study.cpp

}  // namespace incise::app
