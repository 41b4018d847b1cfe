// GL-free parts of the viewer: the event file, undo / redo, autosave paths, framing and
// picking against the phantom's analytic anatomy.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include <glm/gtc/matrix_transform.hpp>

#include "app/viewer/document.h"
#include "app/viewer/events.h"
#include "app/viewer/picking.h"
#include "app/viewer/preview_clip.h"
#include "app/viewer/refine.h"
#include "app/viewer/slice_view.h"
#include "app/viewer/view_math.h"
#include "io/error.h"
#include "segmentation/clip_shapes.h"
#include "segmentation/phantoms.h"
#include "tests/support/mesh_test_util.h"

namespace incise::viewer {
namespace {

// A case opened without a scene: half the smallest spacing, never finer than the default.
TEST(ViewerUnitStep, ACaseSamplesAtHalfItsSmallestVoxelSpacing) {
  Grid g;
  g.dims = {10, 10, 10};
  g.spacing = {3.0, 3.0, 3.0};
  EXPECT_DOUBLE_EQ(caseStepMm(g, 0.5), 1.5);
  g.spacing = {0.5, 0.5, 5.0};  // anisotropic: the finest axis decides
  EXPECT_DOUBLE_EQ(caseStepMm(g, 0.5), 0.5);
  g.spacing = {0.8, 0.8, 0.8};
  EXPECT_DOUBLE_EQ(caseStepMm(g, 0.5), 0.5);
  g.spacing = {2.0, 4.0, 1.6};
  EXPECT_DOUBLE_EQ(caseStepMm(g, 0.5), 0.8);
}

TEST(ViewerUnitEvents, RoundTripKeepsEveryField) {
  EventLog log;
  log.width = 640;
  log.height = 420;
  log.events.push_back({0.5, EventType::Key, keyFromName("C"), 0, 1, 2});
  log.events.push_back({0.75, EventType::Button, 0, 2, 0, 0, 10.5, 20.0});
  log.events.push_back({1.0, EventType::Scroll, 0, 0, 1, 1, 3, 4, 0.0, -1.0});
  log.events.push_back({1.5, EventType::WaitIdle});
  log.events.push_back({1.6, EventType::WaitRefining});
  const EventLog back = parseEventLog(eventLogToJson(log), "x.json");
  ASSERT_EQ(back.events.size(), 5u);
  EXPECT_EQ(back.width, 640);
  EXPECT_EQ(back.events[0].key, keyFromName("C"));
  EXPECT_EQ(back.events[0].mods, 2);
  EXPECT_EQ(back.events[1].button, 2);
  EXPECT_EQ(back.events[1].action, 0);
  EXPECT_DOUBLE_EQ(back.events[1].x, 10.5);
  EXPECT_DOUBLE_EQ(back.events[2].dy, -1.0);
  EXPECT_EQ(back.events[3].type, EventType::WaitIdle);
  EXPECT_EQ(back.events[4].type, EventType::WaitRefining);
  EXPECT_EQ(keyName(keyFromName("F1")), "F1");
}

TEST(ViewerUnitEvents, BadInputNamesTheField) {
  auto message = [](const std::string& json) {
    try {
      parseEventLog(json, "ev.json");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("{").find("ev.json: not valid JSON"), std::string::npos);
  EXPECT_EQ(message(R"({"format":"x","version":1,"events":[]})"), "ev.json: format: expected \"incise-events\"");
  EXPECT_EQ(message(R"({"format":"incise-events","version":1,"events":[{"type":"key","key":"NOPE"}]})"),
            "ev.json: events[0].key: expected a GLFW key name (\"A\", \"F1\", \"ESCAPE\", ...) or code");
  EXPECT_EQ(
      message(R"({"format":"incise-events","version":1,"events":[{"t":2,"type":"cursor"},{"t":1,"type":"cursor"}]})"),
      "ev.json: events[1].t: expected times in increasing order");
  EXPECT_EQ(message(R"({"format":"incise-events","version":1,"events":[{"type":"jump"}]})"),
            "ev.json: events[0].type: expected key, button, cursor, scroll, wait_idle or wait_refining, got 'jump'");
}

TEST(ViewerUnitDocument, UndoRedoRestoreEveryCutEdit) {
  Document doc;
  doc.edit([&] { doc.clipWithSegments({2}, ClipMode::Cut, ClipTechnique::VoxelDistance); });
  doc.edit([&] { doc.cut().shading.clipSurface = ClipSurfaceModel::Impregnation; });
  doc.edit([&] { doc.cycleVisibility(1); });
  EXPECT_EQ(doc.visibilityOf(1), SegmentVisibility::Ghosted);
  // A camera change is a view, not an edit: undo does not touch it.
  doc.view().camera.azimuthDeg = 42.0;
  ASSERT_TRUE(doc.undo());
  EXPECT_EQ(doc.visibilityOf(1), SegmentVisibility::Shown);
  EXPECT_EQ(doc.scene().camera.azimuthDeg, 42.0);
  ASSERT_TRUE(doc.undo());
  EXPECT_EQ(doc.scene().shading.clipSurface, ClipSurfaceModel::None);
  ASSERT_TRUE(doc.redo());
  EXPECT_EQ(doc.scene().shading.clipSurface, ClipSurfaceModel::Impregnation);
  ASSERT_TRUE(doc.undo());
  ASSERT_TRUE(doc.undo());
  EXPECT_TRUE(doc.scene().clip.objects.empty());
  EXPECT_FALSE(doc.undo());
  // An edit that changes nothing is not recorded; a new edit clears redo.
  doc.edit([] {});
  EXPECT_FALSE(doc.history().canUndo());
  doc.edit([&] { doc.cut().shading.enabled = true; });
  EXPECT_FALSE(doc.history().canRedo());
}

TEST(ViewerUnitDocument, DragIsOneEditAndPosesCompose) {
  Document doc;
  doc.edit([&] { doc.clipWithShape(ShapeKind::Sphere, {10, 0, 0}, 40.0, glm::dmat3(1.0), ClipTechnique::Analytic); });
  VolumeData data;
  data.grid.dims = {10, 10, 10};
  doc.beginEdit();
  for (int i = 0; i < 5; ++i) doc.translateObject(0, {1, 2, 0});
  doc.scaleObject(0, 2.0, doc.objectCentre(0, data));
  doc.commitEdit();
  EXPECT_NEAR(doc.objectCentre(0, data).x, 15.0, 1e-12);
  EXPECT_NEAR(doc.objectCentre(0, data).y, 10.0, 1e-12);
  const ClipShape s = posedShape(doc.scene().clip.objects[0]);
  EXPECT_NEAR(s.radius * s.scale, 40.0, 1e-9);  // radius 20 scaled by 2
  ASSERT_TRUE(doc.undo());
  EXPECT_NEAR(doc.objectCentre(0, data).x, 10.0, 1e-12);
}

TEST(ViewerUnitAutosave, PathIsStablePerCaseAndDistinctAcrossCases) {
  VolumeSource a;
  a.phantom = "segmentation";
  VolumeSource b = a;
  b.phantomSize = 64;
  VolumeSource c;
  c.path = "/data/ct.nii.gz";
  EXPECT_EQ(autosavePath(a, "/s"), autosavePath(a, "/s"));
  EXPECT_NE(autosavePath(a, "/s"), autosavePath(b, "/s"));
  EXPECT_EQ(autosavePath(c, "/s").parent_path(), std::filesystem::path("/s"));
  EXPECT_EQ(autosavePath(c, "/s").filename().string().rfind("ct.nii.gz-", 0), 0u);
}

TEST(ViewerUnitFraming, TheVolumeFillsTheViewToTheMargin) {
  Grid g;
  g.dims = {100, 80, 60};
  g.spacing = {1.0, 1.0, 2.0};
  for (double az : {0.0, 30.0, 90.0})
    for (double aspect : {0.8, 1.5}) {
      const Camera c = fitCamera(Camera::framing(g.centre(), g.diagonal(), az, 20.0), g, aspect, 1.0);
      const int h = 400, w = int(h * aspect);
      double maxX = 0, maxY = 0;
      for (int k = 0; k < 8; ++k) {
        const glm::dvec3 idx((k & 1) ? g.dims.x - 0.5 : -0.5, (k & 2) ? g.dims.y - 0.5 : -0.5,
                             (k & 4) ? g.dims.z - 0.5 : -0.5);
        glm::dvec2 px;
        ASSERT_TRUE(projectToPixel(c, g.toWorld(idx), w, h, px));
        maxX = std::max(maxX, std::abs(px.x + 0.5 - w / 2.0) / (w / 2.0));
        maxY = std::max(maxY, std::abs(px.y + 0.5 - h / 2.0) / (h / 2.0));
      }
      // Every corner inside, and the tightest side touched.
      EXPECT_LE(std::max(maxX, maxY), 1.0 + 1e-9) << az << " " << aspect;
      EXPECT_GE(std::max(maxX, maxY), 1.0 - 1e-9) << az << " " << aspect;
    }
}

TEST(ViewerUnitFraming, ProjectionInvertsTheCameraRay) {
  Camera c = Camera::framing({1, 2, 3}, 200.0, 25.0, 10.0);
  glm::dvec3 o, d;
  c.ray(37.0, 81.0, 320, 200, o, d);
  glm::dvec2 px;
  ASSERT_TRUE(projectToPixel(c, o + 150.0 * d, 320, 200, px));
  EXPECT_NEAR(px.x, 37.0, 1e-9);
  EXPECT_NEAR(px.y, 81.0, 1e-9);
}

TEST(ViewerUnitPicking, RayThroughTheLiverCentreFindsTheLiverOnceTheBodyIsCutAway) {
  const Phantom p = makePhantom("segmentation", 64);
  const VolumeData data = VolumeData::fromVolume(p.volume, p.labels);
  Scene s;
  s.tf = TransferFunction::preset("ct-soft-tissue");
  s.camera = Camera::framing(data.grid.centre(), data.grid.diagonal(), 0.0, 0.0);
  const glm::dvec3 liver(-28, 5, 10), eye = s.camera.frame().eye;
  const glm::dvec3 dir = glm::normalize(liver - eye);
  auto r = pickRay(s, data, {}, eye, dir);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->name, "body");  // the body is opaque in the soft-tissue window
  SegmentStyle cutAway;
  cutAway.label = 1;
  cutAway.visibility = SegmentVisibility::Clipped;
  s.segments.push_back(cutAway);
  r = pickRay(s, data, {}, eye, dir);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->name, "liver");
  // The liver's front surface along this ray (sphere of radius 26): the threshold is
  // crossed within a few mm behind it.
  const double front = glm::length(liver - eye) - 26.0;
  EXPECT_GT(r->t, front - 1.5);
  EXPECT_LT(r->t, front + 8.0);
  // A cut by a sphere around the liver removes it: the ray finds what lies behind.
  s.clip.technique = ClipTechnique::Analytic;
  ClipObject o;
  o.shape = ClipShape::sphere(liver, 30.0);
  s.clip.objects = {o};
  r = pickRay(s, data, exactClipGeometry(s.clip), eye, dir);
  EXPECT_TRUE(!r || r->name != "liver");
  // Missing the volume: nothing.
  EXPECT_FALSE(pickRay(s, data, {}, eye, glm::normalize(-dir)));
}

TEST(ViewerUnitSlice, OutlineOfASphereCrossesTheSliceAtItsRadius) {
  const Phantom p = makePhantom("segmentation", 64);
  const VolumeData data = VolumeData::fromVolume(p.volume, p.labels);
  Scene s;
  s.tf = TransferFunction::preset("ct-soft-tissue");
  ClipObject o;
  o.shape = ClipShape::sphere(data.grid.centre(), 30.0);
  s.clip.technique = ClipTechnique::Analytic;
  s.clip.objects = {o};
  const int mid = sliceCount(data, SliceAxis::Axial) / 2;
  const SliceImage img = renderSlice(s, data, SliceAxis::Axial, mid, {});
  ASSERT_EQ(img.width, 64);
  // Along the middle row the outline colour appears where |x - centre| ~ 30 mm.
  const int row = 32;
  int first = -1;
  for (int col = 0; col < img.width; ++col) {
    const uint8_t* px = &img.rgba[(size_t(row) * img.width + col) * 4];
    if (px[0] == 255 && px[1] == 220 && px[2] == 40) {
      first = col;
      break;
    }
  }
  ASSERT_GE(first, 0);
  const glm::dvec3 w = data.grid.toWorld(sliceToIndex(data, SliceAxis::Axial, mid, first, row));
  EXPECT_NEAR(glm::length(glm::dvec2(w.x, w.y) - glm::dvec2(data.grid.centre())), 30.0, 2.0 * data.grid.spacing.x);
}

}  // namespace
}  // namespace incise::viewer

