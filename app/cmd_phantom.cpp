// incise phantom NAME --out DIR: writes NAME.nii.gz (+ NAME_labels.nii.gz) for a phantom.
#include <filesystem>
#include <iostream>

#include "app/arg_parser.h"
#include "app/commands.h"
#include "io/error.h"
#include "io/load.h"
#include "segmentation/phantoms.h"

namespace incise::app {

int runPhantom(const Args& args) {
  try {
    ArgParser p(args, {"out", "size"}, {});
    if (p.help() || p.positional().size() != 1) {
      std::cout << "usage: incise phantom NAME --out DIR [--size N]\n  NAME: ";
      for (const auto& n : phantomNames()) std::cout << n << " ";
      std::cout << "\n";
      return p.help() ? 0 : 2;
    }
    const std::filesystem::path dir = p.require("out");
    const int size = p.integer("size", 0, 0, 512);
    Phantom ph;
    try {
      ph = makePhantom(p.positional()[0], size);
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());
    }
    std::filesystem::create_directories(dir);
    const auto vol = dir / (ph.name + ".nii.gz");
    saveNifti(vol, ph.volume);
    std::cout << "wrote " << vol.string() << " (" << ph.volume.grid().describe() << ")\n";
    if (ph.labels) {
      const auto lab = dir / (ph.name + "_labels.nii.gz");
      saveNifti(lab, *ph.labels);
      std::cout << "wrote " << lab.string() << " (" << ph.labels->table.size() << " labels)\n";
    }
    return 0;
  } catch (const UsageError& e) {
    std::cerr << "incise phantom: " << e.what() << "\n";
    return 2;
  } catch (const InputError& e) {
    std::cerr << "incise phantom: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace incise::app
