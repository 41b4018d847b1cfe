// The real window under Xvfb (this executable runs inside `xvfb-run -a`): replays of
// recorded-style event files drive `incise view`, and the tests check what it writes.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>

#include "app/scene_data.h"
#include "app/scene_file.h"
#include "app/viewer/events.h"
#include "app/viewer/view_math.h"
#include "io/image_write.h"
#include "segmentation/phantoms.h"
#include "tests/support/image_compare.h"

extern char** environ;

namespace incise::viewer {
namespace {

namespace fs = std::filesystem;

fs::path testDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("incise-viewer-" + name + "-" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string readText(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int run(const std::string& args, const fs::path& out) {
  const std::string cmd =
      std::string(INCISE_EXE) + " " + args + " > " + (out.string() + ".stdout") + " 2> " + (out.string() + ".stderr");
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

constexpr const char* kWindow = "--size 640x420";

struct Layout {
  int x = 0, y = 0, w = 0, h = 0;  // 3D pane
  int row = 0, firstRow = 0, stateX = 0;
};

Layout parseLayout(const std::string& stdoutText) {
  std::smatch m;
  const std::regex re(R"(layout pane3d (\d+) (\d+) (\d+) (\d+) .* row (\d+) first-row (\d+) state-x (\d+))");
  Layout l;
  if (!std::regex_search(stdoutText, m, re)) return l;
  l.x = std::stoi(m[1]);
  l.y = std::stoi(m[2]);
  l.w = std::stoi(m[3]);
  l.h = std::stoi(m[4]);
  l.row = std::stoi(m[5]);
  l.firstRow = std::stoi(m[6]);
  l.stateX = std::stoi(m[7]);
  return l;
}

// Events written as the replay format expects, 50 ms apart.
class Events {
 public:
  Events& key(const std::string& k, const std::string& mods = "") {
    add("\"type\":\"key\",\"key\":\"" + k + "\",\"action\":\"press\"" + modsOf(mods));
    return add("\"type\":\"key\",\"key\":\"" + k + "\",\"action\":\"release\"" + modsOf(mods));
  }
  Events& cursor(double x, double y) { return add("\"type\":\"cursor\"," + at(x, y)); }
  Events& click(double x, double y, const std::string& mods = "") {
    cursor(x, y);
    add("\"type\":\"button\",\"button\":\"left\",\"action\":\"press\"," + at(x, y) + modsOf(mods));
    return add("\"type\":\"button\",\"button\":\"left\",\"action\":\"release\"," + at(x, y) + modsOf(mods));
  }
  Events& press(double x, double y, const std::string& mods = "") {
    cursor(x, y);
    return add("\"type\":\"button\",\"button\":\"left\",\"action\":\"press\"," + at(x, y) + modsOf(mods));
  }
  Events& release(double x, double y) {
    return add("\"type\":\"button\",\"button\":\"left\",\"action\":\"release\"," + at(x, y));
  }
  Events& waitIdle() { return add("\"type\":\"wait_idle\""); }
  Events& waitRefining() { return add("\"type\":\"wait_refining\""); }
  Events& at(double t) {
    t_ = t;
    return *this;
  }
  void write(const fs::path& p) const {
    std::ofstream(p) << "{\"format\":\"incise-events\",\"version\":1,\"events\":[\n" << body_ << "\n]}\n";
  }

 private:
  static std::string at(double x, double y) { return "\"x\":" + std::to_string(x) + ",\"y\":" + std::to_string(y); }
  static std::string modsOf(const std::string& m) { return m.empty() ? "" : ",\"mods\":[\"" + m + "\"]"; }
  Events& add(const std::string& e) {
    t_ += 0.05;
    body_ += std::string(body_.empty() ? "" : ",\n") + "{\"t\":" + std::to_string(t_) + "," + e + "}";
    return *this;
  }
  std::string body_;
  double t_ = 0.0;
};

// The window as it opens (no events): its layout and its camera.
struct Probe {
  Layout layout;
  Scene scene;
};
Probe probe(const fs::path& dir) {
  Events().waitIdle().write(dir / "probe.json");
  const int rc = run(std::string("view --phantom segmentation --no-cache --no-restore --no-autosave ") + kWindow +
                         " --replay " + (dir / "probe.json").string() + " --screenshot-dir " + (dir / "probe").string(),
                     dir / "probe");
  EXPECT_EQ(rc, 0) << readText(dir / "probe.stderr");
  Probe p;
  p.layout = parseLayout(readText(dir / "probe.stdout"));
  p.scene = readSceneFile(dir / "probe" / "final.scene.json");
  return p;
}

glm::dvec2 windowPixel(const Probe& p, const glm::dvec3& world) {
  glm::dvec2 px;
  EXPECT_TRUE(projectToPixel(p.scene.camera, world, p.layout.w, p.layout.h, px));
  return px + glm::dvec2(p.layout.x + 0.5, p.layout.y + 0.5);
}

// The list row of a label (rows: the labels present, in order; the phantom's are 1..6).
double rowY(const Layout& l, int label) { return l.firstRow + (label - 1) * l.row + 0.5 * l.row; }

const glm::dvec3 kLiver(-28, 5, 10), kKidney(30, 20, -10), kCapsule(-20, -30, -30);

TEST(ViewerWindow, ScenarioCutRotateImpregnationUndoSave) {
  const fs::path dir = testDir("scenario");
  const Probe p = probe(dir);
  ASSERT_GT(p.layout.w, 0) << "no layout line in " << readText(dir / "probe.stdout");
  const glm::dvec2 liver = windowPixel(p, kLiver);
  Events ev;
  ev.waitIdle()
      .click(p.layout.stateX + 20, rowY(p.layout, 1))  // ghost the body (shown -> ghosted)
      .waitIdle()
      .click(liver.x, liver.y)  // pick the liver
      .key("C")                 // the selection cuts
      .waitIdle()
      .press(p.layout.x + 12, p.layout.y + 12)  // orbit by 30 degrees (0.4 degrees per pixel)
      .cursor(p.layout.x + 37, p.layout.y + 12)
      .cursor(p.layout.x + 62, p.layout.y + 12)
      .cursor(p.layout.x + 87, p.layout.y + 12)
      .release(p.layout.x + 87, p.layout.y + 12)
      .waitIdle()
      .key("I")  // impregnation
      .waitIdle()
      .key("Z", "ctrl")                          // undo it
      .cursor(10, p.layout.y + p.layout.h + 10)  // off the volume: no hover highlight
      .waitIdle()
      .key("S", "ctrl");
  ev.write(dir / "scenario.json");
  const fs::path saved = dir / "saved.scene.json";
  ASSERT_EQ(run(std::string("view --phantom segmentation --no-cache --no-restore --state-dir ") +
                    (dir / "state").string() + " " + kWindow + " --replay " + (dir / "scenario.json").string() +
                    " --screenshot-dir " + (dir / "out").string() + " --save-scene " + saved.string(),
                dir / "scenario"),
            0)
      << readText(dir / "scenario.stderr");
  const std::string out = readText(dir / "scenario.stdout");
  EXPECT_NE(out.find("label 2 'liver'"), std::string::npos) << out;

  const Scene s = readSceneFile(saved);
  ASSERT_EQ(s.clip.objects.size(), 1u);
  EXPECT_EQ(s.clip.objects[0].labels, std::vector<int>{2});
  EXPECT_EQ(s.clip.mode, ClipMode::Cut);
  EXPECT_EQ(s.clip.technique, ClipTechnique::VoxelDistance);
  ASSERT_EQ(s.segments.size(), 1u);
  EXPECT_EQ(s.segments[0].label, 1);
  EXPECT_EQ(s.segments[0].visibility, SegmentVisibility::Ghosted);
  EXPECT_EQ(s.shading.clipSurface, ClipSurfaceModel::None);  // impregnation undone
  EXPECT_FALSE(s.shading.enabled);
  EXPECT_NEAR(s.camera.azimuthDeg, p.scene.camera.azimuthDeg - 30.0, 1e-9);
  EXPECT_NEAR(s.camera.elevationDeg, p.scene.camera.elevationDeg, 1e-9);
  EXPECT_EQ(s.render.width, p.layout.w);
  EXPECT_EQ(s.render.height, p.layout.h);
  {  // opened without a scene: half the smallest voxel spacing where that is coarser than 0.5 mm
    Scene ph;
    ph.volume.phantom = "segmentation";
    const glm::dvec3 sp = loadSceneData(ph).data.grid.spacing;
    EXPECT_DOUBLE_EQ(s.render.stepMm, std::max(0.5, 0.5 * std::min({sp.x, sp.y, sp.z})));
  }

  // The window's last frame (3D pane, read back from the window) against the offscreen
  // renderer on the saved scene. Both are 8-bit: the window quantizes the float image
  // when it draws it, the PNG writer when it writes it, so a pixel may differ by 1/255
  // (2/255 where the two roundings fall on different sides).
  ASSERT_EQ(
      run("render --no-cache --scene " + saved.string() + " --out " + (dir / "offscreen.png").string(), dir / "render"),
      0)
      << readText(dir / "render.stderr");
  const ImageRGBA window = readPng(dir / "out" / "final.png");
  const ImageRGBA offscreen = readPng(dir / "offscreen.png");
  ASSERT_EQ(window.width, offscreen.width);
  ASSERT_EQ(window.height, offscreen.height);
  const test::ImageError err = test::compareImages(window, offscreen, 2.5 / 255.0);
  const bool failed = err.maxError > 2.5 / 255.0 || err.rmse > 1.0 / 255.0;
  std::cout << "window vs offscreen: max " << err.maxError * 255.0 << "/255, rmse " << err.rmse * 255.0 << "/255\n";
  EXPECT_FALSE(failed) << test::reportImages("viewer-scenario", window, offscreen, err, failed);
  test::keepArtifact("viewer-scenario-window", readPng(dir / "out" / "final-window.png"));
}

TEST(ViewerWindow, KilledMidCutRestoresTheCut) {
  const fs::path dir = testDir("kill");
  const Probe p = probe(dir);
  ASSERT_GT(p.layout.w, 0);
  const glm::dvec2 liver = windowPixel(p, kLiver);
  Events ev;
  ev.waitIdle()
      .click(p.layout.stateX + 20, rowY(p.layout, 1))
      .click(liver.x, liver.y)
      .key("C")
      .waitIdle()
      .press(p.layout.x + 20, p.layout.y + 20, "ctrl")  // drag the cut: ctrl+left moves the clip object
      .cursor(p.layout.x + 30, p.layout.y + 20)
      .cursor(p.layout.x + 40, p.layout.y + 20)
      .cursor(p.layout.x + 50, p.layout.y + 20)
      .at(600.0)
      .cursor(p.layout.x + 60, p.layout.y + 20);  // never reached: the button stays down
  ev.write(dir / "kill.json");
  const fs::path state = dir / "state";
  const std::string exe = INCISE_EXE;
  std::vector<std::string> args = {exe,
                                   "view",
                                   "--phantom",
                                   "segmentation",
                                   "--no-cache",
                                   "--size",
                                   "640x420",
                                   "--state-dir",
                                   state.string(),
                                   "--no-restore",
                                   "--replay",
                                   (dir / "kill.json").string(),
                                   "--screenshot-dir",
                                   (dir / "out").string()};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, (dir / "kill.stdout").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, (dir / "kill.stderr").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, exe.c_str(), &fa, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&fa);
  // Wait for the autosave of the moved cut (the drag is still open), then kill -9.
  std::optional<Scene> autosaved;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(300);
  while (!autosaved && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    int status = 0;
    ASSERT_EQ(waitpid(pid, &status, WNOHANG), 0) << "the viewer exited early: " << readText(dir / "kill.stderr");
    if (!fs::exists(state)) continue;
    for (const auto& f : fs::directory_iterator(state)) {
      if (f.path().extension() != ".json") continue;
      try {
        Scene s = readSceneFile(f.path());
        if (s.clip.objects.size() == 1 && s.clip.objects[0].labels == std::vector<int>{2} &&
            glm::length(glm::dvec3(s.clip.objects[0].transform[3])) > 0.0) {
          // Wait for the drag's last step to be saved too (the transform stops changing).
          std::this_thread::sleep_for(std::chrono::milliseconds(2500));
          autosaved = readSceneFile(f.path());
        }
      } catch (const std::exception&) {
        // a half-written file would be a failure of the atomic write: readSceneFile reports it
        ADD_FAILURE() << "autosave not readable: " << f.path();
      }
    }
  }
  ASSERT_TRUE(autosaved) << "no autosave of the cut within 300 s: " << readText(dir / "kill.stderr");
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, WNOHANG), 0) << "the viewer must still be mid-drag when killed";
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));

