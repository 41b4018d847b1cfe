#include "app/scene_data.h"

#include "io/error.h"
#include "io/load.h"
#include "segmentation/phantoms.h"

namespace incise {

LoadedScene loadSceneData(Scene& scene) {
  LoadedScene out;
  std::optional<LabelMap> labels;
  Volume volume;
  if (!scene.volume.phantom.empty()) {
    Phantom p;
    try {
      p = makePhantom(scene.volume.phantom, scene.volume.phantomSize);
    } catch (const std::invalid_argument& e) {
      throw InputError("", "phantom", e.what());
    }
    volume = std::move(p.volume);
    labels = std::move(p.labels);
  } else {
    LoadOptions opt;
    opt.series = scene.volume.series;
    volume = loadVolume(scene.volume.path, opt);
  }
  if (!scene.volume.labelsPath.empty()) {
    LabelMap lm = loadLabelMap(scene.volume.labelsPath);
    if (!lm.grid.sameAs(volume.grid())) {
      std::string report;
      lm = resampleLabelsOnto(lm, volume.grid(), scene.volume.labelsPath, &report);
      out.notes.push_back(report);
    }
    labels = std::move(lm);
  }
  out.data = VolumeData::fromVolume(volume, std::move(labels));
  if (!scene.cameraSet) {
    scene.camera = Camera::framing(out.data.grid.centre(), out.data.grid.diagonal(), 30.0, 20.0);
    scene.cameraSet = true;
  }
  return out;
}

}  // namespace incise
