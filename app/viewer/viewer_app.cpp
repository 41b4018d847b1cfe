#include "app/viewer/viewer_app.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <mutex>
#include <numbers>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include <glm/gtc/matrix_transform.hpp>

#include "app/scene_data.h"
#include "app/scene_file.h"
#include "app/viewer/canvas.h"
#include "app/viewer/document.h"
#include "app/viewer/events.h"
#include "app/viewer/picking.h"
#include "app/viewer/preview_clip.h"
#include "app/viewer/refine.h"
#include "app/viewer/slice_view.h"
#include "app/viewer/view_math.h"
#include "app/viewer/window.h"
#include "io/error.h"
#include "render/clip/clip_resources.h"
#include "render/common/depth_layers.h"
#include "render/gl/gl_util.h"
#include "render/ray/ray_renderer.h"
#include "render/slice/slice_renderer.h"

namespace incise::viewer {

namespace {

using Clock = std::chrono::steady_clock;
double seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

struct Rect {
  int x = 0, y = 0, w = 0, h = 0;
  bool contains(double px, double py) const { return px >= x && py >= y && px < x + w && py < y + h; }
};

struct Message {
  std::string text;
  bool error = false;
  Clock::time_point until;
};

// The result of a worker: produced on its thread, taken by the window thread.
template <class T>
struct Job {
  std::thread thread;
  std::atomic<bool> done{false};
  std::optional<T> result;
  std::string error;
  std::string key;
  Clock::time_point started;
  bool running() const { return thread.joinable() && !done; }
  void join() {
    if (thread.joinable()) thread.join();
  }
};

enum class Drag { None, Orbit, Pan, WindowLevel, Translate, Rotate, Scale, Slice };
enum class Quality { None, Preview, Full };

const char* kHelp[] = {
    "Mouse (3D view)",
    "  left drag  orbit          shift+left / middle drag  pan      wheel  zoom",
    "  right drag  window / level      left click  pick the segment (shift: add to selection)",
    "  handles of the active clip object: centre square moves it, ring rotates (arcball),",
    "  the square on the ring scales; ctrl+left drag moves it anywhere",
    "Views   1 anterior  2 posterior  3 left  4 right  5 superior  6 inferior",
    "        R reset   F frame the volume",
    "Segments   click a name: select   click its state: shown > ghosted > cut away",
    "   G ghost / show the selection   H cut away / show the selection",
    "Clip objects   C selection cuts   V probe / cut   N new shape (sphere, box, plane, cylinder)",
    "   M the --mesh file   Delete remove   Space next object   T / shift+T technique",
    "   K keyhole: cylinder, cone, off (follows the mouse)   - / = keyhole radius",
    "   E exploded offset   D fade width",
    "Shading   L light   clip surface: J skin, I impregnation, U surface (again: none)",
    "   [ / ] layer thickness   A surface mark",
    "Transfer function   F2 soft tissue  F3 bone  F4 angio  F5 MR  F6 grey  F7 from the data",
    "Slices   Tab axial / coronal / sagittal   wheel or PageUp / PageDown: move",
    "   click places the active clip object's centre",
    "Edit   ctrl+Z undo   ctrl+Y / ctrl+shift+Z redo   ctrl+S save scene   P / F12 screenshot",
    "   F1 this help   Esc close help, clear the selection   ctrl+Q quit",
};

class ViewerApp final : public InputSink {
 public:
  explicit ViewerApp(const ViewerOptions& o) : opt_(o) {}
  ~ViewerApp() override;
  int run();

  void onKey(int key, int action, int mods) override;
  void onButton(int button, int action, int mods) override;
  void onCursor(double x, double y) override;
  void onScroll(double dx, double dy) override;
  void onError(const std::string& what) override { message(what, true); }

 private:
  // setup
  void startLoading();
  void pollLoading();
  void restoreAutosave();
  // clip geometry
  std::string clipKey(const Scene& s) const;
  void pollClip();
  void requestClip(const Scene& s);
  void pollPreviewClip();
  // The simplified clip of the drag preview when it applies to `s` now (null otherwise).
  std::shared_ptr<ClipResources> previewClipFor(const Scene& s) const;
  bool clipReady(const Scene& s) const { return clip_ && clipKeyResolved_ == clipKey(s); }
  ClipGeometry pickClip(const Scene& s) const;
  // frame
  void layout();
  Scene renderScene(bool hover = true) const;  // the effective scene plus the hover highlight
  // A change of the hover highlight alone, over a full-quality image of the same scene: the
  // rectangle where the segments concerned can show is recast at full quality (no preview).
  bool highlightOnlyChange();
  struct PixelRect {
    int x = 0, y = 0, w = 0, h = 0;
  };
  // Where the voxels of `labels` (2 voxels around) project in the 3D view; none where one is
  // behind the eye.
  std::optional<PixelRect> labelsRect(const std::set<int>& labels, const Scene& s);
  void render3d(Quality q);
  Scene posedScene(bool& ready);  // renderScene() with the clip geometry it can draw now
  bool refineStep();              // one band of the full-quality frame; false: not refinable
  void cancelRefinement();
  void prepareVariants();
  void drawFrame();
  void drawOverlay();
  void drawHandles();
  void drawSegmentList();
  void updateSlice();
  void capturePending();
  void autosaveIfDue();
  // replay
  void feedReplay(double dt);
  bool idle() const;
  void finishReplay();
  // input helpers
  void record(const InputEvent& e);
  void message(const std::string& text, bool error = false);
  void pick(double x, double y, bool add);
  std::optional<PickResult> pickAt(double x, double y) const;
  void hover(double x, double y);
  void cameraChanged();
  void setView(double az, double el);
  void frameVolume();
  void newShape();
  void cycleTechnique(int dir);
  void needVoxelTechnique(const char* what);
  void saveScene(const std::filesystem::path& path);
  std::filesystem::path defaultScenePath() const;
  int handleAt(double x, double y) const;  // 0 none, 1 translate, 2 rotate, 3 scale
  bool handleGeometry(glm::dvec2& centre, double& ring) const;
  glm::dvec3 objectWorldCentre() const;
  double mmPerPixelAt(const glm::dvec3& p) const;
  bool hasData() const { return bool(data_); }

  ViewerOptions opt_;
  std::unique_ptr<Window> window_;
  std::unique_ptr<Canvas> canvas_;
  std::string fontError_;
  Document doc_;
  std::shared_ptr<const VolumeData> data_;
  std::vector<std::pair<int, std::string>> segmentRows_;  // labels present, with names
  Camera home_;
  bool framed_ = false;
  bool stepChosen_ = false;  // the step came from a scene file or the restored autosave

  Job<LoadedScene> load_;
  Job<ClipResources> clipJob_;
  std::shared_ptr<ClipResources> clip_;
  // The drag preview's simplified clip meshes (app/viewer/preview_clip.h), built on a worker
  // from clip_ once per clip geometry; previewFor_ is the clip key it was built for.
  Job<std::optional<PreviewClip>> previewJob_;
  std::shared_ptr<ClipResources> previewClip_;
  std::string previewFor_, previewPending_;
  size_t previewTriangles_ = 0, exactTriangles_ = 0;
  // What the last preview's depth layers depend on (camera, poses, size): a preview whose
  // peel would be the same draws the exact meshes (their peel is reused); one that must peel
  // again draws the simplified ones.
  std::string lastPreviewPeel_;
  bool shownSimplified_ = false, shownPeelReused_ = false;
  ImageRGBA lastPreview_;  // the row weights of the refinement (refine.h)
  // The previews since the last full-quality frame (printed with it: scripts, benchmarks).
  int previews_ = 0, previewsSimplified_ = 0;
  double previewMsSum_ = 0.0, previewMsMax_ = 0.0;
  double msPerWeight_ = 0.0;  // learnt by the last refinement
  std::string clipKeyResolved_, clipKeyFailed_;
  ClipSettings clipResolvedFor_, clipResolvedPending_;
  TransferFunction dataTf_;
  bool loadFailed_ = false, finalShot_ = false;
  std::string forcedShotName_;

  std::unique_ptr<RayRenderer> ray_;
  std::unique_ptr<SliceRenderer> slice_;
  gl::Texture viewTex_, sliceTex_;
  int viewW_ = 0, viewH_ = 0;
  uint64_t shownRevision_ = ~0ull;
  Quality shownQuality_ = Quality::None;
  RenderReport report_;
  double renderMs_ = 0.0, frameMs_ = 0.0;
  std::string renderError_;
  std::vector<Scene> warmQueue_;
  bool warmPlanned_ = false;
  // The full-quality frame being refined band by band (RayRenderer::beginFrame .. endFrame),
  // drawn over the upscaled preview; any edit abandons it.
  struct Refinement {
    std::optional<BandSchedule> bands;
    uint64_t revision = 0;
    std::shared_ptr<ClipResources> clip;  // alive until the frame ends
    std::shared_ptr<const VolumeData> data;
    int width = 0, height = 0;
    double castMs = 0.0;
    bool peelReused = false;
    // A highlight change: only the rectangle at (x0, y0) of width x height is cast, straight
    // into the shown full-quality image.
    bool partial = false;
    int x0 = 0, y0 = 0;
    std::string key;  // sceneToJson(renderScene(false)) of the frame
    int hover = 0;
  } refine_;
  // The shown image is a full-quality frame of lastFullKey_ (a highlight aside): the labels
  // highlighted since it was cast are where it may be stale.
  bool fullImageShown_ = false;
  std::string lastFullKey_;
  std::set<int> dirtyLabels_;
  std::optional<PixelRect> partialPending_;
  std::map<int, std::pair<glm::ivec3, glm::ivec3>> labelBoxes_;  // voxel index bounds per label
  gl::Texture fullTex_;                                          // the bands cast so far
  Clock::time_point lastEdit_ = Clock::now();
  uint64_t seenRevision_ = ~0ull;
  Clock::time_point lastDraw_;
  int refinementsCancelled_ = 0;

  Rect pane3d_, paneSlice_, paneList_, status_;
  int fbW_ = 0, fbH_ = 0;
  double previewScale_ = 0.5;
  int listScroll_ = 0;
  SliceAxis sliceAxis_ = SliceAxis::Axial;
  int sliceIndex_ = -1;
  SliceImage sliceImage_;
  std::string sliceKey_;

  // input state
  double mx_ = 0, my_ = 0, pressX_ = 0, pressY_ = 0;
  int mods_ = 0;
  Drag drag_ = Drag::None;
  bool buttons_[3] = {false, false, false};
  Clock::time_point lastInput_ = Clock::now();
  std::vector<int> selection_;
  int hovered_ = 0;
  size_t active_ = 0;
  bool help_ = false;
  std::vector<Message> messages_;
  std::optional<glm::dvec3> lastPick_;
  int shapeCycle_ = 0;