  // Reopen the same case: the cut comes back.
  Events().waitIdle().write(dir / "reopen.json");
  ASSERT_EQ(run(std::string("view --phantom segmentation --no-cache ") + kWindow + " --state-dir " + state.string() +
                    " --replay " + (dir / "reopen.json").string() + " --screenshot-dir " + (dir / "out2").string() +
                    " --save-scene " + (dir / "restored.json").string(),
                dir / "reopen"),
            0)
      << readText(dir / "reopen.stderr");
  EXPECT_NE(readText(dir / "reopen.stderr").find("restored the last session's cut"), std::string::npos);
  const Scene r = readSceneFile(dir / "restored.json");
  ASSERT_EQ(r.clip.objects.size(), 1u);
  EXPECT_EQ(r.clip.objects[0].labels, std::vector<int>{2});
  EXPECT_EQ(r.clip.mode, ClipMode::Cut);
  for (int c = 0; c < 4; ++c)
    for (int k = 0; k < 4; ++k)
      EXPECT_NEAR(r.clip.objects[0].transform[c][k], autosaved->clip.objects[0].transform[c][k], 1e-9);
  // The drag moved the object along the view's right axis by 30 pixels' worth of mm.
  EXPECT_GT(glm::length(glm::dvec3(r.clip.objects[0].transform[3])), 5.0);
  ASSERT_EQ(r.segments.size(), 1u);
  EXPECT_EQ(r.segments[0].visibility, SegmentVisibility::Ghosted);
}

