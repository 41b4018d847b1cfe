#pragma once
// `incise view`: the interactive workstation window (app/viewer/viewer_app.h). The CLI
// registers this one function; it parses its own arguments and returns the exit code.
#include <string>
#include <vector>

namespace incise::viewer {

int runView(const std::vector<std::string>& args);

}  // namespace incise::viewer