namespace incise::viewer {
namespace {

TEST(ViewerUnitSlice, RasStoredVolumesShowThePatientsLeftOnTheRightAndAnteriorUp) {
  VolumeData data;
  data.grid.dims = {4, 5, 6};
  data.grid.direction = glm::dmat3(glm::dvec3(-1, 0, 0), glm::dvec3(0, -1, 0), glm::dvec3(0, 0, 1));  // RAS
  // Axial, column 0 (image left = patient right, -x in LPS): the index with the smallest x.
  const glm::dvec3 a = sliceToIndex(data, SliceAxis::Axial, 2, 0, 0);
  EXPECT_EQ(a, glm::dvec3(3, 4, 2));
  const glm::dvec3 w0 = data.grid.toWorld(sliceToIndex(data, SliceAxis::Axial, 2, 0, 0));
  const glm::dvec3 w1 = data.grid.toWorld(sliceToIndex(data, SliceAxis::Axial, 2, 3, 4));
  EXPECT_LT(w0.x, w1.x);  // left of the image: patient's right
  EXPECT_LT(w0.y, w1.y);  // top of the image: anterior (-y)
  const glm::dvec3 c0 = data.grid.toWorld(sliceToIndex(data, SliceAxis::Coronal, 1, 0, 0));
  const glm::dvec3 c1 = data.grid.toWorld(sliceToIndex(data, SliceAxis::Coronal, 1, 0, 5));
  EXPECT_GT(c0.z, c1.z);  // superior up
}

}  // namespace
}  // namespace incise::viewer