  // record / replay / outputs
  EventLog recorded_;
  size_t recordedWritten_ = 0;
  Clock::time_point recordWrittenAt_ = Clock::now();
  EventLog replay_;
  size_t replayNext_ = 0;
  double replayClock_ = 0.0;
  bool replayWaiting_ = false, replayWaitingRefine_ = false, replayDone_ = false, ready_ = false;
  Clock::time_point readyAt_;
  int screenshotsPending_ = 0, screenshotCount_ = 0;
  std::vector<std::string> pendingNames_;
  uint64_t savedRevision_ = 0;
  Clock::time_point firstDirty_;
  bool dirty_ = false;
  std::filesystem::path autosave_;
  bool quit_ = false;
};

ViewerApp::~ViewerApp() {
  load_.join();
  clipJob_.join();
  previewJob_.join();
  if (window_) {
    window_->makeCurrent();
    refine_ = Refinement{};
    ray_.reset();
    slice_.reset();
    viewTex_.reset();
    sliceTex_.reset();
    canvas_.reset();
  }
}

void ViewerApp::message(const std::string& text, bool error) {
  messages_.push_back({text, error, Clock::now() + std::chrono::seconds(error ? 10 : 5)});
  if (messages_.size() > 6) messages_.erase(messages_.begin());
  std::cerr << "incise view: " << (error ? "error: " : "") << text << "\n";
}

// ---------------------------------------------------------------- loading

void ViewerApp::restoreAutosave() {
  if (!opt_.autosave && !opt_.restore) return;
  const auto dir = opt_.stateDir.empty() ? autosaveDirectory() : opt_.stateDir;
  autosave_ = autosavePath(opt_.scene.volume, dir);
  if (opt_.sceneFromFile || !opt_.restore || !std::filesystem::exists(autosave_)) return;
  try {
    Scene saved = readSceneFile(autosave_);
    Scene& s = doc_.view();
    s.camera = saved.camera;
    s.cameraSet = saved.cameraSet;
    s.tf = saved.tf;
    s.tfSet = saved.tfSet;
    s.clip = saved.clip;
    s.shading = saved.shading;
    s.segments = saved.segments;
    s.render.stepMm = saved.render.stepMm;
    s.render.background = saved.render.background;
    stepChosen_ = true;
    message("restored the last session's cut from " + autosave_.string());
  } catch (const std::exception& e) {
    message(std::string("autosave not restored: ") + e.what(), true);
  }
}

void ViewerApp::startLoading() {
  Scene s = doc_.scene();
  load_.started = Clock::now();
  load_.thread = std::thread([this, s]() mutable {
    try {
      LoadedScene ls = loadSceneData(s);
      // The scene's TF / camera choices travel back through the notes' scene copy.
      load_.result = std::move(ls);
      load_.key = sceneToJson(s);
    } catch (const std::exception& e) {
      load_.error = e.what();
    }
    load_.done = true;
  });
}

void ViewerApp::pollLoading() {
  if (data_ || !load_.done) return;
  load_.join();
  if (!load_.error.empty()) {
    message("cannot open the case: " + load_.error, true);
    load_.error.clear();
    load_.done = false;  // stays failed; the window shows the error
    loadFailed_ = true;
    if (!opt_.replay.empty()) quit_ = true;  // a replay cannot go on without the case
    return;
  }
  const Scene loaded = parseScene(load_.key, "<loaded scene>");
  Scene& s = doc_.view();
  s.tf = loaded.tf;
  s.tfSet = true;
  dataTf_ = loaded.tf;
  data_ = std::make_shared<const VolumeData>(std::move(load_.result->data));
  for (const auto& n : load_.result->notes) message(n);
  load_.result.reset();
  if (data_->labels) {
    for (const auto& [label, count] : data_->labels->voxelCounts()) {
      (void)count;
      segmentRows_.push_back({label, data_->labels->nameOf(label)});
    }
  }
  layout();
  home_ = fitCamera(Camera::framing(data_->grid.centre(), data_->grid.diagonal(), 30.0, 20.0), data_->grid,
                    double(pane3d_.w) / std::max(1, pane3d_.h));
  if (!s.cameraSet) {
    s.camera = home_;
    s.cameraSet = true;
  }
  // A case opened without a scene samples at half its smallest voxel spacing when that is
  // coarser than the default step (a 3 mm CT: 1.5 mm, not 0.5 mm, six samples a voxel); the
  // saved scene carries the step, so `incise render --scene` draws the same image.
  if (opt_.stepMm > 0.0) {
    s.render.stepMm = opt_.stepMm;
  } else if (!opt_.sceneFromFile && !stepChosen_) {
    const double step = caseStepMm(data_->grid, s.render.stepMm);
    if (step != s.render.stepMm) {
      s.render.stepMm = step;
      std::ostringstream os;
      os << "step " << step << " mm (half the smallest voxel spacing)";
      message(os.str());
    }
  }
  framed_ = true;
  // For scripts and tests driving the window: where the panes are.
  std::cout << "layout pane3d " << pane3d_.x << " " << pane3d_.y << " " << pane3d_.w << " " << pane3d_.h << " slice "
            << paneSlice_.x << " " << paneSlice_.y << " " << paneSlice_.w << " " << paneSlice_.h << " list "
            << paneList_.x << " " << paneList_.y << " " << paneList_.w << " " << paneList_.h << " row "
            << canvas_->lineHeight() + 4 << " first-row " << paneList_.y + 4 + canvas_->lineHeight() + 4 << " state-x "
            << paneList_.x + paneList_.w - 70 << std::endl;
  sliceIndex_ = sliceCount(*data_, sliceAxis_) / 2;
  std::ostringstream os;
  os << "loaded in " << seconds(load_.started, Clock::now()) << " s: " << data_->grid.dims.x << "x"
     << data_->grid.dims.y << "x" << data_->grid.dims.z << " voxels";
  message(os.str());
  doc_.touch();
}

// ---------------------------------------------------------------- clip geometry

std::string ViewerApp::clipKey(const Scene& s) const {
  if (!s.clip.enabled()) return "none";
  // What resolveClipResources depends on besides the poses (moving an object changes only
  // its pose), except that several objects voxelized together depend on their poses too.
  Scene k;
  k.clip.technique = s.clip.technique;
  k.clip.objects = s.clip.objects;
  const bool posesMatter = isVoxelTechnique(s.clip.technique) && s.clip.objects.size() > 1;
  if (posesMatter) k.clip.combine = s.clip.combine;
  for (auto& o : k.clip.objects)
    if (!posesMatter) o.transform = glm::dmat4(1.0);
  return sceneToJson(k);
}

void ViewerApp::requestClip(const Scene& s) {
  const std::string key = clipKey(s);
  if (key == clipKeyResolved_ || key == clipKeyFailed_) return;
  if (clipJob_.running()) return;  // picked up again when the running job ends
  if (key == "none") {
    clip_ = std::make_shared<ClipResources>();
    clipKeyResolved_ = key;
    clipResolvedFor_ = s.clip;
    return;
  }
  clipJob_.join();
  clipJob_.done = false;
  clipJob_.result.reset();
  clipJob_.error.clear();
  clipJob_.key = key;
  clipJob_.started = Clock::now();
  auto data = data_;
  const std::filesystem::path cache = opt_.cacheDir;
  clipJob_.thread = std::thread([this, s, data, cache]() {
    try {
      clipJob_.result = resolveClipResources(s, *data, 96, cache);
    } catch (const std::exception& e) {
      clipJob_.error = e.what();
    }
    clipJob_.done = true;
  });
  clipResolvedPending_ = s.clip;
}

void ViewerApp::pollClip() {
  if (!clipJob_.thread.joinable() || !clipJob_.done) return;
  clipJob_.join();
  if (!clipJob_.error.empty()) {
    message("clip object refused: " + clipJob_.error, true);
    clipKeyFailed_ = clipJob_.key;
  } else {
    clip_ = std::make_shared<ClipResources>(std::move(*clipJob_.result));
    clipKeyResolved_ = clipJob_.key;
    clipResolvedFor_ = clipResolvedPending_;
    clipKeyFailed_.clear();
    for (const auto& n : clip_->notes) message(n);
    std::ostringstream os;
    os << "clip geometry ready in " << seconds(clipJob_.started, Clock::now()) << " s";
    message(os.str());
    warmPlanned_ = false;
  }
  clipJob_.result.reset();
  doc_.touch();
}

void ViewerApp::pollPreviewClip() {
  if (previewJob_.thread.joinable() && previewJob_.done) {
    previewJob_.join();
    if (previewJob_.key == clipKeyResolved_ && previewJob_.result && *previewJob_.result) {
      PreviewClip& p = **previewJob_.result;
      previewClip_ = std::make_shared<ClipResources>(std::move(p.resources));
      previewTriangles_ = p.previewTriangles;
      exactTriangles_ = p.exactTriangles;
    }
    if (!previewJob_.error.empty()) message("no simplified preview clip: " + previewJob_.error, true);
    previewFor_ = previewJob_.key;
    previewJob_.result.reset();
    previewJob_.error.clear();
  }
  // One job per clip geometry (ray-depth meshes only: the voxel techniques and analytic
  // shapes peel nothing).
  if (!clip_ || clipKeyResolved_ == previewFor_ || previewJob_.running() || clip_->gl.meshes.empty()) return;
  if (previewJob_.thread.joinable()) return;  // its result is taken above first
  previewClip_.reset();
  previewJob_.done = false;
  previewJob_.key = clipKeyResolved_;
  previewJob_.started = Clock::now();
  // A copy: the window thread writes clip_'s poses every frame.
  auto exact = std::make_shared<const ClipResources>(*clip_);
  previewJob_.thread = std::thread([this, exact]() {
    try {
      previewJob_.result = makePreviewClip(*exact, kPreviewClipTriangles);
    } catch (const std::exception& e) {
      previewJob_.error = e.what();
    }
    previewJob_.done = true;
  });
}

std::shared_ptr<ClipResources> ViewerApp::previewClipFor(const Scene& s) const {
  if (!previewClip_ || previewFor_ != clipKeyResolved_ || !clip_ || !clipReady(s)) return nullptr;
  if (s.clip.technique != ClipTechnique::RayDepth) return nullptr;
  if (previewClip_->gl.meshes.size() != clip_->gl.meshes.size()) return nullptr;
  return previewClip_;
}

ClipGeometry ViewerApp::pickClip(const Scene& s) const {
  if (!s.clip.enabled()) return {};
  const bool allShapes = std::all_of(s.clip.objects.begin(), s.clip.objects.end(),
                                     [](const ClipObject& o) { return o.shape.has_value(); });
  if (allShapes) return exactClipGeometry(s.clip);
  if (!clip_ || !clip_->exact || clipResolvedFor_.objects.size() != s.clip.objects.size()) return {};
  // The exact geometry was built at the poses it was resolved with: carry the ray into
  // that frame (one object moved since), or use it as it is (none moved).
  bool moved = false;
  for (size_t i = 0; i < s.clip.objects.size(); ++i)
    moved = moved || s.clip.objects[i].transform != clipResolvedFor_.objects[i].transform;
  if (!moved) return clip_->exact;
  if (s.clip.objects.size() != 1) return {};
  const glm::dmat4 m = clipResolvedFor_.objects[0].transform * glm::inverse(s.clip.objects[0].transform);
  ClipGeometry g;
  auto exact = clip_->exact;
  g.inside = [exact, m](const glm::dvec3& o, const glm::dvec3& d, double t0, double t1) {
    const glm::dvec3 o2(m * glm::dvec4(o, 1.0));
    glm::dvec3 d2 = glm::dmat3(m) * d;
    const double k = glm::length(d2);
    d2 /= k;
    auto iv = exact.inside(o2, d2, t0 * k, t1 * k);
    for (auto& i : iv) {
      i.t0 /= k;
      i.t1 /= k;
    }
    return iv;
  };
  return g;
}

// ---------------------------------------------------------------- layout and frames

void ViewerApp::layout() {
  window_->framebufferSize(fbW_, fbH_);
  const int statusH = 2 * (canvas_ ? canvas_->lineHeight() : 16) + 8;
  const int right = std::clamp(fbW_ * 3 / 10, 200, 420);
  pane3d_ = {0, 0, std::max(16, fbW_ - right), std::max(16, fbH_ - statusH)};
  paneSlice_ = {pane3d_.w, 0, right, std::min(right, pane3d_.h)};
  paneList_ = {pane3d_.w, paneSlice_.h, right, std::max(0, pane3d_.h - paneSlice_.h)};
  status_ = {0, pane3d_.h, fbW_, statusH};
  Scene& s = doc_.view();
  if (s.render.width != pane3d_.w || s.render.height != pane3d_.h) {
    s.render.width = pane3d_.w;
    s.render.height = pane3d_.h;
    doc_.touch();
  }
}

Scene ViewerApp::renderScene(bool hover) const {
  Scene s = doc_.effectiveScene();
  // Hover highlight: the segment under the cursor drawn in its label colour, brighter.
  if (hover && hovered_ != 0 && data_ && data_->labels && doc_.visibilityOf(hovered_) != SegmentVisibility::Clipped) {
    auto it = data_->labels->table.find(hovered_);
    glm::dvec3 c(1.0, 0.9, 0.3);
    if (it != data_->labels->table.end())
      c = glm::min(glm::dvec3(1.0), glm::dvec3(it->second.rgb[0], it->second.rgb[1], it->second.rgb[2]) / 255.0 * 1.4 +
                                        glm::dvec3(0.15));
    auto st =
        std::find_if(s.segments.begin(), s.segments.end(), [&](const SegmentStyle& x) { return x.label == hovered_; });
    if (st == s.segments.end()) {
      SegmentStyle h;
      h.label = hovered_;
      h.colour = c;
      s.segments.push_back(h);
    } else if (!st->colour) {
      st->colour = c;
    }
  }
  // Segments styled without a colour take their label-table colour, as `incise render`
  // resolves them on load (app/scene_data.h): the saved scene renders like the window.
  if (data_) {
    std::vector<std::string> notes;
    colourSegmentsFromTable(s, *data_, notes);
  }
  return s;
}

bool chooseRay(const Scene& s) {
  const ClipTechnique t = s.clip.enabled() ? s.clip.technique : ClipTechnique::None;
  // Fading and exploded views too: the ray caster draws them wherever the slice renderer does.
  bool ray = RayRenderer::rendersTechnique(t);
  if (s.render.renderer == RendererChoice::Ray) ray = true;
  if (s.render.renderer == RendererChoice::Slice) ray = false;
  return ray;
}

Scene ViewerApp::posedScene(bool& ready) {
  Scene s = renderScene();
  requestClip(s);
  ready = clipReady(s);
  if (!ready) {
    // Until the new geometry is ready, draw the last resolved clip (moved to the new poses
    // where the objects still match).
    if (clip_) s.clip = clipResolvedFor_;
  } else {
    // Moving a clip object changes only its pose: the uploaded meshes / volume stay.
    for (size_t i = 0; i < clip_->gl.poses.size() && i < s.clip.objects.size(); ++i)
      clip_->gl.poses[i] = s.clip.objects[i].transform;
    if (clip_->gl.volume && s.clip.objects.size() == 1) clip_->gl.volume->pose = s.clip.objects[0].transform;
  }
  return s;
}

void ViewerApp::render3d(Quality q) {
  partialPending_.reset();  // this frame replaces the whole image
  bool ready = false;
  Scene s = posedScene(ready);
  if (!clip_) return;
  if (q == Quality::Preview) {
    s.render.width = std::max(8, int(std::lround(s.render.width * previewScale_)));
    s.render.height = std::max(8, int(std::lround(s.render.height * previewScale_)));
    // A coarser image takes a longer step too: x 2 (--preview-step) at half size, growing
    // with the pixel's footprint to x 4 at an eighth.
    s.render.stepMm *= std::max(opt_.previewStepFactor, std::min(4.0, 1.0 / (2.0 * previewScale_)));
  }
  // A preview that must peel again (the camera, a clip object or the preview's size
  // changed) peels the simplified meshes; one whose peel is the last preview's (window /
  // level, transfer function, shading, highlight) draws the exact ones, without a peel.
  std::shared_ptr<ClipResources> clip = clip_;
  bool simplified = false;
  if (q == Quality::Preview && ready) {
    std::ostringstream key;
    key.precision(17);
    key << sceneToJson([&] {
      Scene k;
      k.camera = s.camera;
      return k;
    }());
    for (const auto& pose : clip_->gl.poses)
      for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) key << ' ' << pose[c][r];
    key << ' ' << s.render.width << 'x' << s.render.height << ' ' << clipKeyResolved_;
    if (key.str() != lastPreviewPeel_) {
      if (auto p = previewClipFor(s)) {
        p->gl.poses = clip_->gl.poses;
        clip = p;
        simplified = true;
      }
    }
    lastPreviewPeel_ = key.str();
  }
  const auto t0 = Clock::now();
  const long builds0 = DepthLayers::totalBuilds();
  RenderReport rep;
  try {
    ImageRGBA img;
    if (chooseRay(s)) {
      if (!ray_) ray_ = std::make_unique<RayRenderer>();
      img = ray_->render(s, *data_, *clip, &rep);
    } else {
      if (!slice_) slice_ = std::make_unique<SliceRenderer>();
      img = slice_->render(s, *data_, clip_->gl, &rep);
    }
    window_->makeCurrent();
    const auto& g = gl::fn();
    g.glBindFramebuffer(GL_FRAMEBUFFER, 0);
    if (!viewTex_) viewTex_ = gl::Texture::create();
    g.glBindTexture(GL_TEXTURE_2D, viewTex_.id());
    if (viewW_ == img.width && viewH_ == img.height)
      g.glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, img.width, img.height, GL_RGBA, GL_FLOAT, img.rgba.data());
    else
      g.glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, img.width, img.height, 0, GL_RGBA, GL_FLOAT, img.rgba.data());
    g.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    g.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    viewW_ = img.width;
    viewH_ = img.height;
    report_ = rep;
    renderError_.clear();
    fullImageShown_ = false;
    shownSimplified_ = simplified;
    shownPeelReused_ = rep.peelLayers > 0 && DepthLayers::totalBuilds() == builds0;
    if (q == Quality::Preview) lastPreview_ = std::move(img);
  } catch (const std::exception& e) {
    window_->makeCurrent();
    gl::fn().glBindFramebuffer(GL_FRAMEBUFFER, 0);
    if (renderError_ != e.what()) message(std::string("cannot render this scene: ") + e.what(), true);
    renderError_ = e.what();
  }
  renderMs_ = seconds(t0, Clock::now()) * 1000.0;
  if (q == Quality::Preview && renderError_.empty()) {
    ++previews_;
    previewsSimplified_ += simplified ? 1 : 0;
    previewMsSum_ += renderMs_;
    previewMsMax_ = std::max(previewMsMax_, renderMs_);
    // The preview's resolution follows its cost: aim at 50 ms per frame (down to 1/8 of
    // the pane), never finer than --preview-scale. Only a few scales: llvmpipe compiles the
    // ray caster's machine code again for every new size of the depth-layer textures (1.8 s
    // under load), so a scale that crept by 15 % a frame cost a compile per step.
    std::vector<double> ladder;
    for (double k : {0.125, 1.0 / 6.0, 0.25, 1.0 / 3.0, 0.5, 2.0 / 3.0, 1.0})
      if (k < opt_.previewScale - 1e-9) ladder.push_back(k);
    ladder.push_back(opt_.previewScale);
    size_t at = 0;
    while (at + 1 < ladder.size() && ladder[at + 1] <= previewScale_ + 1e-9) ++at;
    if (renderMs_ > 60.0) {
      const double want = previewScale_ * std::sqrt(50.0 / renderMs_);
      while (at > 0 && ladder[at] > want + 1e-9) --at;
    } else if (at + 1 < ladder.size()) {
      // One step finer when its predicted cost (pixels) stays below 45 ms: no back and forth.
      const double next = ladder[at + 1];
      if (renderMs_ * (next * next) / (ladder[at] * ladder[at]) < 45.0) ++at;
    }
    previewScale_ = ladder[at];
  }
  // A stale clip is never "full quality"; a refused scene shows its error, nothing to refine.
  shownQuality_ = !renderError_.empty() ? Quality::Full : ready ? q : Quality::Preview;
  shownRevision_ = doc_.revision();
}

