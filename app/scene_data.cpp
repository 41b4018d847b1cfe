#include "app/scene_data.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "app/framing.h"
#include "io/error.h"
#include "io/load.h"
#include "segmentation/phantoms.h"

namespace incise {

void colourSegmentsFromTable(Scene& scene, const VolumeData& data, std::vector<std::string>& notes) {
  if (!data.labels) return;
  std::string coloured;
  for (auto& st : scene.segments) {
    if (st.colour || st.tf) continue;
    const auto it = data.labels->table.find(st.label);
    if (it == data.labels->table.end()) continue;
    const auto& rgb = it->second.rgb;
    st.colour = glm::dvec3(rgb[0], rgb[1], rgb[2]) / 255.0;
    coloured += (coloured.empty() ? "" : ", ") + std::to_string(st.label);
  }
  if (!coloured.empty())
    notes.push_back((coloured.find(',') == std::string::npos ? "segment " : "segments ") + coloured +
                    ": coloured from the label table");
}

void frameUnsetCamera(Scene& scene, const VolumeData& data, std::vector<std::string>& notes) {
  if (!scene.cameraSet) {
    Camera c;  // a three-quarter view from the front left, above
    c.azimuthDeg = 30.0;
    c.elevationDeg = 20.0;
    c.projection = scene.camera.projection;
    scene.camera = c;
    frameCamera(scene, framedPoints(scene, data, FrameMode::Content, &notes));
    scene.cameraSet = true;
    scene.cameraGiven = CameraFieldsGiven{};
    return;
  }
  CameraFieldsGiven g = scene.cameraGiven;
  if (scene.camera.projection == Projection::Perspective) g.orthoHeight = true;  // not used by the image
  if (g.all()) return;
  frameCamera(scene, framedPoints(scene, data, FrameMode::Content, &notes),
              Camera::Keep{g.target, g.distance, g.orthoHeight, g.nearFar});
  std::string framed;
  auto add = [&](bool given, const char* name) {
    if (!given) framed += (framed.empty() ? "" : ", ") + std::string(name);
  };
  add(g.target, "target");
  add(g.distance, "distance");
  add(g.orthoHeight, "ortho_height");
  add(g.nearFar, "near/far");
  notes.push_back("camera: " + framed + " not given; set to frame the volume");
  scene.cameraGiven = CameraFieldsGiven{};
}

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
  // Styled segments without a colour: their label-table colour (the viewer resolves its
  // segments the same way when it draws, ViewerApp::renderScene).
  colourSegmentsFromTable(scene, out.data, out.notes);
  if (scene.smoothSegmentBoundaries && !scene.segments.empty()) {
    if (!out.data.labels) throw InputError("", "smooth_segment_boundaries", "the scene has no label map");
    std::vector<int> styled;
    for (const auto& st : scene.segments) styled.push_back(st.label);
    out.data.computeSegmentDistances(styled);
  }
  if (!scene.tfSet) {
    scene.tf = scene.volume.phantom == "fig9" ? TransferFunction::preset("fig9")
                                              : defaultTransferFunction(out.data.values, out.data.range.min,
                                                                        out.data.range.max, volume.unit == "HU");
    scene.tfSet = true;
    std::ostringstream note;
    note << "transfer function: " << scene.tf.presetName << ", window " << scene.tf.window << " level "
         << scene.tf.level << (scene.volume.phantom.empty() ? " (from the data" : " (the phantom's")
         << "; --tf, --window, --level override)";
    out.notes.push_back(note.str());
  }
  frameUnsetCamera(scene, out.data, out.notes);
  return out;
}

}  // namespace incise