// The first segment along the pixel's ray that the soft-tissue window shows, from the
// phantom's analytic anatomy (independent of the label volume the viewer marches).
int expectedLabel(const Probe& p, glm::dvec2 windowPx, bool bodyCutAway) {
  const Phantom ph = makePhantom("segmentation");
  glm::dvec3 o, d;
  p.scene.camera.ray(windowPx.x - 0.5 - p.layout.x, windowPx.y - 0.5 - p.layout.y, p.layout.w, p.layout.h, o, d);
  for (double t = 0.0; t < 2000.0; t += 0.1) {
    const glm::dvec3 x = o + t * d;
    if (glm::any(glm::greaterThan(glm::abs(x), glm::dvec3(80.0)))) continue;  // outside the 160 mm volume
    int label = 0;
    for (const auto& s : ph.segments)
      if (s.sdf(x) < 0.0) label = s.label;
    if (label == 1 && bodyCutAway) continue;
    if (label == 4) continue;  // bowel (-100 HU) is transparent in the soft-tissue window
    if (label != 0) return label;
  }
  return 0;
}

TEST(ViewerWindow, PickReportsTheSegmentAtKnownPixels) {
  const fs::path dir = testDir("pick");
  const Probe p = probe(dir);
  ASSERT_GT(p.layout.w, 0);
  writeSceneFile(dir / "start.json", p.scene);
  struct Case {
    glm::dvec2 px;
    bool bodyCutAway;
  };
  std::vector<Case> cases = {
      {windowPixel(p, glm::dvec3(0.0)), false}, {glm::dvec2(p.layout.x + 3.5, p.layout.y + 3.5), false},
      {windowPixel(p, kLiver), true},           {windowPixel(p, kKidney), true},
      {windowPixel(p, kCapsule), true},         {windowPixel(p, kLiver + glm::dvec3(0, 0, 20)), true}};
  Events ev;
  ev.waitIdle();
  for (size_t i = 0; i < cases.size(); ++i) {
    if (i == 2) {  // cut the body away: shown -> ghosted -> cut away
      ev.click(p.layout.stateX + 20, rowY(p.layout, 1)).click(p.layout.stateX + 20, rowY(p.layout, 1)).waitIdle();
    }
    ev.click(cases[i].px.x, cases[i].px.y);
  }
  ev.write(dir / "pick.json");
  ASSERT_EQ(run("view --scene " + (dir / "start.json").string() + " --no-cache --no-restore --no-autosave " + kWindow +
                    " --replay " + (dir / "pick.json").string() + " --screenshot-dir " + (dir / "out").string() +
                    " --record " + (dir / "recorded.json").string(),
                dir / "pick"),
            0)
      << readText(dir / "pick.stderr");
  const std::string out = readText(dir / "pick.stdout");
  std::vector<int> picked;
  const std::regex re(R"(pick -?\d+ -?\d+: (nothing|label (\d+)))");
  for (auto it = std::sregex_iterator(out.begin(), out.end(), re); it != std::sregex_iterator(); ++it)
    picked.push_back((*it)[2].matched ? std::stoi((*it)[2]) : 0);
  ASSERT_EQ(picked.size(), cases.size()) << out;
  const char* names[] = {"background", "body", "liver", "kidney", "bowel", "capsule", "nodule"};
  for (size_t i = 0; i < cases.size(); ++i) {
    const int want = expectedLabel(p, cases[i].px, cases[i].bodyCutAway);
    EXPECT_EQ(picked[i], want) << "pixel " << cases[i].px.x << "," << cases[i].px.y << ": expected " << names[want];
  }
  // Recording while replaying writes the same input back: every button event, in order.
  const EventLog replayed = readEventLog(dir / "pick.json"), recorded = readEventLog(dir / "recorded.json");
  auto buttons = [](const EventLog& l) {
    std::vector<std::tuple<int, double, double>> b;
    for (const auto& e : l.events)
      if (e.type == EventType::Button) b.emplace_back(e.action, e.x, e.y);
    return b;
  };
  EXPECT_EQ(buttons(recorded), buttons(replayed));
  // The set covers the body, the background and three organs.
  EXPECT_EQ(picked[0], 1);
  EXPECT_EQ(picked[1], 0);
  EXPECT_EQ(picked[2], 2);
}

}  // namespace
}  // namespace incise::viewer