std::optional<ViewerApp::PixelRect> ViewerApp::labelsRect(const std::set<int>& labels, const Scene& s) {
  if (!data_ || !data_->labels) return std::nullopt;
  const LabelMap& lm = *data_->labels;
  if (labelBoxes_.empty()) {
    const glm::ivec3 d = lm.grid.dims;
    for (int k = 0; k < d.z; ++k)
      for (int j = 0; j < d.y; ++j)
        for (int i = 0; i < d.x; ++i) {
          const int l = lm.at(i, j, k);
          if (l == 0) continue;
          auto [it, added] = labelBoxes_.emplace(l, std::make_pair(glm::ivec3(i, j, k), glm::ivec3(i, j, k)));
          if (!added) {
            it->second.first = glm::min(it->second.first, glm::ivec3(i, j, k));
            it->second.second = glm::max(it->second.second, glm::ivec3(i, j, k));
          }
        }
    labelBoxes_.emplace(0, std::make_pair(glm::ivec3(1), glm::ivec3(0)));  // computed (an empty box)
  }
  const int w = s.render.width, h = s.render.height;
  glm::dvec2 lo(1e300), hi(-1e300);
  for (int l : labels) {
    auto it = labelBoxes_.find(l);
    if (it == labelBoxes_.end() || l == 0) continue;
    // Two voxels around: nearest and smooth (distance) label lookups reach past the voxels.
    const glm::dvec3 a = glm::dvec3(it->second.first) - 2.5, b = glm::dvec3(it->second.second) + 2.5;
    for (int c = 0; c < 8; ++c) {
      const glm::dvec3 idx((c & 1) ? b.x : a.x, (c & 2) ? b.y : a.y, (c & 4) ? b.z : a.z);
      glm::dvec2 px;
      if (!projectToPixel(s.camera, lm.grid.toWorld(idx), w, h, px)) return std::nullopt;
      lo = glm::min(lo, px);
      hi = glm::max(hi, px);
    }
  }
  PixelRect r;
  if (lo.x > hi.x) return r;  // no voxel: nothing shows
  const int x0 = std::clamp(int(std::floor(lo.x)) - 2, 0, w), y0 = std::clamp(int(std::floor(lo.y)) - 2, 0, h);
  const int x1 = std::clamp(int(std::ceil(hi.x)) + 2, 0, w), y1 = std::clamp(int(std::ceil(hi.y)) + 2, 0, h);
  r = {x0, y0, std::max(0, x1 - x0), std::max(0, y1 - y0)};
  return r;
}

bool ViewerApp::highlightOnlyChange() {
  if (!fullImageShown_ || lastFullKey_.empty() || viewW_ != pane3d_.w || viewH_ != pane3d_.h || !ray_) return false;
  if (sceneToJson(renderScene(false)) != lastFullKey_) return false;
  bool ready = false;
  const Scene s = posedScene(ready);
  if (!ready || !chooseRay(s) || s.render.width != viewW_ || s.render.height != viewH_) return false;
  std::set<int> labels = dirtyLabels_;
  labels.insert(hovered_);
  labels.erase(0);
  const std::optional<PixelRect> r = labelsRect(labels, s);
  if (!r) return false;  // a segment reaches behind the eye: the whole frame, from a preview
  dirtyLabels_ = labels;
  shownRevision_ = doc_.revision();
  if (r->w == 0 || r->h == 0) return true;  // nothing of them in view: the image stands
  partialPending_ = r;
  shownQuality_ = Quality::Preview;  // to refine: the rectangle only
  return true;
}

void ViewerApp::cancelRefinement() {
  if (!refine_.bands) return;
  ++refinementsCancelled_;
  std::cout << "refinement cancelled at row " << refine_.bands->rowsDone() << " of " << refine_.height << " by an edit"
            << std::endl;
  refine_ = Refinement{};
}

