// incise view: open a case in the workstation window.
#include <cstdio>
#include <iostream>

#include <map>
#include <optional>
#include <set>
#include <stdexcept>

#include "app/scene_file.h"
#include "app/viewer/viewer.h"
#include "app/viewer/viewer_app.h"
#include "io/error.h"
#include "segmentation/geometry_cache.h"

namespace incise::viewer {

namespace {

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// `--flag value`, `--flag=value` and switches; everything else is positional. Kept here
// so `runView` does not depend on which parser the CLI uses.
class Args {
 public:
  Args(const std::vector<std::string>& args, std::set<std::string> valued, std::set<std::string> switches) {
    for (size_t i = 0; i < args.size(); ++i) {
      const std::string& a = args[i];
      if (a == "--help" || a == "-h") {
        help_ = true;
        continue;
      }
      if (a.rfind("--", 0) != 0 || a.size() == 2) {
        positional_.push_back(a);
        continue;
      }
      std::string name = a.substr(2), value;
      const auto eq = name.find('=');
      const bool inlineValue = eq != std::string::npos;
      if (inlineValue) {
        value = name.substr(eq + 1);
        name = name.substr(0, eq);
      }
      if (switches.count(name)) {
        if (inlineValue) throw UsageError("--" + name + " takes no value");
        switches_.insert(name);
      } else if (valued.count(name)) {
        if (!inlineValue) {
          if (i + 1 >= args.size()) throw UsageError("--" + name + " needs a value");
          value = args[++i];
        }
        values_[name] = value;
      } else {
        throw UsageError("unknown option --" + name);
      }
    }
  }
  bool help() const { return help_; }
  bool has(const std::string& f) const { return values_.count(f) || switches_.count(f); }
  std::optional<std::string> get(const std::string& f) const {
    auto it = values_.find(f);
    if (it == values_.end()) return std::nullopt;
    return it->second;
  }
  const std::vector<std::string>& positional() const { return positional_; }
  double number(const std::string& f, double def, double lo, double hi) const {
    auto v = get(f);
    if (!v) return def;
    size_t used = 0;
    double x = 0;
    try {
      x = std::stod(*v, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != v->size() || !(x >= lo && x <= hi))
      throw UsageError("--" + f + ": expected a number in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                       "], got '" + *v + "'");
    return x;
  }
  int integer(const std::string& f, int def, int lo, int hi) const {
    const double x = number(f, def, lo, hi);
    if (x != double(int(x))) throw UsageError("--" + f + ": expected an integer, got '" + *get(f) + "'");
    return int(x);
  }
  void size(const std::string& f, int& w, int& h) const {
    auto v = get(f);
    if (!v) return;
    int a = 0, b = 0;
    char x = 0, extra = 0;
    if (std::sscanf(v->c_str(), "%d%c%d%c", &a, &x, &b, &extra) != 3 || x != 'x' || a <= 0 || b <= 0)
      throw UsageError("--" + f + ": expected WxH (e.g. 1200x760), got '" + *v + "'");
    w = a;
    h = b;
  }

 private:
  std::map<std::string, std::string> values_;
  std::set<std::string> switches_;
  std::vector<std::string> positional_;
  bool help_ = false;
};

constexpr const char* kUsage = R"(usage: incise view [VOLUME | --phantom NAME] [options]

Opens the case in a window: a 3D view (the GL ray caster), a slice pane, the segment list
and an overlay; F1 in the window lists the bindings (docs/viewer.md).

  VOLUME               NIfTI (.nii, .nii.gz), NRRD (.nrrd, .nhdr) or a DICOM folder
  --phantom NAME       fig9 | segmentation | segmentation-aniso | segmentation-oblique
  --labels FILE        label map for the volume
  --series N|UID       DICOM folder with several series
  --scene FILE.json    start from a scene file (its volume unless VOLUME / --phantom is given)
  --mesh FILE          a mesh (OBJ, STL, PLY, OFF, VTK) that M makes the clip object
  --size WxH           window size (default 1200x760)
  --record FILE.json   write the input events (with times) when the window closes
  --replay FILE.json   drive the window from recorded events; at the end write the final
                       scene and a screenshot and close (--stay keeps the window open)
  --screenshot-dir DIR where P / F12 (and a replay) write screenshots (default .)
  --save-scene FILE    where ctrl+S (and the end of a replay) writes the scene
                       (default DIR/<case>.scene.json, DIR/final.scene.json after a replay)
  --state-dir DIR      autosave folder (default $XDG_STATE_HOME/incise/autosave)
  --no-restore         do not restore the last session's cut of this case
  --no-autosave        do not autosave
  --cache DIR          geometry cache for segment meshes (default $XDG_CACHE_HOME/incise); --no-cache
  --preview-scale F    resolution of the preview while dragging (default 0.5)
)";
}  // namespace

int runView(const std::vector<std::string>& args) {
  try {
    Args p(args,
           {"phantom", "labels", "series", "scene", "mesh", "size", "record", "replay", "screenshot-dir", "save-scene",
            "state-dir", "cache", "preview-scale", "phantom-size"},
           {"no-restore", "no-autosave", "no-cache", "stay"});
    if (p.help()) {
      std::cout << kUsage;
      return 0;
    }
    if (p.positional().size() > 1) throw UsageError("expected at most one VOLUME argument");
    if (!p.positional().empty() && p.has("phantom")) throw UsageError("give either VOLUME or --phantom, not both");
    ViewerOptions o;
    if (auto sf = p.get("scene")) {
      o.scene = readSceneFile(*sf);
      o.sceneFromFile = true;
    }
    if (!p.positional().empty() || p.has("phantom")) {
      o.scene.volume = VolumeSource{};
      if (!p.positional().empty())
        o.scene.volume.path = p.positional()[0];
      else
        o.scene.volume.phantom = *p.get("phantom");
    } else if (!p.has("scene")) {
      throw UsageError("expected a VOLUME, --phantom NAME or --scene FILE");
    }
    if (auto v = p.get("labels")) o.scene.volume.labelsPath = *v;
    if (auto v = p.get("series")) o.scene.volume.series = *v;
    o.scene.volume.phantomSize = p.integer("phantom-size", o.scene.volume.phantomSize, 0, 1024);
    p.size("size", o.width, o.height);
    if (o.width < 320 || o.height < 240) throw UsageError("--size: expected at least 320x240");
    if (auto v = p.get("mesh")) o.meshPath = *v;
    if (auto v = p.get("record")) o.record = *v;
    if (auto v = p.get("replay")) o.replay = *v;
    if (auto v = p.get("screenshot-dir")) o.screenshotDir = *v;
    if (auto v = p.get("save-scene")) o.saveScene = *v;
    if (auto v = p.get("state-dir")) o.stateDir = *v;
    o.restore = !p.has("no-restore");
    o.autosave = !p.has("no-autosave");
    o.exitAfterReplay = !p.has("stay");
    o.previewScale = p.number("preview-scale", o.previewScale, 0.1, 1.0);
    if (!p.has("no-cache")) o.cacheDir = p.get("cache").value_or(GeometryCache::defaultDirectory().string());
    return runViewer(o);
  } catch (const UsageError& e) {
    std::cerr << "incise view: " << e.what() << "\n(see incise view --help)\n";
    return 2;
  } catch (const InputError& e) {
    std::cerr << "incise view: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace incise::viewer