namespace incise::viewer {
namespace {

TEST(ViewerUnitKeyhole, CylinderAlongTheViewRayEndingAtTheHitPoint) {
  Document doc;
  doc.keyhole() = true;
  doc.keyholeRadiusMm() = 12.0;
  const glm::dvec3 eye(0, -400, 0), hit(10, 0, 5);
  doc.setKeyholeRay(eye, hit);
  Scene s = doc.effectiveScene();
  ASSERT_EQ(s.clip.objects.size(), 1u);
  EXPECT_EQ(s.clip.technique, ClipTechnique::Analytic);
  EXPECT_EQ(s.clip.mode, ClipMode::Cut);
  const ClipShape c = posedShape(s.clip.objects[0]);
  const glm::dvec3 dir = glm::normalize(hit - eye);
  // Inside between the eye and the hit point, on the axis; outside just beyond it and
  // beyond the radius.
  EXPECT_LT(c.sdf(0.5 * (eye + hit)), 0.0);
  EXPECT_LT(c.sdf(hit - 1.0 * dir), 0.0);
  EXPECT_GT(c.sdf(hit + 1.0 * dir), 0.0);
  const glm::dvec3 side = glm::normalize(glm::cross(dir, glm::dvec3(0, 0, 1)));
  EXPECT_NEAR(c.sdf(hit - 50.0 * dir + 12.0 * side), 0.0, 1e-9);
  // Added to a ray-depth cut as a second object; refused (with the reason) by voxel clipping.
  doc.edit([&] { doc.clipWithSegments({2}, ClipMode::Cut, ClipTechnique::RayDepth); });
  EXPECT_EQ(doc.effectiveScene().clip.objects.size(), 2u);
  EXPECT_EQ(doc.keyholeProblem(), "");
  doc.edit([&] { doc.cut().clip.technique = ClipTechnique::VoxelDistance; });
  EXPECT_EQ(doc.effectiveScene().clip.objects.size(), 1u);
  EXPECT_EQ(doc.keyholeProblem(), "the keyhole needs analytic or ray-depth clipping, not voxel-distance (T switches)");
  // The saved scene of the document without the keyhole has no cylinder.
  doc.keyhole() = false;
  EXPECT_EQ(doc.effectiveScene().clip.objects.size(), 1u);
}

}  // namespace
}  // namespace incise::viewer