bool ViewerApp::refineStep() {
  const auto t0 = Clock::now();
  const auto& g = gl::fn();
  if (!refine_.bands) {
    bool ready = false;
    const Scene s = posedScene(ready);
    const long refineBuilds0 = DepthLayers::totalBuilds();
    if (!ready || !clip_) return true;  // the clip geometry is being prepared: the preview stays
    if (!chooseRay(s)) return false;    // the slice renderer draws in one call
    if (!ray_) ray_ = std::make_unique<RayRenderer>();
    try {
      ray_->beginFrame(s, *data_, *clip_);  // uploads and depth peeling at full size
    } catch (const std::exception& e) {
      window_->makeCurrent();
      g.glBindFramebuffer(GL_FRAMEBUFFER, 0);
      if (renderError_ != e.what()) message(std::string("cannot render this scene: ") + e.what(), true);
      renderError_ = e.what();
      shownQuality_ = Quality::Full;
      shownRevision_ = doc_.revision();
      return true;
    }
    // Bands sized by the last preview's coverage (refine.h), the ms per weight carried over.
    if (lastPreview_.width > 0)
      refine_.bands.emplace(s.render.height, kBandBudgetMs,
                            rowWeightsFromPreview(lastPreview_, s.render.height, s.render.background), msPerWeight_);
    else
      refine_.bands.emplace(s.render.height, kBandBudgetMs);
    refine_.peelReused = DepthLayers::totalBuilds() == refineBuilds0;
    refine_.key = sceneToJson(renderScene(false));
    refine_.hover = hovered_;
    refine_.revision = doc_.revision();
    refine_.clip = clip_;
    refine_.data = data_;
    refine_.width = s.render.width;
    refine_.height = s.render.height;
    refine_.castMs = seconds(t0, Clock::now()) * 1000.0;
    window_->makeCurrent();
    g.glBindFramebuffer(GL_FRAMEBUFFER, 0);
    if (partialPending_) {
      const PixelRect r = *partialPending_;
      partialPending_.reset();
      refine_.partial = true;
      refine_.x0 = r.x;
      refine_.y0 = r.y;
      refine_.width = r.w;
      refine_.height = r.h;
      std::vector<double> w;
      if (lastPreview_.width > 0) {
        w = rowWeightsFromPreview(lastPreview_, s.render.height, s.render.background);
        w = std::vector<double>(w.begin() + r.y, w.begin() + r.y + r.h);
      }
      refine_.bands.emplace(r.h, kBandBudgetMs, std::move(w), msPerWeight_);
      return true;
    }
    if (!fullTex_) fullTex_ = gl::Texture::create();
    g.glBindTexture(GL_TEXTURE_2D, fullTex_.id());
    g.glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, refine_.width, refine_.height, 0, GL_RGBA, GL_FLOAT, nullptr);
    g.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    g.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    return true;  // input is polled before the first band
  }
  const Band b = refine_.bands->next();
  ImageRGBA band;
  try {
    band = ray_->castTile(refine_.x0, refine_.y0 + b.row, refine_.width, b.rows);
  } catch (const std::exception& e) {
    window_->makeCurrent();
    message(std::string("cannot render this scene: ") + e.what(), true);
    renderError_ = e.what();
    refine_ = Refinement{};
    shownQuality_ = Quality::Full;
    return true;
  }
  const double ms = seconds(t0, Clock::now()) * 1000.0;
  refine_.bands->finished(b, ms);
  refine_.castMs += ms;
  window_->makeCurrent();
  g.glBindFramebuffer(GL_FRAMEBUFFER, 0);
  g.glBindTexture(GL_TEXTURE_2D, refine_.partial ? viewTex_.id() : fullTex_.id());
  g.glTexSubImage2D(GL_TEXTURE_2D, 0, refine_.x0, refine_.y0 + b.row, band.width, band.height, GL_RGBA, GL_FLOAT,
                    band.rgba.data());
  if (!refine_.bands->done()) return true;
  RenderReport rep;
  ray_->endFrame(&rep);
  msPerWeight_ = refine_.bands->msPerWeight();
  shownSimplified_ = false;
  shownPeelReused_ = refine_.peelReused && rep.peelLayers > 0;
  window_->makeCurrent();
  g.glBindFramebuffer(GL_FRAMEBUFFER, 0);
  if (!refine_.partial) {
    std::swap(viewTex_, fullTex_);
    viewW_ = refine_.width;
    viewH_ = refine_.height;
  }
  fullImageShown_ = true;
  lastFullKey_ = refine_.key;
  dirtyLabels_ = {refine_.hover};
  report_ = rep;
  renderError_.clear();
  renderMs_ = refine_.castMs;
  shownQuality_ = Quality::Full;
  shownRevision_ = refine_.revision;
  if (refine_.partial) {
    std::cout << "highlight recast " << refine_.width << "x" << refine_.height << " at " << refine_.x0 << ","
              << refine_.y0 << " of " << viewW_ << "x" << viewH_ << " in " << refine_.bands->bands() << " bands, "
              << std::lround(refine_.castMs) << " ms of rendering, "
              << std::lround(seconds(lastInput_, Clock::now()) * 1000.0) << " ms after the last input" << std::endl;
  } else {
    std::cout << "full quality " << refine_.width << "x" << refine_.height << " in " << refine_.bands->bands()
              << " bands, " << std::lround(refine_.castMs) << " ms of rendering, "
              << std::lround(seconds(lastInput_, Clock::now()) * 1000.0) << " ms after the last input";
    if (previews_ > 0)
      std::cout << "; " << previews_ << " previews before it (" << previewsSimplified_ << " with the simplified clip), "
                << std::lround(previewMsSum_ / previews_) << " ms mean, " << std::lround(previewMsMax_) << " ms max";
    std::cout << std::endl;
    previews_ = previewsSimplified_ = 0;
    previewMsSum_ = previewMsMax_ = 0.0;
  }
  refine_ = Refinement{};
  return true;
}

void ViewerApp::prepareVariants() {
  // The shader variants the scene can switch to with one key (light, each clip-surface
  // model, the mark, the tagging variant, the other clip techniques), compiled ahead at idle
  // moments, one per moment (RayRenderer::prepare), so no key or drag waits for a compile.
  if (!ray_ || !clip_) return;
  if (!warmPlanned_) {
    warmPlanned_ = true;
    warmQueue_.clear();
    const Scene base = renderScene();
    if (!chooseRay(base) || !clipReady(base)) return;
    auto add = [&](Scene s) {
      // At the preview's size: the depth peel of the draw is cheap there.
      s.render.width = std::max(8, int(std::lround(s.render.width * previewScale_)));
      s.render.height = std::max(8, int(std::lround(s.render.height * previewScale_)));
      if (!ray_->prepared(s, *data_)) warmQueue_.push_back(std::move(s));
    };
    for (bool light : {true, false})
      for (ClipSurfaceModel m : {ClipSurfaceModel::None, ClipSurfaceModel::Skin, ClipSurfaceModel::Impregnation,
                                 ClipSurfaceModel::Surface}) {
        if (!light && m != ClipSurfaceModel::None) continue;
        if (!base.clip.enabled() && m != ClipSurfaceModel::None) continue;
        for (bool mark : {false, true}) {
          if (mark && (!light || !base.clip.enabled())) continue;
          Scene s = base;
          s.shading.enabled = light;
          s.shading.clipSurface = m;
          s.shading.markClipSurface = mark;
          add(s);
        }
      }
    Scene tagged = base;  // hover highlight / ghosting: the tagging variant
    if (data_->labels && !segmentRows_.empty()) {
      SegmentStyle st;
      st.label = segmentRows_.front().first;
      st.visibility = SegmentVisibility::Ghosted;
      tagged.segments.push_back(st);
      add(tagged);
    }
    // The technique switch (T): its program is linked ahead; the driver's draw-time compile
    // follows once that technique's clip geometry is prepared.
    for (ClipTechnique t : doc_.techniquesFor()) {
      if (t == base.clip.technique || !RayRenderer::rendersTechnique(t)) continue;
      Scene s = base;
      s.clip.technique = t;
      add(s);
    }
  }
  if (warmQueue_.empty()) return;
  Scene s = std::move(warmQueue_.back());
  warmQueue_.pop_back();
  try {
    ray_->prepare({s}, *data_, *clip_);
  } catch (const std::exception& e) {
    message(std::string("shader variant not prepared: ") + e.what(), true);
  }
  window_->makeCurrent();
  gl::fn().glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

Rect sliceRect(const Rect& pane, const SliceImage& img);

void ViewerApp::updateSlice() {
  if (!data_) return;
  const Scene s = doc_.effectiveScene();
  std::ostringstream key;
  key << int(sliceAxis_) << ":" << sliceIndex_ << ":" << hovered_ << ":" << active_ << ":" << s.tf.window << ":"
      << s.tf.level << ":" << clipKey(s);
  for (const auto& o : s.clip.objects)
    for (int c = 0; c < 4; ++c) key << o.transform[c].x << "," << o.transform[c].y << "," << o.transform[c].z << ";";
  if (key.str() == sliceKey_ && sliceTex_) return;
  sliceKey_ = key.str();
  SliceOptions so;
  so.highlightLabel = hovered_;
  so.activeObject = int(active_);
  const bool first = sliceImage_.width == 0;
  sliceImage_ = renderSlice(s, *data_, sliceAxis_, sliceIndex_, so);
  if (first) {
    const Rect r = sliceRect(paneSlice_, sliceImage_);
    std::cout << "slice-image " << r.x << " " << r.y << " " << r.w << " " << r.h << " of " << sliceImage_.width << "x"
              << sliceImage_.height << " slice " << sliceIndex_ << std::endl;
  }
  const auto& g = gl::fn();
  if (!sliceTex_) sliceTex_ = gl::Texture::create();
  g.glBindTexture(GL_TEXTURE_2D, sliceTex_.id());
  g.glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  g.glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, sliceImage_.width, sliceImage_.height, 0, GL_RGBA, GL_UNSIGNED_BYTE,
                 sliceImage_.rgba.data());
  g.glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  g.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  g.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
}

// The slice image's rectangle inside its pane (physical aspect kept).
Rect sliceRect(const Rect& pane, const SliceImage& img) {
  if (img.width == 0) return pane;
  const double wmm = img.width * img.pixelWidthMm, hmm = img.height * img.pixelHeightMm;
  const double k = std::min((pane.w - 8) / wmm, (pane.h - 24) / hmm);
  Rect r;
  r.w = int(wmm * k);
  r.h = int(hmm * k);
  r.x = pane.x + (pane.w - r.w) / 2;
  r.y = pane.y + 20 + (pane.h - 24 - r.h) / 2;
  return r;
}

void ViewerApp::drawFrame() {
  const auto& g = gl::fn();
  g.glBindFramebuffer(GL_FRAMEBUFFER, 0);
  g.glViewport(0, 0, fbW_, fbH_);
  g.glClearColor(0.08f, 0.08f, 0.09f, 1.0f);
  g.glClear(GL_COLOR_BUFFER_BIT);
  canvas_->begin(fbW_, fbH_);
  if (viewTex_) {
    const bool exact = viewW_ == pane3d_.w && viewH_ == pane3d_.h;
    canvas_->image(viewTex_.id(), pane3d_.x, pane3d_.y, pane3d_.w, pane3d_.h, true, exact);
  }
  if (refine_.bands && !refine_.partial && refine_.bands->rowsDone() > 0 && refine_.width == pane3d_.w &&
      refine_.height == pane3d_.h) {
    // The full-quality rows cast so far, over the upscaled preview.
    const int rows = refine_.bands->rowsDone();
    canvas_->image(fullTex_.id(), pane3d_.x, pane3d_.y, pane3d_.w, rows, true, true, 0.0,
                   double(rows) / refine_.height);
  }
  capturePending();
  if (sliceTex_) {
    const Rect r = sliceRect(paneSlice_, sliceImage_);
    canvas_->image(sliceTex_.id(), r.x, r.y, r.w, r.h, true, false);
  }
  drawOverlay();
  canvas_->flush();
  if (!pendingNames_.empty() && screenshotsPending_ == 0) {
    // The whole window, overlay included, for each pane screenshot taken this frame.
    ImageRGBA img;
    img.width = fbW_;
    img.height = fbH_;
    std::vector<uint8_t> px(size_t(fbW_) * fbH_ * 4);
    g.glReadBuffer(GL_BACK);
    g.glPixelStorei(GL_PACK_ALIGNMENT, 1);
    g.glReadPixels(0, 0, fbW_, fbH_, GL_RGBA, GL_UNSIGNED_BYTE, px.data());
    img.rgba.resize(px.size());
    for (int y = 0; y < fbH_; ++y)
      for (int x = 0; x < fbW_; ++x)
        for (int c = 0; c < 4; ++c)
          img.rgba[(size_t(y) * fbW_ + x) * 4 + c] =
              c == 3 ? 1.0f : px[(size_t(fbH_ - 1 - y) * fbW_ + x) * 4 + c] / 255.0f;
    for (const auto& n : pendingNames_) {
      try {
        writePng(opt_.screenshotDir / (n + "-window.png"), img);
      } catch (const std::exception& e) {
        message(std::string("screenshot not written: ") + e.what(), true);
      }
    }
    pendingNames_.clear();
  }
  window_->swapBuffers();
}

