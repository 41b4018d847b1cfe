// incise phantom NAME --out DIR: writes NAME.nii.gz (+ NAME_labels.nii.gz) for a phantom.
#include <filesystem>
#include <iostream>
#include <memory>

#include "app/cli.h"
#include "app/commands.h"
#include "io/error.h"
#include "io/load.h"
#include "segmentation/phantoms.h"

namespace incise::app {

namespace {

struct PhantomArgs {
  std::string name, out;
  int phantomSize = 0;
  std::string legacySize;  // --size N, the name this option had before --size meant WxH everywhere
};

int runPhantom(const PhantomArgs& a) {
  if (a.name.empty()) throw UsageError("expected a phantom NAME");
  if (a.out.empty()) throw UsageError("--out is required");
  int size = a.phantomSize;
  if (!a.legacySize.empty()) {
    std::string text = a.legacySize;
    const std::string problem = integerIn(0, 512)(text);
    if (!problem.empty()) throw UsageError("--size: " + problem);
    size = std::stoi(a.legacySize);
    std::cerr << "incise phantom: note: --size N is now --phantom-size N (--size is an image size, WxH)\n";
  }
  Phantom ph;
  try {
    ph = makePhantom(a.name, size);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  const std::filesystem::path dir = a.out;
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
}

}  // namespace

void addPhantomCommand(CLI::App& root) {
  auto a = std::make_shared<PhantomArgs>();
  CLI::App& cmd = addCommand(root, "phantom", "write a phantom (NIfTI volume + label map) to a folder");
  std::string names;
  for (const auto& n : phantomNames()) names += (names.empty() ? "" : " | ") + n;
  cmd.add_option("NAME", a->name, names);
  cmd.add_option("--out", a->out, "output folder; required")->type_name("DIR");
  cmd.add_option("--phantom-size", a->phantomSize, "grid size in voxels (0: the phantom's default)")
      ->type_name("N")
      ->check(integerIn(0, 512));
  // Kept so existing scripts work; hidden from --help, validated in runPhantom.
  cmd.add_option("--size", a->legacySize)->group("");
  onRun(cmd, [a] { return runPhantom(*a); });
}

}  // namespace incise::app