namespace incise::viewer {
namespace {

// Inside the posed keyhole cone (its frame: apex at 0, radius z for 0 < z < 1).
bool insideCone(const glm::dmat4& pose, const glm::dvec3& p) {
  const glm::dvec3 q(glm::inverse(pose) * glm::dvec4(p, 1.0));
  return q.z > 0.0 && q.z < 1.0 && std::hypot(q.x, q.y) < q.z;
}

TEST(ViewerUnitKeyhole, ConeFromTheEyeWithTheRadiusAtTheHitPoint) {
  // The mesh: closed, outward (positive volume), about a cone's volume pi/3.
  const TriangleMesh cone = keyholeConeMesh(64);
  EXPECT_EQ(cone.triangleCount(), 128u);
  const double polygonArea = 0.5 * 64 * std::sin(2.0 * 3.14159265358979323846 / 64);
  EXPECT_NEAR(cone.signedVolume(), polygonArea / 3.0, 1e-9);
  // Every edge is shared by exactly two triangles, once in each direction.
  std::map<std::pair<uint32_t, uint32_t>, int> edges;
  for (const auto& t : cone.triangles)
    for (int k = 0; k < 3; ++k) ++edges[{t[k], t[(k + 1) % 3]}];
  for (const auto& [e, n] : edges) {
    EXPECT_EQ(n, 1);
    EXPECT_EQ(edges.count({e.second, e.first}), 1u);
  }

  const glm::dvec3 eye(0, -400, 0), hit(10, 0, 5);
  const double r = 12.0;
  const glm::dmat4 pose = keyholeConePose(eye, hit, r);
  const glm::dvec3 dir = glm::normalize(hit - eye);
  const glm::dvec3 side = glm::normalize(glm::cross(dir, glm::dvec3(0, 0, 1)));
  EXPECT_TRUE(insideCone(pose, eye));  // the eye is inside (the apex is behind it)
  EXPECT_TRUE(insideCone(pose, 0.5 * (eye + hit)));
  EXPECT_TRUE(insideCone(pose, hit - 1.0 * dir));
  EXPECT_FALSE(insideCone(pose, hit + 1.0 * dir));
  // The radius is r at the hit point and shrinks linearly towards the apex.
  EXPECT_TRUE(insideCone(pose, hit - 1e-6 * dir + 0.999 * r * side));
  EXPECT_FALSE(insideCone(pose, hit - 1e-6 * dir + 1.001 * r * side));
  const double len = glm::length(hit - eye), back = 0.05 * len;
  const double half = r * (0.5 * len + back) / (len + back);
  EXPECT_TRUE(insideCone(pose, 0.5 * (eye + hit) + 0.99 * half * side));
  EXPECT_FALSE(insideCone(pose, 0.5 * (eye + hit) + 1.01 * half * side));

  // In the effective scene: a ray-depth mesh object alone, or added to a ray-depth cut;
  // analytic and voxel clipping refuse it with the reason.
  Document doc;
  doc.keyhole() = true;
  doc.keyholeCone() = true;
  doc.keyholeRadiusMm() = r;
  EXPECT_EQ(doc.keyholeProblem(), "the keyhole cone has no mesh file (it could not be written)");
  doc.setKeyholeConeMesh("/state/keyhole-cone.obj");
  doc.setKeyholeRay(eye, hit);
  Scene s = doc.effectiveScene();
  ASSERT_EQ(s.clip.objects.size(), 1u);
  EXPECT_EQ(s.clip.technique, ClipTechnique::RayDepth);
  EXPECT_EQ(s.clip.mode, ClipMode::Cut);
  EXPECT_EQ(s.clip.objects[0].meshPath, "/state/keyhole-cone.obj");
  EXPECT_EQ(s.clip.objects[0].transform, pose);
  doc.edit([&] { doc.clipWithSegments({2}, ClipMode::Cut, ClipTechnique::RayDepth); });
  EXPECT_EQ(doc.effectiveScene().clip.objects.size(), 2u);
  doc.edit([&] { doc.cut().clip.technique = ClipTechnique::Analytic; });
  EXPECT_EQ(doc.keyholeProblem(), "the keyhole cone needs ray-depth clipping, not analytic (T switches)");
  EXPECT_EQ(doc.effectiveScene().clip.objects.size(), 1u);
  // Undo restores the shape of the keyhole with the rest of the cut.
  doc.edit([&] { doc.keyholeCone() = false; });
  EXPECT_EQ(doc.keyholeProblem(), "");
  ASSERT_TRUE(doc.undo());
  EXPECT_TRUE(doc.keyholeCone());
}

}  // namespace
}  // namespace incise::viewer