bool ViewerApp::idle() const {
  if (!data_) return false;
  const Scene s = renderScene();
  return !clipJob_.running() && clipReady(s) && shownQuality_ == Quality::Full && shownRevision_ == doc_.revision();
}

void ViewerApp::capturePending() {
  if (screenshotsPending_ == 0 || !viewTex_ || !idle()) return;
  const auto& g = gl::fn();
  std::vector<uint8_t> px(size_t(pane3d_.w) * pane3d_.h * 4);
  g.glReadBuffer(GL_BACK);
  g.glPixelStorei(GL_PACK_ALIGNMENT, 1);
  g.glReadPixels(pane3d_.x, fbH_ - pane3d_.y - pane3d_.h, pane3d_.w, pane3d_.h, GL_RGBA, GL_UNSIGNED_BYTE, px.data());
  ImageRGBA img;
  img.width = pane3d_.w;
  img.height = pane3d_.h;
  img.rgba.resize(px.size());
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      for (int c = 0; c < 4; ++c)
        img.rgba[(size_t(y) * img.width + x) * 4 + c] =
            c == 3 ? 1.0f : px[(size_t(img.height - 1 - y) * img.width + x) * 4 + c] / 255.0f;
  while (screenshotsPending_ > 0) {
    --screenshotsPending_;
    char name[32];
    std::snprintf(name, sizeof name, "shot-%03d", ++screenshotCount_);
    if (!forcedShotName_.empty()) {
      std::snprintf(name, sizeof name, "%s", forcedShotName_.c_str());
      forcedShotName_.clear();
    }
    const auto path = opt_.screenshotDir / (std::string(name) + ".png");
    try {
      std::filesystem::create_directories(opt_.screenshotDir);
      writePng(path, img);
      message("screenshot " + path.string());
      std::cout << "screenshot " << path.string() << std::endl;
      pendingNames_.push_back(name);
    } catch (const std::exception& e) {
      message(std::string("screenshot not written: ") + e.what(), true);
    }
  }
}

glm::vec4 rgbOf(const std::array<uint8_t, 3>& c, float a = 1.0f) {
  return {c[0] / 255.0f, c[1] / 255.0f, c[2] / 255.0f, a};
}

void ViewerApp::drawSegmentList() {
  Canvas& c = *canvas_;
  const int lh = c.lineHeight() + 4;
  c.rect(paneList_.x, paneList_.y, paneList_.w, paneList_.h, {0.12f, 0.12f, 0.14f, 1.0f});
  double y = paneList_.y + c.ascender() + 4;
  c.text(paneList_.x + 8, y, segmentRows_.empty() ? "no label map" : "Segments", {0.9f, 0.9f, 0.9f, 1});
  y += lh;
  const auto& clipObjects = doc_.scene().clip.objects;
  for (size_t ri = size_t(listScroll_); ri < segmentRows_.size(); ++ri) {
    const auto& [label, name] = segmentRows_[ri];
    if (y > paneList_.y + paneList_.h - 4) {
      c.text(paneList_.x + 8, y, "\u2026", {0.7f, 0.7f, 0.7f, 1});
      break;
    }
    const bool sel = std::find(selection_.begin(), selection_.end(), label) != selection_.end();
    if (sel || label == hovered_)
      c.rect(paneList_.x + 2, y - c.ascender() - 2, paneList_.w - 4, lh,
             sel ? glm::vec4(0.25f, 0.3f, 0.45f, 1) : glm::vec4(0.2f, 0.2f, 0.24f, 1));
    auto it = data_->labels->table.find(label);
    const glm::vec4 col = it != data_->labels->table.end() ? rgbOf(it->second.rgb) : glm::vec4(0.8f, 0.8f, 0.8f, 1);
    c.rect(paneList_.x + 8, y - c.ascender() + 2, 12, 12, col);
    bool inClip = false;
    for (const auto& o : clipObjects)
      inClip = inClip || std::find(o.labels.begin(), o.labels.end(), label) != o.labels.end();
    std::string state = doc_.visibilityOf(label) == SegmentVisibility::Shown     ? "shown"
                        : doc_.visibilityOf(label) == SegmentVisibility::Ghosted ? "ghosted"
                                                                                 : "cut away";
    std::string text = std::to_string(label) + " " + name;
    const std::string tag = inClip ? (doc_.scene().clip.mode == ClipMode::Cut ? " [cut]" : " [probe]") : "";
    const double room = paneList_.w - 26 - 78;
    if (c.textWidth(text + tag) > room) {  // elide long names (label names are ASCII)
      while (text.size() > 1 && c.textWidth(text + "\u2026" + tag) > room) text.pop_back();
      text += "\u2026";
    }
    c.text(paneList_.x + 26, y, text + tag, {0.92f, 0.92f, 0.92f, 1});
    c.text(paneList_.x + paneList_.w - 70, y, state, {0.7f, 0.8f, 1.0f, 1});
    y += lh;
  }
}

double ViewerApp::mmPerPixelAt(const glm::dvec3& p) const {
  const Camera& cam = doc_.scene().camera;
  if (cam.projection == Projection::Orthographic) return cam.orthoHeight / pane3d_.h;
  const double depth = std::max(1.0, glm::dot(p - cam.frame().eye, cam.frame().forward));
  return 2.0 * depth * std::tan(cam.fovYDeg * std::numbers::pi / 360.0) / pane3d_.h;
}

glm::dvec3 ViewerApp::objectWorldCentre() const { return doc_.objectCentre(active_, *data_); }

bool ViewerApp::handleGeometry(glm::dvec2& centre, double& ring) const {
  if (!data_ || doc_.scene().clip.objects.empty()) return false;
  const glm::dvec3 c = objectWorldCentre();
  if (!projectToPixel(doc_.scene().camera, c, pane3d_.w, pane3d_.h, centre)) return false;
  const ClipObject& o = doc_.scene().clip.objects[std::min(active_, doc_.scene().clip.objects.size() - 1)];
  double r = 0.12 * data_->grid.diagonal();
  if (o.shape) {
    const ClipShape s = posedShape(o);
    switch (s.kind) {
      case ShapeKind::Sphere:
        r = s.radius * s.scale;
        break;
      case ShapeKind::Box:
        r = glm::length(s.halfExtents) * s.scale * 0.8;
        break;
      case ShapeKind::Cylinder:
        r = std::max(s.radius, s.halfHeight) * s.scale;
        break;
      case ShapeKind::Torus:
        r = (s.radius + s.minorRadius) * s.scale;
        break;
      case ShapeKind::HalfSpace:
        r = 0.15 * data_->grid.diagonal();
        break;
    }
  }
  ring = std::clamp(r / mmPerPixelAt(c), 24.0, 0.45 * std::min(pane3d_.w, pane3d_.h));
  centre += glm::dvec2(pane3d_.x, pane3d_.y);
  return true;
}

int ViewerApp::handleAt(double x, double y) const {
  glm::dvec2 c;
  double ring;
  if (!handleGeometry(c, ring)) return 0;
  const glm::dvec2 p(x, y);
  if (std::abs(p.x - (c.x + ring)) <= 7 && std::abs(p.y - c.y) <= 7) return 3;
  if (glm::length(p - c) <= 9) return 1;
  if (std::abs(glm::length(p - c) - ring) <= 6) return 2;
  return 0;
}

void ViewerApp::drawHandles() {
  glm::dvec2 c;
  double ring;
  if (!handleGeometry(c, ring)) return;
  const int hot = drag_ == Drag::Translate ? 1
                  : drag_ == Drag::Rotate  ? 2
                  : drag_ == Drag::Scale   ? 3
                                           : handleAt(mx_, my_);
  const glm::vec4 on(1.0f, 0.85f, 0.2f, 1.0f), off(0.3f, 0.85f, 1.0f, 0.9f);
  canvas_->circle(c, ring, hot == 2 ? on : off, 64);
  canvas_->frame(c.x - 6, c.y - 6, 12, 12, hot == 1 ? on : off);
  canvas_->line(c - glm::dvec2(10, 0), c + glm::dvec2(10, 0), hot == 1 ? on : off);
  canvas_->line(c - glm::dvec2(0, 10), c + glm::dvec2(0, 10), hot == 1 ? on : off);
  canvas_->rect(c.x + ring - 5, c.y - 5, 10, 10, hot == 3 ? on : off);
}

