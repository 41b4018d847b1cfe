// incise: segmentation-driven volume clipping. One file per subcommand (app/cmd_*.cpp),
// registered in app/commands.h; parsing and the catch ladder are app/cli.cpp.
#include <string>
#include <vector>

#include "app/cli.h"

int main(int argc, char** argv) { return incise::app::runIncise(std::vector<std::string>(argv + 1, argv + argc)); }