namespace incise::viewer {
namespace {

TEST(ViewerWindow, BadInputIsReportedWithoutCrashing) {
  const fs::path dir = testDir("bad");
  Events().waitIdle().write(dir / "wait.json");
  // A case that does not load: the window reports it and a replay ends with exit code 1.
  EXPECT_EQ(run("view " + (dir / "missing.nii.gz").string() + " --no-autosave " + kWindow + " --replay " +
                    (dir / "wait.json").string() + " --screenshot-dir " + (dir / "out").string(),
                dir / "missing"),
            1);
  EXPECT_NE(readText(dir / "missing.stderr").find("cannot open the case: " + (dir / "missing.nii.gz").string()),
            std::string::npos)
      << readText(dir / "missing.stderr");
  EXPECT_FALSE(fs::exists(dir / "out" / "final.scene.json"));
  // A malformed event file names the file and the field.
  std::ofstream(dir / "bad.json")
      << R"({"format":"incise-events","version":1,"events":[{"type":"button","button":"thumb"}]})";
  EXPECT_EQ(run("view --phantom segmentation --no-autosave " + std::string(kWindow) + " --replay " +
                    (dir / "bad.json").string(),
                dir / "badevents"),
            1);
  EXPECT_NE(readText(dir / "badevents.stderr")
                .find((dir / "bad.json").string() + ": events[0].button: expected left, right or middle, got 'thumb'"),
            std::string::npos)
      << readText(dir / "badevents.stderr");
  // Usage errors: exit code 2 and the reason.
  EXPECT_EQ(run("view --phantom segmentation --size 12", dir / "usage"), 2);
  EXPECT_NE(readText(dir / "usage.stderr").find("--size: expected WxH"), std::string::npos);
}

}  // namespace
}  // namespace incise::viewer

