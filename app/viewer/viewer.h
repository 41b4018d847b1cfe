#pragma once
// `incise view`: the interactive workstation window (app/viewer/viewer_app.h), registered
// as a CLI11 subcommand (app/cli.h) from app/main.cpp.
namespace CLI {
class App;
}

namespace incise::viewer {

void addViewCommand(CLI::App& root);  // app/viewer/view_command.cpp

}  // namespace incise::viewer