void ViewerApp::drawOverlay() {
  Canvas& c = *canvas_;
  const glm::vec4 white(0.95f, 0.95f, 0.95f, 1), grey(0.7f, 0.7f, 0.72f, 1), red(1.0f, 0.45f, 0.4f, 1),
      yellow(1.0f, 0.85f, 0.3f, 1);
  const auto now = Clock::now();
  // Slice pane title and frame.
  c.rect(paneSlice_.x, paneSlice_.y, paneSlice_.w, 18, {0.12f, 0.12f, 0.14f, 1});
  if (data_) {
    std::ostringstream t;
    t << sliceAxisName(sliceAxis_) << " " << sliceIndex_ + 1 << " / " << sliceCount(*data_, sliceAxis_);
    c.text(paneSlice_.x + 8, paneSlice_.y + c.ascender() + 2, t.str(), grey);
    drawSegmentList();
  }
  c.line({double(pane3d_.w), 0.0}, {double(pane3d_.w), double(pane3d_.h)}, {0.3f, 0.3f, 0.3f, 1});
  if (data_ && drag_ != Drag::Orbit) drawHandles();
  // Loading / preparing indicator.
  auto spinner = [&](const std::string& what, Clock::time_point since) {
    const double t = seconds(since, now);
    std::ostringstream os;
    os << what << " " << std::fixed;
    os.precision(1);
    os << t << " s";
    const double w = 220, x = pane3d_.x + 16, y = pane3d_.y + 16;
    c.rect(x - 6, y - 4, w + 12, c.lineHeight() + 22, {0, 0, 0, 0.6f});
    c.text(x, y + c.ascender(), os.str(), white);
    const double phase = std::fmod(t * 0.8, 1.0);
    c.rect(x, y + c.lineHeight() + 6, w, 6, {0.25f, 0.25f, 0.3f, 1});
    c.rect(x + phase * (w - 50), y + c.lineHeight() + 6, 50, 6, {0.4f, 0.7f, 1.0f, 1});
  };
  if (!data_ && load_.thread.joinable()) spinner("loading the case\u2026", load_.started);
  if (clipJob_.running()) spinner("preparing clip geometry\u2026", clipJob_.started);
  // Status bar.
  c.rect(status_.x, status_.y, status_.w, status_.h, {0.1f, 0.1f, 0.12f, 1});
  const Scene& s = doc_.scene();
  std::ostringstream st;
  const Scene drawn = doc_.effectiveScene();  // with the keyhole
  const std::string tech = drawn.clip.enabled() ? clipTechniqueName(drawn.clip.technique) : "no clip";
  st << tech;
  if (drawn.clip.enabled()) st << " (" << (drawn.clip.mode == ClipMode::Cut ? "cut" : "probe") << ")";
  st << "  |  "
     << (shownQuality_ == Quality::Full      ? "full"
         : shownQuality_ == Quality::Preview ? "preview"
                                             : "-")
     << " " << viewW_ << "x" << viewH_;
  st.setf(std::ios::fixed);
  st.precision(1);
  st << "  |  " << renderMs_ << " ms (GL " << report_.frameMs << ")";
  if (report_.peelLayers > 0) {
    st << "  |  peel layers " << report_.peelLayers;
    if (shownPeelReused_) st << " (reused)";
  }
  if (shownSimplified_ && shownQuality_ == Quality::Preview)
    st << "  |  simplified clip " << previewTriangles_ << " of " << exactTriangles_ << " triangles";
  st << "  |  " << (s.shading.enabled ? "light" : "no light");
  if (s.shading.enabled && s.shading.clipSurface != ClipSurfaceModel::None) {
    st << ", " << enumName(s.shading.clipSurface) << " " << s.shading.layerThicknessMm << " mm";
  }
  if (s.shading.markClipSurface) st << ", mark";
  if (doc_.keyhole()) st << "  |  keyhole " << (doc_.keyholeCone() ? "cone " : "") << doc_.keyholeRadiusMm() << " mm";
  if (s.clip.exploded()) st << "  |  exploded";
  if (s.clip.fadeWidthMm > 0) st << "  |  fade " << s.clip.fadeWidthMm << " mm";
  const double y1 = status_.y + c.ascender() + 3, y2 = y1 + c.lineHeight() + 2;
  c.text(8, y1, st.str(), white);
  std::ostringstream st2;
  st2 << "W " << std::lround(s.tf.window) << " L " << std::lround(s.tf.level);
  if (!s.tf.presetName.empty()) st2 << " (" << s.tf.presetName << ")";
  if (hovered_ && data_ && data_->labels) st2 << "  |  under the cursor: " << data_->labels->nameOf(hovered_);
  if (!selection_.empty()) {
    st2 << "  |  selected:";
    for (int l : selection_) st2 << " " << data_->labels->nameOf(l);
  }
  std::string warn;
  for (const auto& w : report_.warnings) warn += (warn.empty() ? "" : "; ") + w;
  if (!doc_.keyholeProblem().empty()) warn += (warn.empty() ? "" : "; ") + doc_.keyholeProblem();
  double x2 = 8 + c.text(8, y2, st2.str(), grey);
  if (!warn.empty()) c.text(x2 + 16, y2, "warning: " + warn, yellow);
  // Messages (errors stay longer), bottom-left of the 3D pane.
  messages_.erase(std::remove_if(messages_.begin(), messages_.end(), [&](const Message& m) { return m.until < now; }),
                  messages_.end());
  double my = pane3d_.h - 8 - double(messages_.size()) * (c.lineHeight() + 2);
  for (const auto& m : messages_) {
    const double w = c.textWidth(m.text);
    c.rect(6, my - 2, w + 8, c.lineHeight() + 2, {0, 0, 0, 0.55f});
    c.text(10, my + c.ascender() - 1, m.text, m.error ? red : white);
    my += c.lineHeight() + 2;
  }
  if (!help_) {
    c.text(pane3d_.x + pane3d_.w - c.textWidth("F1 help") - 10, pane3d_.y + c.ascender() + 6, "F1 help", grey);
  } else {
    const double w = 720, h = (std::size(kHelp) + 1) * (c.lineHeight() + 2) + 8;
    const double x = std::max(4.0, (pane3d_.w - w) / 2), y = std::max(4.0, (pane3d_.h - h) / 2);
    c.rect(x, y, w, h, {0.02f, 0.02f, 0.04f, 0.88f});
    double yy = y + c.ascender() + 6;
    for (const char* line : kHelp) {
      c.text(x + 12, yy, line, line[0] == ' ' ? grey : white);
      yy += c.lineHeight() + 2;
    }
  }
  if (!fontError_.empty()) return;
}

// ---------------------------------------------------------------- autosave, replay

void ViewerApp::autosaveIfDue() {
  if (!opt_.autosave || !data_ || autosave_.empty()) return;
  const auto now = Clock::now();
  if (doc_.revision() != savedRevision_ && !dirty_) {
    dirty_ = true;
    firstDirty_ = now;
  }
  if (!dirty_) return;
  // Saved a moment after the last change, and at least every second during a long drag,
  // so a killed process loses under a second of work.
  if (seconds(firstDirty_, now) < 1.0 && seconds(lastInput_, now) < 0.3) return;
  try {
    std::filesystem::create_directories(autosave_.parent_path());
    writeSceneFile(autosave_, doc_.scene());
  } catch (const std::exception& e) {
    message(std::string("autosave failed: ") + e.what(), true);
    opt_.autosave = false;
  }
  savedRevision_ = doc_.revision();
  dirty_ = false;
}

void ViewerApp::feedReplay(double dt) {
  if (replayDone_ || replay_.events.empty() || !ready_) return;
  if (clipJob_.running()) return;  // the replay clock stops while clip geometry is prepared
  if (replayWaiting_) {
    if (!idle() || screenshotsPending_ > 0) return;
    replayWaiting_ = false;
  }
  if (replayWaitingRefine_) {
    // Some bands of a full-quality frame cast, not all: the next events land mid-frame.
    const bool midFrame = refine_.bands && refine_.bands->rowsDone() > 0 && !refine_.bands->done();
    if (!midFrame && !idle()) return;
    if (!midFrame) message("wait_refining: the full-quality frame was not seen in progress", true);
    replayWaitingRefine_ = false;
  }
  replayClock_ += dt;
  while (replayNext_ < replay_.events.size() && replay_.events[replayNext_].t <= replayClock_) {
    const InputEvent& e = replay_.events[replayNext_++];
    switch (e.type) {
      case EventType::Key:
        onKey(e.key, e.action, e.mods);
        break;
      case EventType::Button:
        onCursor(e.x, e.y);
        mods_ = e.mods;
        onButton(e.button, e.action, e.mods);
        break;
      case EventType::Cursor:
        onCursor(e.x, e.y);
        break;
      case EventType::Scroll:
        onCursor(e.x, e.y);
        onScroll(e.dx, e.dy);
        break;
      case EventType::WaitIdle:
        replayWaiting_ = true;
        replayClock_ = std::max(replayClock_, e.t);
        return;
      case EventType::WaitRefining:
        replayWaitingRefine_ = true;
        replayClock_ = std::max(replayClock_, e.t);
        return;
    }
    if (clipJob_.running()) return;
  }
  if (replayNext_ >= replay_.events.size() && idle() && screenshotsPending_ == 0 && pendingNames_.empty()) {
    if (!finalShot_) {
      // The end of a replay: a screenshot of the final state, then the final scene.
      finalShot_ = true;
      forcedShotName_ = "final";
      ++screenshotsPending_;
      return;
    }
    finishReplay();
  }
}

void ViewerApp::finishReplay() {
  replayDone_ = true;
  const auto path = opt_.saveScene.empty() ? opt_.screenshotDir / "final.scene.json" : opt_.saveScene;
  saveScene(path);
  if (opt_.exitAfterReplay) quit_ = true;
}

// ---------------------------------------------------------------- actions

void ViewerApp::record(const InputEvent& e) {
  if (opt_.record.empty()) return;
  InputEvent r = e;
  r.t = ready_ ? seconds(readyAt_, Clock::now()) : 0.0;
  if (!recorded_.events.empty()) r.t = std::max(r.t, recorded_.events.back().t);
  recorded_.events.push_back(r);
}

std::optional<PickResult> ViewerApp::pickAt(double x, double y) const {
  if (!data_ || !pane3d_.contains(x, y)) return std::nullopt;
  const Scene& s = doc_.scene();
  return pickPixel(s, *data_, pickClip(s), x - pane3d_.x, y - pane3d_.y, pane3d_.w, pane3d_.h);
}

void ViewerApp::pick(double x, double y, bool add) {
  const auto r = pickAt(x, y);
  std::ostringstream os;
  os << "pick " << std::lround(x - pane3d_.x) << " " << std::lround(y - pane3d_.y) << ": ";
  if (!r) {
    os << "nothing";
    if (!add) selection_.clear();
  } else {
    lastPick_ = r->point;
    os << "label " << r->label << " '" << (r->label ? r->name : "background") << "' at (" << std::lround(r->point.x)
       << ", " << std::lround(r->point.y) << ", " << std::lround(r->point.z) << ") mm";
    if (!add) selection_.clear();
    if (r->label != 0 && std::find(selection_.begin(), selection_.end(), r->label) == selection_.end())
      selection_.push_back(r->label);
  }
  std::cout << os.str() << std::endl;
  message(os.str());
}

void ViewerApp::hover(double x, double y) {
  int h = 0;
  if (pane3d_.contains(x, y) && drag_ == Drag::None) {
    const auto r = pickAt(x, y);
    if (r) h = r->label;
    if (doc_.keyhole() && r) {
      // The keyhole reaches past the first visible point by a fifth of the volume's
      // diagonal, so it opens a window into what lies beneath the surface under the cursor.
      const glm::dvec3 eye = doc_.scene().camera.frame().eye;
      doc_.setKeyholeRay(eye, r->point + 0.2 * data_->grid.diagonal() * glm::normalize(r->point - eye));
    }
  } else if (paneList_.contains(x, y) && data_) {
    const int lh = canvas_->lineHeight() + 4;
    const int row = int((y - paneList_.y - 4) / lh) - 1 + listScroll_;
    if (row >= listScroll_ && row < int(segmentRows_.size())) h = segmentRows_[row].first;
  }
  if (h != hovered_) {
    hovered_ = h;
    doc_.touch();
  }
}

void ViewerApp::cameraChanged() {
  Camera& c = doc_.view().camera;
  if (data_) {
    const double diag = data_->grid.diagonal();
    const double dist = glm::length(c.frame().eye - data_->grid.centre());
    c.nearMm = std::max(1.0, dist - diag);
    c.farMm = dist + diag;
  }
  doc_.touch();
}

void ViewerApp::setView(double az, double el) {
  Camera c = doc_.scene().camera;
  c.azimuthDeg = az;
  c.elevationDeg = el;
  c.rollDeg = 0.0;
  c.target = data_->grid.centre();
  doc_.view().camera = fitCamera(c, data_->grid, double(pane3d_.w) / pane3d_.h);
  doc_.touch();
}

void ViewerApp::frameVolume() {
  Camera c = doc_.scene().camera;
  c.target = data_->grid.centre();
  doc_.view().camera = fitCamera(c, data_->grid, double(pane3d_.w) / pane3d_.h);
  doc_.touch();
}

void ViewerApp::newShape() {
  const ShapeKind kinds[] = {ShapeKind::Sphere, ShapeKind::Box, ShapeKind::HalfSpace, ShapeKind::Cylinder};
  const ShapeKind k = kinds[shapeCycle_++ % 4];
  const glm::dvec3 centre = lastPick_.value_or(data_->grid.centre());
  const Camera::Frame f = doc_.scene().camera.frame();
  // Planes face the viewer (the cut removes the near half); the others align with the view.
  const glm::dmat3 rot(f.right, f.up, -f.forward);
  doc_.edit([&] {
    doc_.clipWithShape(k, centre, 0.3 * data_->grid.diagonal() * 0.6, rot, ClipTechnique::Analytic);
    doc_.cut().clip.mode = ClipMode::Cut;
  });
  active_ = 0;
  message(std::string("clip object: ") + shapeKindName(k) + " at the " +
          (lastPick_ ? "picked point" : "volume centre"));
}

