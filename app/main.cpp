// incise: segmentation-driven volume clipping. One file per subcommand (app/cmd_*.cpp),
// registered in app/commands.h (and below for those in libraries of their own); parsing
// and the catch ladder are app/cli.cpp.
#include <string>
#include <vector>

#include "app/cli.h"
#include "app/commands.h"
#include "app/study/study.h"
#ifdef INCISE_WITH_VIEWER
#include "app/viewer/viewer.h"
#endif

using namespace incise::app;

int main(int argc, char** argv) {
  std::vector<AddCommand> commands(std::begin(kCommands), std::end(kCommands));
#ifdef INCISE_WITH_VIEWER
  commands.insert(commands.begin() + 1, incise::viewer::addViewCommand);
#endif
  commands.push_back(addStudyCommand);
  return runIncise(std::vector<std::string>(argv + 1, argv + argc), commands);
}