namespace incise::viewer {
namespace {

TEST(ViewerWindow, ShapeIsPlacedByASliceClickAndTechniqueSwitchesUndo) {
  const fs::path dir = testDir("shape");
  const Probe p = probe(dir);
  std::smatch m;
  const std::string text = readText(dir / "probe.stdout");
  ASSERT_TRUE(
      std::regex_search(text, m, std::regex(R"(slice-image (\d+) (\d+) (\d+) (\d+) of (\d+)x(\d+) slice (\d+))")))
      << text;
  const double rx = std::stod(m[1]), ry = std::stod(m[2]), rw = std::stod(m[3]), rh = std::stod(m[4]);
  const int cols = std::stoi(m[5]), rows = std::stoi(m[6]), slice = std::stoi(m[7]);
  const int col = 60, row = 20;  // a slice pixel away from the centre
  Events ev;
  ev.waitIdle()
      .key("N")  // a sphere at the volume centre (nothing picked yet)
      .waitIdle()
      .click(rx + (col + 0.5) * rw / cols, ry + (row + 0.5) * rh / rows)  // centre it there
      .waitIdle()
      .key("T")  // analytic -> ray-depth
      .waitIdle()
      .key("Z", "ctrl")  // back to analytic, the placement stays
      .cursor(10, p.layout.y + p.layout.h + 10)
      .waitIdle();
  ev.write(dir / "shape.json");
  ASSERT_EQ(run(std::string("view --phantom segmentation --no-cache --no-restore --no-autosave ") + kWindow +
                    " --replay " + (dir / "shape.json").string() + " --screenshot-dir " + (dir / "out").string(),
                dir / "shape"),
            0)
      << readText(dir / "shape.stderr");
  EXPECT_NE(readText(dir / "shape.stderr").find("technique: ray-depth"), std::string::npos);
  const Scene s = readSceneFile(dir / "out" / "final.scene.json");
  ASSERT_EQ(s.clip.objects.size(), 1u);
  ASSERT_TRUE(s.clip.objects[0].shape);
  EXPECT_EQ(s.clip.objects[0].shape->kind, ShapeKind::Sphere);
  EXPECT_EQ(s.clip.technique, ClipTechnique::Analytic);
  const Phantom ph = makePhantom("segmentation");
  const glm::dvec3 want = ph.volume.grid().toWorld(glm::dvec3(col, row, slice));  // axial: i = col, j = row
  const glm::dvec3 got(s.clip.objects[0].transform * glm::dvec4(s.clip.objects[0].shape->centre, 1.0));
  EXPECT_NEAR(glm::length(got - want), 0.0, 1e-6) << got.x << "," << got.y << "," << got.z;
}

}  // namespace
}  // namespace incise::viewer