namespace incise::viewer {
namespace {

TEST(ViewerUnitRefine, BandsCoverTheFrameOnceAndFollowTheirCost) {
  BandSchedule b(100, 40.0, 8);
  Band first = b.next();
  EXPECT_EQ(first.row, 0);
  EXPECT_EQ(first.rows, 8);
  b.finished(first, 10.0);  // 1.25 ms a row: 32 rows fit 40 ms (and 4 x 8 is the cap)
  EXPECT_EQ(b.next().row, 8);
  EXPECT_EQ(b.next().rows, 32);
  b.finished(b.next(), 160.0);  // 5 ms a row: 8 rows
  EXPECT_EQ(b.next().row, 40);
  EXPECT_EQ(b.next().rows, 8);
  b.finished(b.next(), 56.0);  // 7 ms a row: 5.7 rows fit, whole 4-row blocks: 4
  EXPECT_EQ(b.next().rows, 4);
  b.finished(b.next(), 1000.0);  // slower than the budget for one block: still one block
  EXPECT_EQ(b.next().row, 52);
  EXPECT_EQ(b.next().rows, 4);
  // The rest (from row 52), cheaply: rows grow by at most 4x a band and stop at the last row.
  int covered = 52, bands = 4;
  while (!b.done()) {
    const Band n = b.next();
    EXPECT_EQ(n.row, covered);
    EXPECT_EQ(n.row % 4, 0);
    EXPECT_GE(n.rows, 1);
    covered += n.rows;
    b.finished(n, 0.01);
    ++bands;
  }
  EXPECT_EQ(covered, 100);
  EXPECT_EQ(b.bands(), bands);
  EXPECT_EQ(b.rowsDone(), 100);
  EXPECT_EQ(b.next().rows, 0);
}

}  // namespace
}  // namespace incise::viewer

