#pragma once
// The subcommands of `incise`, one file each (app/cmd_*.cpp). To add one (say `incise
// view` in app/viewer/):
//   1. write `void addViewCommand(CLI::App& root)`: `CLI::App& cmd = addCommand(root,
//      "view", "one line for incise --help")`, its options (validators and value parsers
//      in app/cli.h; option names as the other commands spell them: --out, --size WxH
//      for an image or window size, --scene, --labels), then `onRun(cmd, [...] { ...;
//      return 0; })`;
//   2. declare it below and add it to kCommands (the order of `incise --help`), or, for a
//      command in a library linked only into the executable, to the list in app/main.cpp.
// Parsing, `--help`, usage on error (exit 2) and the catch ladder (InputError: exit 1)
// come from app/cli.cpp; a command only throws UsageError or InputError.
#include "app/cli.h"

namespace incise::app {

void addRenderCommand(CLI::App& root);   // app/cmd_render.cpp
void addPhantomCommand(CLI::App& root);  // app/cmd_phantom.cpp
void addInfoCommand(CLI::App& root);     // app/cmd_info.cpp
void addMeshCommand(CLI::App& root);     // app/cmd_mesh.cpp
void addSdfCommand(CLI::App& root);      // app/cmd_sdf.cpp

// The commands of incise_cli. Commands in libraries linked only into the executable
// (`incise view`, app/viewer/view_command.cpp; `incise study`, app/study/cmd_study.cpp)
// are written the same way and added in app/main.cpp.
inline constexpr AddCommand kCommands[] = {
    addRenderCommand, addPhantomCommand, addInfoCommand, addMeshCommand, addSdfCommand,
};

}  // namespace incise::app