namespace incise::viewer {
namespace {

// Responsiveness: the full-quality frame is cast in bands between input polls, so a drag
// that starts while it refines is handled then (the refinement is abandoned, not finished
// first); the frame drawn at the end is still exactly `incise render --scene` of the saved
// scene. The keyhole is the cone from the eye (a mesh, ray-depth clipping) over the liver.
TEST(ViewerWindow, InputIsHandledWhileAFullQualityFrameRefines) {
  const fs::path dir = testDir("refine");
  const Probe p = probe(dir);
  ASSERT_GT(p.layout.w, 0) << "no layout line in " << readText(dir / "probe.stdout");
  const glm::dvec2 liver = windowPixel(p, kLiver);
  const double y = p.layout.y + 12;
  Events ev;
  ev.waitIdle()
      .key("K")  // keyhole: cylinder
      .key("K")  // ... cone
      .cursor(liver.x, liver.y)
      .cursor(liver.x + 1, liver.y)  // hovering places the cone's ray
      .waitIdle()
      .key("L")  // light on: a new full-quality frame to refine
      .waitRefining()
      .press(p.layout.x + 12, y)  // orbit by 16 degrees while it refines
      .cursor(p.layout.x + 22, y)
      .cursor(p.layout.x + 32, y)
      .cursor(p.layout.x + 42, y)
      .cursor(p.layout.x + 52, y)
      .release(p.layout.x + 52, y)
      .cursor(10, p.layout.y + p.layout.h + 10)  // off the 3D view: no hover highlight
      .waitIdle();
  ev.write(dir / "refine.json");
  const fs::path saved = dir / "saved.scene.json";
  // --step 0.5: a full-quality frame long enough (several bands) for the drag to arrive mid-frame.
  ASSERT_EQ(
      run(std::string("view --phantom segmentation --step 0.5 --no-cache --no-restore --no-autosave --state-dir ") +
              (dir / "state").string() + " " + kWindow + " --replay " + (dir / "refine.json").string() +
              " --screenshot-dir " + (dir / "out").string() + " --save-scene " + saved.string(),
          dir / "refine"),
      0)
      << readText(dir / "refine.stderr");
  const std::string out = readText(dir / "refine.stdout");
  const std::string err = readText(dir / "refine.stderr");
  EXPECT_EQ(err.find("error"), std::string::npos) << err;
  // The drag arrived mid-frame: the refinement was abandoned part of the way down. The second
  // keyhole key may cancel the first one's frame before its first band (row 0): look for the
  // cancellation part of the way down among all of them.
  const std::regex cancelled(R"(refinement cancelled at row (\d+) of (\d+) by an edit)");
  int midFrame = 0;
  for (auto it = std::sregex_iterator(out.begin(), out.end(), cancelled); it != std::sregex_iterator(); ++it) {
    const int row = std::stoi((*it)[1]), rows = std::stoi((*it)[2]);
    EXPECT_EQ(rows, p.layout.h) << out;
    EXPECT_LT(row, rows) << out;
    if (row > 0) ++midFrame;
  }
  EXPECT_GE(midFrame, 1) << out;
  EXPECT_NE(out.find("full quality " + std::to_string(p.layout.w) + "x" + std::to_string(p.layout.h)),
            std::string::npos)
      << out;

  // The scene reflects the drag and the cone.
  const Scene s = readSceneFile(saved);
  EXPECT_NEAR(s.camera.azimuthDeg, p.scene.camera.azimuthDeg - 0.4 * 40.0, 1e-9);
  EXPECT_TRUE(s.shading.enabled);
  EXPECT_EQ(s.clip.technique, ClipTechnique::RayDepth);
  EXPECT_EQ(s.clip.mode, ClipMode::Cut);
  ASSERT_EQ(s.clip.objects.size(), 1u);
  EXPECT_EQ(fs::path(s.clip.objects[0].meshPath).filename(), "keyhole-cone.obj");

  ASSERT_EQ(
      run("render --no-cache --scene " + saved.string() + " --out " + (dir / "offscreen.png").string(), dir / "render"),
      0)
      << readText(dir / "render.stderr");
  const ImageRGBA window = readPng(dir / "out" / "final.png");
  const ImageRGBA offscreen = readPng(dir / "offscreen.png");
  ASSERT_EQ(window.width, offscreen.width);
  ASSERT_EQ(window.height, offscreen.height);
  const test::ImageError e = test::compareImages(window, offscreen, 2.5 / 255.0);
  const bool failed = e.maxError > 2.5 / 255.0 || e.rmse > 1.0 / 255.0;
  std::cout << "window vs offscreen: max " << e.maxError * 255.0 << "/255, rmse " << e.rmse * 255.0 << "/255\n";
  EXPECT_FALSE(failed) << test::reportImages("viewer-refine", window, offscreen, e, failed);
  // The cone really cut: the offscreen image of the same scene without it differs.
  Scene noCone = s;
  noCone.clip.objects.clear();
  noCone.clip.technique = ClipTechnique::None;
  writeSceneFile(dir / "nocone.scene.json", noCone);
  ASSERT_EQ(run("render --no-cache --scene " + (dir / "nocone.scene.json").string() + " --out " +
                    (dir / "nocone.png").string(),
                dir / "render-nocone"),
            0)
      << readText(dir / "render-nocone.stderr");
  const test::ImageError cut = test::compareImages(readPng(dir / "nocone.png"), offscreen, 2.5 / 255.0);
  EXPECT_GT(cut.maxError, 0.1) << "the cone keyhole cut nothing";
  test::keepArtifact("viewer-refine-window", readPng(dir / "out" / "final-window.png"));
}

// A drag of the camera over a concave segment cut by ray-depth clipping (the liver, 6272
// triangles, above the preview's budget) previews with the simplified clip mesh
// (app/viewer/preview_clip.h) and the full-quality frame after it peels the exact one: the
// window's last frame matches `incise render` of the saved scene. Before the drag, hovering
// over the kidney and off it again recasts only the kidney's rectangle at full quality
// (no preview), each time: the image after it is `incise render`'s of the start scene.
TEST(ViewerWindow, ADragPreviewsTheSimplifiedClipAndFullQualityIsExact) {
  const fs::path dir = testDir("simplified");
  const Probe p = probe(dir);
  ASSERT_GT(p.layout.w, 0) << "no layout line in " << readText(dir / "probe.stdout");
  Scene start = p.scene;
  ClipObject liver;
  liver.labels = {2};
  start.clip.objects = {liver};
  start.clip.technique = ClipTechnique::RayDepth;
  start.clip.mode = ClipMode::Cut;
  start.shading.enabled = true;
  start.shading.lights = {Light{}};
  start.shading.clipSurface = ClipSurfaceModel::Skin;
  writeSceneFile(dir / "start.scene.json", start);
  const double y = p.layout.y + 12;
  const glm::dvec2 kidney = windowPixel(p, kKidney);
  Events ev;
  ev.waitIdle()
      .cursor(kidney.x, kidney.y)  // highlight the kidney
      .waitIdle()
      .key("P")                    // shot-001: highlighted
      .waitIdle()                  // until it is written
      .cursor(p.layout.x + 12, y)  // off it (the background)
      .waitIdle()
      .key("P")  // shot-002: as before the highlight
      .waitIdle()
      .press(p.layout.x + 12, y);  // orbit by 24 degrees
  for (int i = 1; i <= 6; ++i) ev.cursor(p.layout.x + 12 + 10 * i, y);
  ev.release(p.layout.x + 72, y).cursor(10, p.layout.y + p.layout.h + 10).waitIdle();
  ev.write(dir / "drag.json");
  const fs::path saved = dir / "saved.scene.json";
  ASSERT_EQ(run("view --scene " + (dir / "start.scene.json").string() +
                    " --no-cache --no-restore --no-autosave --state-dir " + (dir / "state").string() + " " + kWindow +
                    " --replay " + (dir / "drag.json").string() + " --screenshot-dir " + (dir / "out").string() +
                    " --save-scene " + saved.string(),
                dir / "drag"),
            0)
      << readText(dir / "drag.stderr");
  const std::string out = readText(dir / "drag.stdout");
  const std::string err = readText(dir / "drag.stderr");
  EXPECT_EQ(err.find("error"), std::string::npos) << err;
  // The full-quality frame after the drag counts the previews drawn since the one before.
  std::smatch m;
  const std::regex line(
      R"(full quality \d+x\d+ in \d+ bands, .*; (\d+) previews before it \((\d+) with the simplified clip\))");
  int simplified = 0;
  for (auto it = std::sregex_iterator(out.begin(), out.end(), line); it != std::sregex_iterator(); ++it)
    simplified += std::stoi((*it)[2]);
  EXPECT_GT(simplified, 0) << out;
  // The two highlight changes: a rectangle well inside the pane each (the phantom's kidneys,
  // both sides of the spine, are one label: measured 294x269 of 440x380).
  const std::regex recast(R"(highlight recast (\d+)x(\d+) at \d+,\d+ of (\d+)x(\d+))");
  int recasts = 0;
  for (auto it = std::sregex_iterator(out.begin(), out.end(), recast); it != std::sregex_iterator(); ++it) {
    EXPECT_LT(std::stoi((*it)[1]) * std::stoi((*it)[2]), std::stoi((*it)[3]) * std::stoi((*it)[4]) * 3 / 4) << out;
    ++recasts;
  }
  EXPECT_EQ(recasts, 2) << out;
  ASSERT_EQ(
      run("render --no-cache --scene " + (dir / "start.scene.json").string() + " --out " + (dir / "start.png").string(),
          dir / "render-start"),
      0)
      << readText(dir / "render-start.stderr");
  const ImageRGBA unlit = readPng(dir / "start.png");
  const ImageRGBA highlighted = readPng(dir / "out" / "shot-001.png");
  const ImageRGBA back = readPng(dir / "out" / "shot-002.png");
  const test::ImageError h = test::compareImages(highlighted, unlit, 2.5 / 255.0);
  EXPECT_GT(h.maxError, 0.1) << "the highlight does not show";
  const test::ImageError b = test::compareImages(back, unlit, 2.5 / 255.0);
  std::cout << "after the highlight vs offscreen: max " << b.maxError * 255.0 << "/255, rmse " << b.rmse * 255.0
            << "/255\n";
  EXPECT_FALSE(b.maxError > 2.5 / 255.0 || b.rmse > 1.0 / 255.0)
      << test::reportImages("viewer-highlight-back", back, unlit, b, true);

  const Scene s = readSceneFile(saved);
  EXPECT_NEAR(s.camera.azimuthDeg, p.scene.camera.azimuthDeg - 0.4 * 60.0, 1e-9);
  EXPECT_EQ(s.clip.technique, ClipTechnique::RayDepth);
  ASSERT_EQ(
      run("render --no-cache --scene " + saved.string() + " --out " + (dir / "offscreen.png").string(), dir / "render"),
      0)
      << readText(dir / "render.stderr");
  const ImageRGBA window = readPng(dir / "out" / "final.png");
  const ImageRGBA offscreen = readPng(dir / "offscreen.png");
  ASSERT_EQ(window.width, offscreen.width);
  ASSERT_EQ(window.height, offscreen.height);
  const test::ImageError e = test::compareImages(window, offscreen, 2.5 / 255.0);
  const bool failed = e.maxError > 2.5 / 255.0 || e.rmse > 1.0 / 255.0;
  std::cout << "window vs offscreen: max " << e.maxError * 255.0 << "/255, rmse " << e.rmse * 255.0 << "/255\n";
  EXPECT_FALSE(failed) << test::reportImages("viewer-simplified", window, offscreen, e, failed);
}

}  // namespace
}  // namespace incise::viewer