namespace incise::viewer {
namespace {

// Where the body starts, a band sized by the last band's cost per row overshoots (it grew
// through the cheap rows); sized by the row weights it stops at the budget.
TEST(ViewerUnitRefine, WeightedBandsStopWhereTheExpensiveRowsStart) {
  std::vector<double> w(100, 0.01);
  for (int r = 50; r < 100; ++r) w[size_t(r)] = 1.0;
  BandSchedule b(100, 40.0, w, 0.0);  // nothing learnt yet: the first band has 8 rows
  Band first = b.next();
  EXPECT_EQ(first.row, 0);
  EXPECT_EQ(first.rows, 8);
  b.finished(first, 0.8);  // 8 rows of weight 0.01: 10 ms per unit of weight
  EXPECT_DOUBLE_EQ(b.msPerWeight(), 10.0);
  // Rows 8..49 predict 0.1 ms each (4.2 ms), then 10 ms each: 3 more fit 40 ms; 45 rows in
  // whole 4-row blocks: 44.
  Band second = b.next();
  EXPECT_EQ(second.row, 8);
  EXPECT_EQ(second.rows, 44);
  b.finished(second, 4.2 + 20.0);  // as predicted: the estimate stays
  EXPECT_NEAR(b.msPerWeight(), 10.0, 1e-9);
  EXPECT_EQ(b.next().row, 52);
  EXPECT_EQ(b.next().rows, 4);
  b.finished(b.next(), 80.0);  // twice the prediction (the machine got busy): half-way to 20
  EXPECT_NEAR(b.msPerWeight(), 15.0, 1e-9);
  EXPECT_EQ(b.next().rows, 4);  // 15 ms a row: 2.7 rows fit, at least one block
  // A prior from the last frame sizes the first band too.
  BandSchedule c(100, 40.0, w, 10.0);
  EXPECT_EQ(c.next().rows, 52);
  // The rest is covered once, in order.
  int covered = 56;
  while (!b.done()) {
    const Band n = b.next();
    EXPECT_EQ(n.row, covered);
    covered += n.rows;
    b.finished(n, 1.0);
  }
  EXPECT_EQ(covered, 100);
}

TEST(ViewerUnitRefine, RowWeightsAreThePreviewsCoverage) {
  ImageRGBA p;
  p.width = 4;
  p.height = 2;
  const glm::dvec3 bg(0.08, 0.08, 0.1);
  p.rgba.resize(4 * 2 * 4);
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 4; ++x) {
      float* px = p.at(x, y);
      px[0] = float(bg.r), px[1] = float(bg.g), px[2] = float(bg.b), px[3] = 1.0f;
    }
  p.at(1, 1)[0] = 0.5f;  // the bottom row: one pixel of four met something
  p.at(2, 1)[2] = 0.9f;  // and another
  const std::vector<double> w = rowWeightsFromPreview(p, 6, bg);
  ASSERT_EQ(w.size(), 6u);
  for (int r = 0; r < 3; ++r) EXPECT_DOUBLE_EQ(w[size_t(r)], 0.01) << r;
  for (int r = 3; r < 6; ++r) EXPECT_DOUBLE_EQ(w[size_t(r)], 0.51) << r;
}

// Each undirected edge is traversed as often one way as the other: the triangles form a
// cycle (no boundary), so the winding count of depth clipping is well defined.
void expectCycle(const TriangleMesh& m) {
  std::map<std::pair<uint32_t, uint32_t>, int> edges;
  for (const auto& t : m.triangles)
    for (int e = 0; e < 3; ++e) {
      const uint32_t a = t[size_t(e)], b = t[size_t((e + 1) % 3)];
      ASSERT_NE(a, b) << "a degenerate triangle";
      if (a < b)
        ++edges[{a, b}];
      else
        --edges[{b, a}];
    }
  for (const auto& [e, n] : edges) EXPECT_EQ(n, 0) << "edge " << e.first << "-" << e.second;
}

TEST(ViewerUnitPreviewClip, ASimplifiedTorusKeepsItsInsideAwayFromTheSurface) {
  const double R = 40.0, r = 16.0;
  const TriangleMesh exact = ClipShape::torus(glm::dvec3(0.0), R, r).mesh(96);
  ASSERT_GT(exact.triangles.size(), 4000u);
  const SimplifiedMesh s = simplifyClosedMesh(exact, 2000);
  EXPECT_LE(s.mesh.triangles.size(), 2000u);
  EXPECT_GT(s.mesh.triangles.size(), 500u);
  EXPECT_GT(s.cellMm, 0.0);
  expectCycle(s.mesh);
  EXPECT_NEAR(s.mesh.signedVolume(), exact.signedVolume(), 0.1 * exact.signedVolume());
  // A vertex moves at most a cell diagonal (to its cell's mean), so does every point of the
  // surface: every point farther than that from the torus is inside or outside both.
  int inside = 0, outside = 0;
  for (double x = -60.0; x <= 60.0; x += 4.0)
    for (double y = -60.0; y <= 60.0; y += 4.0)
      for (double z = -20.0; z <= 20.0; z += 4.0) {
        const double tube = std::hypot(std::hypot(x, y) - R, z);
        if (std::abs(tube - r) < 1.05 * std::sqrt(3.0) * s.cellMm) continue;
        const bool in = tube < r;
        EXPECT_NEAR(test::windingNumber(s.mesh, glm::dvec3(x, y, z)), in ? 1.0 : 0.0, 1e-6)
            << x << "," << y << "," << z;
        ++(in ? inside : outside);
      }
  EXPECT_GT(inside, 50);
  EXPECT_GT(outside, 1000);
  // A mesh within the budget is left as it is; a bad cell size is refused.
  const SimplifiedMesh same = simplifyClosedMesh(s.mesh, 2000);
  EXPECT_EQ(same.cellMm, 0.0);
  EXPECT_EQ(same.mesh.triangles, s.mesh.triangles);
  try {
    clusterMesh(exact, 0.0);
    FAIL() << "a zero cell";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "clusterMesh: the cell size must be > 0 mm");
  }
}