void ViewerApp::needVoxelTechnique(const char* what) {
  // Fading and exploded views are drawn from the clip volume (or analytic shapes).
  auto& t = doc_.cut().clip.technique;
  if (doc_.scene().clip.objects.empty() || isVoxelTechnique(t)) return;
  t = ClipTechnique::VoxelDistance;
  message(std::string(what) + " need the clip volume: technique voxel-distance");
}

void ViewerApp::cycleTechnique(int dir) {
  const auto list = doc_.techniquesFor();
  if (list.size() <= 1) {
    message("no clip object: C (selected segments), N (shape) or M (mesh) makes one");
    return;
  }
  auto it = std::find(list.begin(), list.end(), doc_.scene().clip.technique);
  int i = it == list.end() ? 0 : int(it - list.begin());
  i = (i + dir + int(list.size())) % int(list.size());
  doc_.edit([&] { doc_.cut().clip.technique = list[i]; });
  message(std::string("technique: ") + clipTechniqueName(list[i]));
}

std::filesystem::path ViewerApp::defaultScenePath() const {
  if (!opt_.saveScene.empty()) return opt_.saveScene;
  const auto& v = doc_.scene().volume;
  std::string stem = v.phantom.empty() ? std::filesystem::path(v.path).stem().stem().string() : v.phantom;
  if (stem.empty()) stem = "case";
  return opt_.screenshotDir / (stem + ".scene.json");
}

void ViewerApp::saveScene(const std::filesystem::path& path) {
  try {
    if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
    writeSceneFile(path, doc_.effectiveScene());
    message("saved the scene to " + path.string());
    std::cout << "scene " << path.string() << std::endl;
  } catch (const std::exception& e) {
    message(std::string("scene not saved: ") + e.what(), true);
  }
}

// ---------------------------------------------------------------- input

void ViewerApp::onKey(int key, int action, int mods) {
  record({0, EventType::Key, key, 0, action, mods});
  mods_ = mods;
  lastInput_ = Clock::now();
  if (action == GLFW_RELEASE) return;
  const bool ctrl = mods & GLFW_MOD_CONTROL, shift = mods & GLFW_MOD_SHIFT;
  if (key == GLFW_KEY_F1) {
    help_ = !help_;
    return;
  }
  if (key == GLFW_KEY_ESCAPE) {
    if (help_)
      help_ = false;
    else
      selection_.clear();
    return;
  }
  if (ctrl && key == GLFW_KEY_Q) {
    quit_ = true;
    return;
  }
  if (!data_) return;  // everything below needs the case
  Scene& view = doc_.view();
  try {
    if (ctrl) {
      switch (key) {
        case GLFW_KEY_Z:
          if (shift ? doc_.redo() : doc_.undo())
            message(shift ? "redo" : "undo");
          else
            message(shift ? "nothing to redo" : "nothing to undo");
          return;
        case GLFW_KEY_Y:
          message(doc_.redo() ? "redo" : "nothing to redo");
          return;
        case GLFW_KEY_S:
          saveScene(defaultScenePath());
          return;
        default:
          return;
      }
    }
    switch (key) {
      case GLFW_KEY_1:
      case GLFW_KEY_KP_1:
        setView(0, 0);
        break;
      case GLFW_KEY_2:
      case GLFW_KEY_KP_2:
        setView(180, 0);
        break;
      case GLFW_KEY_3:
      case GLFW_KEY_KP_3:
        setView(90, 0);
        break;
      case GLFW_KEY_4:
      case GLFW_KEY_KP_4:
        setView(-90, 0);
        break;
      case GLFW_KEY_5:
      case GLFW_KEY_KP_5:
        setView(0, 90);
        break;
      case GLFW_KEY_6:
      case GLFW_KEY_KP_6:
        setView(0, -90);
        break;
      case GLFW_KEY_R:
        view.camera = home_;
        doc_.touch();
        break;
      case GLFW_KEY_F:
        frameVolume();
        break;
      case GLFW_KEY_C:
        if (selection_.empty()) {
          message("select segments first (click them in the 3D view or the list)");
          break;
        }
        doc_.edit([&] { doc_.clipWithSegments(selection_, ClipMode::Cut, ClipTechnique::VoxelDistance); });
        active_ = 0;
        message("the selection cuts (voxel distance; T switches the technique)");
        break;
      case GLFW_KEY_V:
        if (!doc_.scene().clip.objects.empty())
          doc_.edit([&] {
            auto& m = doc_.cut().clip.mode;
            m = m == ClipMode::Cut ? ClipMode::Probe : ClipMode::Cut;
          });
        break;
      case GLFW_KEY_G:
      case GLFW_KEY_H: {
        const SegmentVisibility v = key == GLFW_KEY_G ? SegmentVisibility::Ghosted : SegmentVisibility::Clipped;
        doc_.edit([&] {
          for (int l : selection_) doc_.setVisibility(l, doc_.visibilityOf(l) == v ? SegmentVisibility::Shown : v);
        });
        break;
      }
      case GLFW_KEY_N:
        newShape();
        break;
      case GLFW_KEY_M:
        if (opt_.meshPath.empty())
          message("no mesh: start with --mesh FILE", true);
        else
          doc_.edit([&] { doc_.clipWithMesh(opt_.meshPath, ClipTechnique::RayDepth); });
        active_ = 0;
        break;
      case GLFW_KEY_DELETE:
      case GLFW_KEY_BACKSPACE:
        doc_.edit([&] {
          doc_.cut().clip.objects.clear();
          doc_.cut().clip.technique = ClipTechnique::None;
        });
        break;
      case GLFW_KEY_SPACE:
        if (!doc_.scene().clip.objects.empty()) active_ = (active_ + 1) % doc_.scene().clip.objects.size();
        doc_.touch();
        break;
      case GLFW_KEY_T:
        cycleTechnique(shift ? -1 : 1);
        break;
      case GLFW_KEY_K:
        // off -> cylinder -> cone -> off
        if (doc_.keyhole() && !doc_.keyholeCone()) {
          try {
            // The cone is a mesh (ray-depth clipping): a file, so saved scenes render it too.
            doc_.setKeyholeConeMesh(writeKeyholeConeMesh(opt_.stateDir.empty() ? autosaveDirectory() : opt_.stateDir));
          } catch (const std::exception& e) {
            message(std::string("keyhole cone: ") + e.what(), true);
          }
        }
        doc_.edit([&] {
          if (!doc_.keyhole()) {
            doc_.keyhole() = true;
            doc_.keyholeCone() = false;
          } else if (!doc_.keyholeCone()) {
            doc_.keyholeCone() = true;
          } else {
            doc_.keyhole() = false;
            doc_.keyholeCone() = false;
          }
        });
        message(!doc_.keyhole()      ? "keyhole off"
                : doc_.keyholeCone() ? "keyhole: a cone from the eye, it follows the mouse (ray-depth clipping)"
                                     : "keyhole: a view-aligned cylinder, it follows the mouse");
        break;
      case GLFW_KEY_EQUAL:
      case GLFW_KEY_KP_ADD:
        doc_.edit([&] { doc_.keyholeRadiusMm() *= 1.25; });
        break;
      case GLFW_KEY_MINUS:
      case GLFW_KEY_KP_SUBTRACT:
        doc_.edit([&] { doc_.keyholeRadiusMm() /= 1.25; });
        break;
      case GLFW_KEY_E:
        doc_.edit([&] {
          needVoxelTechnique("exploded views");
          auto& e = doc_.cut().clip.explodeOffsetMm;
          const double len = glm::length(e);
          const double next = len < 1.0 ? 20.0 : len < 30.0 ? 40.0 : 0.0;
          e = next * doc_.scene().camera.frame().right;
        });
        break;
      case GLFW_KEY_D:
        doc_.edit([&] {
          needVoxelTechnique("fading");
          auto& w = doc_.cut().clip.fadeWidthMm;
          w = w < 1.0 ? 4.0 : w < 8.0 ? 10.0 : 0.0;
        });
        break;
      case GLFW_KEY_L:
        doc_.edit([&] {
          auto& sh = doc_.cut().shading;
          sh.enabled = !sh.enabled;
          if (sh.enabled && sh.lights.empty()) sh.lights.push_back(Light{});  // as the scene file reads it
        });
        break;
      case GLFW_KEY_I:
      case GLFW_KEY_J:
      case GLFW_KEY_U: {
        // One key per clip-surface model; pressing the active one returns to none.
        const ClipSurfaceModel m = key == GLFW_KEY_I   ? ClipSurfaceModel::Impregnation
                                   : key == GLFW_KEY_J ? ClipSurfaceModel::Skin
                                                       : ClipSurfaceModel::Surface;
        doc_.edit([&] {
          auto& sh = doc_.cut().shading;
          sh.clipSurface = sh.clipSurface == m ? ClipSurfaceModel::None : m;
          if (sh.clipSurface != ClipSurfaceModel::None) sh.enabled = true;
          if (sh.enabled && sh.lights.empty()) sh.lights.push_back(Light{});
        });
        break;
      }
      case GLFW_KEY_LEFT_BRACKET:
        doc_.edit([&] { doc_.cut().shading.layerThicknessMm /= 1.25; });
        break;
      case GLFW_KEY_RIGHT_BRACKET:
        doc_.edit([&] { doc_.cut().shading.layerThicknessMm *= 1.25; });
        break;
      case GLFW_KEY_A:
        doc_.edit([&] { doc_.cut().shading.markClipSurface = !doc_.scene().shading.markClipSurface; });
        break;
      case GLFW_KEY_F2:
      case GLFW_KEY_F3:
      case GLFW_KEY_F4:
      case GLFW_KEY_F5:
      case GLFW_KEY_F6: {
        const char* names[] = {"ct-soft-tissue", "ct-bone", "ct-angio", "mr-default", "grayscale"};
        view.tf = TransferFunction::preset(names[key - GLFW_KEY_F2]);
        if (key == GLFW_KEY_F5 || key == GLFW_KEY_F6) {
          // MR and grey presets are relative: spread them over the data's range.
          view.tf.window = data_->range.max - data_->range.min;
          view.tf.level = 0.5 * (data_->range.max + data_->range.min);
        }
        message(std::string("transfer function: ") + names[key - GLFW_KEY_F2]);
        doc_.touch();
        break;
      }
      case GLFW_KEY_F7:
        view.tf = dataTf_;
        message("transfer function from the data: " + dataTf_.presetName);
        doc_.touch();
        break;
      case GLFW_KEY_P:
      case GLFW_KEY_F12:
        ++screenshotsPending_;
        break;
      case GLFW_KEY_TAB:
        sliceAxis_ = SliceAxis((int(sliceAxis_) + 1) % 3);
        sliceIndex_ = sliceCount(*data_, sliceAxis_) / 2;
        break;
      case GLFW_KEY_PAGE_UP:
        sliceIndex_ = std::min(sliceCount(*data_, sliceAxis_) - 1, sliceIndex_ + 1);
        break;
      case GLFW_KEY_PAGE_DOWN:
        sliceIndex_ = std::max(0, sliceIndex_ - 1);
        break;
      default:
        break;
    }
  } catch (const std::exception& e) {
    message(e.what(), true);
  }
}

