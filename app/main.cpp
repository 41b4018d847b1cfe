// incise: segmentation-driven volume clipping. One file per subcommand (app/cmd_*.cpp),
// registered in app/commands.h (and below for those in libraries of their own); parsing
// and the catch ladder are app/cli.cpp.
#include <string>
#include <vector>

#include "app/cli.h"
#include "app/commands.h"
#ifdef INCISE_WITH_VIEWER
#include "app/viewer/viewer.h"
#endif

namespace incise::app {
int runStudy(const std::vector<std::string>& args);  // app/study/cmd_study.cpp
}  // namespace incise::app

namespace {
using namespace incise::app;
#ifdef INCISE_WITH_VIEWER
void addViewCommand(CLI::App& root) {
  addPassThroughCommand(root, "view", "open a case in the workstation window (cuts, picking, slices)",
                        incise::viewer::runView);
}
#endif
void addStudyCommand(CLI::App& root) {
  addPassThroughCommand(
      root, "study", "what accuracy costs in time: every technique and setting on a scene, timed and judged", runStudy);
}
}  // namespace

int main(int argc, char** argv) {
  std::vector<AddCommand> commands(std::begin(kCommands), std::end(kCommands));
#ifdef INCISE_WITH_VIEWER
  commands.insert(commands.begin() + 1, addViewCommand);
#endif
  commands.push_back(addStudyCommand);
  return runIncise(std::vector<std::string>(argv + 1, argv + argc), commands);
}
