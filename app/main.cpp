// incise: segmentation-driven volume clipping. One file per subcommand (app/cmd_*.cpp).
#include <cstring>
#include <iostream>

#include "app/commands.h"
#ifdef INCISE_WITH_VIEWER
#include "app/viewer/viewer.h"
#endif

namespace {
constexpr const char* kUsage = R"(usage: incise <command> [options]

commands:
  render    render a volume or phantom to an image (offscreen)
  view      open a case in the workstation window (cuts, picking, slices)
  phantom   write a phantom (NIfTI volume + label map) to a folder
  info      describe a volume, label map, DICOM folder or mesh
  mesh      extract a closed mesh from segments of a label map
  sdf       compute a signed distance volume from segments or a mesh
  study     what accuracy costs in time: every technique and setting on a scene, timed and judged

`incise <command> --help` describes each. With no options, `incise render --out F.png`
renders the built-in default scene (the paper's Fig. 9 cube cut by a sphere).
)";
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
    std::cout << kUsage;
    return argc < 2 ? 2 : 0;
  }
  const std::string cmd = argv[1];
  const incise::app::Args args(argv + 2, argv + argc);
  try {
    if (cmd == "render") return incise::app::runRender(args);
    if (cmd == "phantom") return incise::app::runPhantom(args);
    if (cmd == "info") return incise::app::runInfo(args);
    if (cmd == "mesh") return incise::app::runMesh(args);
    if (cmd == "sdf") return incise::app::runSdf(args);
#ifdef INCISE_WITH_VIEWER
    if (cmd == "view") return incise::viewer::runView(args);
#endif
    if (cmd == "study") return incise::app::runStudy(args);
  } catch (const std::exception& e) {
    std::cerr << "incise " << cmd << ": " << e.what() << "\n";
    return 1;
  }
  std::cerr << "incise: unknown command '" << cmd << "'\n" << kUsage;
  return 2;
}