void ViewerApp::onButton(int button, int action, int mods) {
  record({0, EventType::Button, 0, button, action, mods, mx_, my_});
  mods_ = mods;
  lastInput_ = Clock::now();
  if (button < 0 || button > 2) return;
  buttons_[button] = action == GLFW_PRESS;
  if (!data_) return;
  if (action == GLFW_PRESS) {
    pressX_ = mx_;
    pressY_ = my_;
    if (pane3d_.contains(mx_, my_)) {
      const int h = button == GLFW_MOUSE_BUTTON_LEFT ? handleAt(mx_, my_) : 0;
      if (h != 0 ||
          (button == GLFW_MOUSE_BUTTON_LEFT && (mods & GLFW_MOD_CONTROL) && !doc_.scene().clip.objects.empty())) {
        drag_ = h == 2 ? Drag::Rotate : h == 3 ? Drag::Scale : Drag::Translate;
        doc_.beginEdit();
      } else if (button == GLFW_MOUSE_BUTTON_MIDDLE || (button == GLFW_MOUSE_BUTTON_LEFT && (mods & GLFW_MOD_SHIFT))) {
        drag_ = Drag::Pan;
      } else if (button == GLFW_MOUSE_BUTTON_RIGHT) {
        drag_ = Drag::WindowLevel;
      } else {
        drag_ = Drag::Orbit;
      }
    } else if (paneSlice_.contains(mx_, my_) && button == GLFW_MOUSE_BUTTON_LEFT) {
      const Rect r = sliceRect(paneSlice_, sliceImage_);
      if (r.contains(mx_, my_) && !doc_.scene().clip.objects.empty()) {
        const double col = (mx_ - r.x) / r.w * sliceImage_.width - 0.5,
                     row = (my_ - r.y) / r.h * sliceImage_.height - 0.5;
        const glm::dvec3 world = data_->grid.toWorld(sliceToIndex(*data_, sliceAxis_, sliceIndex_, col, row));
        const glm::dvec3 c = objectWorldCentre();
        doc_.edit([&] { doc_.translateObject(active_, world - c); });
        message("clip object centred at the clicked slice point");
      } else if (doc_.scene().clip.objects.empty()) {
        message("no clip object to place: C, N or M makes one");
      }
    } else if (paneList_.contains(mx_, my_) && button == GLFW_MOUSE_BUTTON_LEFT) {
      const int lh = canvas_->lineHeight() + 4;
      const int row = int((my_ - paneList_.y - 4) / lh) - 1 + listScroll_;
      if (row >= listScroll_ && row < int(segmentRows_.size())) {
        const int label = segmentRows_[row].first;
        if (mx_ > paneList_.x + paneList_.w - 76) {
          doc_.edit([&] { doc_.cycleVisibility(label); });
        } else {
          if (!(mods & GLFW_MOD_SHIFT)) selection_.clear();
          if (std::find(selection_.begin(), selection_.end(), label) == selection_.end()) selection_.push_back(label);
          doc_.touch();
        }
      }
    }
    return;
  }
  // release
  const bool click = std::abs(mx_ - pressX_) < 4 && std::abs(my_ - pressY_) < 4;
  const Drag d = drag_;
  drag_ = Drag::None;
  if (d == Drag::Translate || d == Drag::Rotate || d == Drag::Scale) {
    doc_.commitEdit();
  } else if (d == Drag::Orbit && click && button == GLFW_MOUSE_BUTTON_LEFT) {
    pick(mx_, my_, mods & GLFW_MOD_SHIFT);
  }
  // An orbit, pan or window / level drag edited the view as it moved (each move touched the
  // document): its release changes nothing, so a refinement begun while the mouse rested
  // goes on.
}

void ViewerApp::onCursor(double x, double y) {
  record({0, EventType::Cursor, 0, 0, 0, 0, x, y});
  lastInput_ = Clock::now();  // hovering moves the keyhole and the highlight: preview first
  const double dx = x - mx_, dy = y - my_;
  mx_ = x;
  my_ = y;
  if (!data_) return;
  if (drag_ == Drag::None) {
    hover(x, y);
    return;
  }
  lastInput_ = Clock::now();
  Camera& cam = doc_.view().camera;
  const Camera::Frame f = cam.frame();
  switch (drag_) {
    case Drag::Orbit:
      cam.azimuthDeg -= 0.4 * dx;
      cam.elevationDeg = std::clamp(cam.elevationDeg + 0.4 * dy, -90.0, 90.0);
      cameraChanged();
      break;
    case Drag::Pan: {
      const double k = mmPerPixelAt(cam.target);
      cam.target += -dx * k * f.right + dy * k * f.up;
      cameraChanged();
      break;
    }
    case Drag::WindowLevel: {
      TransferFunction& tf = doc_.view().tf;
      tf.window = std::max(1e-6, tf.window * std::exp(0.005 * dx));
      tf.level += 0.002 * dy * tf.window * 2.0;
      doc_.touch();
      break;
    }
    case Drag::Translate: {
      const double k = mmPerPixelAt(objectWorldCentre());
      doc_.translateObject(active_, dx * k * f.right - dy * k * f.up);
      break;
    }
    case Drag::Rotate: {
      glm::dvec2 c;
      double ring;
      if (!handleGeometry(c, ring)) break;
      auto onBall = [&](double px, double py) {
        glm::dvec3 v((px - c.x) / ring, -(py - c.y) / ring, 0.0);
        const double r2 = v.x * v.x + v.y * v.y;
        if (r2 > 1.0)
          v /= std::sqrt(r2);
        else
          v.z = std::sqrt(1.0 - r2);
        return v;
      };
      const glm::dvec3 a = onBall(x - dx, y - dy), b = onBall(x, y);
      const glm::dvec3 axisView = glm::cross(a, b);
      const double s = glm::length(axisView);
      if (s < 1e-9) break;
      const double angle = std::atan2(s, glm::dot(a, b));
      const glm::dvec3 axis = glm::normalize(axisView.x * f.right + axisView.y * f.up - axisView.z * f.forward);
      const glm::dmat3 r(glm::rotate(glm::dmat4(1.0), angle, axis));
      doc_.rotateObject(active_, r, objectWorldCentre());
      break;
    }
    case Drag::Scale: {
      glm::dvec2 c;
      double ring;
      if (!handleGeometry(c, ring)) break;
      const double before = glm::length(glm::dvec2(x - dx, y - dy) - c), after = glm::length(glm::dvec2(x, y) - c);
      if (before > 2.0 && after > 2.0) doc_.scaleObject(active_, after / before, objectWorldCentre());
      break;
    }
    default:
      break;
  }
}

void ViewerApp::onScroll(double dx, double dy) {
  record({0, EventType::Scroll, 0, 0, 0, mods_, mx_, my_, dx, dy});
  lastInput_ = Clock::now();
  if (!data_) return;
  if (paneSlice_.contains(mx_, my_)) {
    sliceIndex_ = std::clamp(sliceIndex_ + (dy > 0 ? 1 : -1), 0, sliceCount(*data_, sliceAxis_) - 1);
    return;
  }
  if (paneList_.contains(mx_, my_)) {
    listScroll_ = std::clamp(listScroll_ - (dy > 0 ? 1 : -1) * 3, 0, std::max(0, int(segmentRows_.size()) - 1));
    return;
  }
  if (!pane3d_.contains(mx_, my_)) return;
  Camera& cam = doc_.view().camera;
  const double k = std::pow(0.9, dy);
  cam.distance = std::max(1.0, cam.distance * k);
  cam.orthoHeight *= k;
  cameraChanged();
}

// ---------------------------------------------------------------- the loop

int ViewerApp::run() {
  try {
    window_ = std::make_unique<Window>(opt_.width, opt_.height, "Incise");
  } catch (const std::exception& e) {
    std::cerr << "incise view: " << e.what() << "\n";
    return 1;
  }
  window_->setSink(this);
  std::shared_ptr<const GlyphAtlas> atlas;
  try {
    atlas = std::make_shared<const GlyphAtlas>(GlyphAtlas::defaultFont(), 14);
  } catch (const std::exception& e) {
    fontError_ = e.what();
    std::cerr << "incise view: no overlay text: " << fontError_ << "\n";
  }
  canvas_ = std::make_unique<Canvas>(atlas);
  previewScale_ = opt_.previewScale;
  if (!opt_.replay.empty()) {
    try {
      replay_ = readEventLog(opt_.replay);
    } catch (const std::exception& e) {
      std::cerr << "incise view: " << e.what() << "\n";
      return 1;
    }
  }
  recorded_.width = opt_.width;
  recorded_.height = opt_.height;
  doc_ = Document(opt_.scene);
  restoreAutosave();
  savedRevision_ = doc_.revision();
  {
    const auto& v = doc_.scene().volume;
    window_->setTitle("Incise \u2013 " + (v.phantom.empty() ? v.path : "phantom " + v.phantom));
  }
  layout();
  startLoading();
  auto last = Clock::now();
  while (!window_->shouldClose() && !quit_) {
    const auto frameStart = Clock::now();
    const double dt = seconds(last, frameStart);
    last = frameStart;
    const bool busy = !data_ || clipJob_.running() || warmQueue_.size() > 0 || shownRevision_ != doc_.revision() ||
                      shownQuality_ != Quality::Full;
    Window::waitEvents(busy || !replay_.events.empty() || screenshotsPending_ ? 0.0 : 0.05);
    try {
      pollLoading();
      pollClip();
      pollPreviewClip();
      layout();
      if (data_) {
        const auto now = Clock::now();
        if (doc_.revision() != seenRevision_) {
          seenRevision_ = doc_.revision();
          lastEdit_ = now;
        }
        // An edit abandons the full-quality frame in progress and is drawn as a preview; the
        // refinement starts kSettleSeconds after the last edit (hovering alone does not hold
        // it up; a drag whose mouse stopped counts as stopped, its next move cancels the
        // frame) and casts one band per pass of this loop, so input is handled between two
        // bands.
        const bool settling = seconds(lastEdit_, now) < kSettleSeconds;
        if (refine_.bands && refine_.revision != doc_.revision()) cancelRefinement();
        if (shownRevision_ != doc_.revision()) {
          if (!highlightOnlyChange()) render3d(Quality::Preview);
        } else if (shownQuality_ != Quality::Full && !settling) {
          if (!refineStep()) render3d(Quality::Full);
        } else if (!settling && seconds(lastInput_, now) > 0.3 && !clipJob_.running()) {
          prepareVariants();
        }
        if (!ready_ && shownQuality_ == Quality::Full && !clipJob_.running()) {
          ready_ = true;
          readyAt_ = Clock::now();
        }
        updateSlice();
      }
      if (active_ >= doc_.scene().clip.objects.size()) active_ = 0;
      // While bands are cast the window is redrawn every 0.1 s (and at once after input),
      // not after every band: a redraw of the whole window costs as much as a band here.
      const auto drawNow = Clock::now();
      if (!refine_.bands || lastInput_ > lastDraw_ || seconds(lastDraw_, drawNow) > 0.1) {
        drawFrame();
        lastDraw_ = drawNow;
      }
      feedReplay(dt);
    } catch (const std::exception& e) {
      // Never crash: report and go on with the next frame.
      message(e.what(), true);
      window_->makeCurrent();
    }
    autosaveIfDue();
    if (!opt_.record.empty() && recorded_.events.size() != recordedWritten_ &&
        seconds(recordWrittenAt_, Clock::now()) > 2.0) {
      // The recording is kept on disk as it grows (a killed session keeps its events).
      try {
        writeEventLog(opt_.record, recorded_);
      } catch (const std::exception& e) {
        message(e.what(), true);
        opt_.record.clear();
      }
      recordedWritten_ = recorded_.events.size();
      recordWrittenAt_ = Clock::now();
    }
    frameMs_ = seconds(frameStart, Clock::now()) * 1000.0;
  }
  if (!opt_.record.empty()) {
    try {
      writeEventLog(opt_.record, recorded_);
      std::cout << "events " << opt_.record.string() << std::endl;
    } catch (const std::exception& e) {
      std::cerr << "incise view: " << e.what() << "\n";
    }
  }
  if (opt_.autosave && data_ && doc_.revision() != savedRevision_) {
    try {
      writeSceneFile(autosave_, doc_.scene());
    } catch (const std::exception&) {}
  }
  return loadFailed_ ? 1 : 0;
}

}  // namespace

int runViewer(const ViewerOptions& options) {
  ViewerApp app(options);
  return app.run();
}

}  // namespace incise::viewer