TEST(ViewerUnitPreviewClip, ThePreviewClipIsANewGeometryWithThePoses) {
  ClipResources exact;
  exact.gl.meshes = {ClipShape::torus(glm::dvec3(0.0), 30.0, 12.0).mesh(96),
                     ClipShape::sphere(glm::dvec3(0.0), 10.0).mesh(8)};
  exact.gl.poses = {glm::translate(glm::dmat4(1.0), glm::dvec3(5.0, 0.0, 0.0)), glm::dmat4(1.0)};
  const auto p = makePreviewClip(exact, 1000);
  ASSERT_TRUE(p);
  EXPECT_NE(p->resources.gl.id, exact.gl.id);
  EXPECT_EQ(p->resources.gl.poses, exact.gl.poses);
  ASSERT_EQ(p->resources.gl.meshes.size(), 2u);
  EXPECT_EQ(p->exactTriangles, exact.gl.meshes[0].triangles.size() + exact.gl.meshes[1].triangles.size());
  EXPECT_EQ(p->previewTriangles,
            p->resources.gl.meshes[0].triangles.size() + p->resources.gl.meshes[1].triangles.size());
  EXPECT_LE(p->previewTriangles, 1000u + 64u);
  for (const auto& m : p->resources.gl.meshes) expectCycle(m);
  // Small meshes and voxel clips need none.
  EXPECT_FALSE(makePreviewClip(exact, 1000000));
  ClipResources none;
  EXPECT_FALSE(makePreviewClip(none, 1000));
}

}  // namespace
}  // namespace incise::viewer
