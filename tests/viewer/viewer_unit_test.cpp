// GL-free parts of the viewer: the event file, undo / redo, autosave paths, framing and
// picking against the phantom's analytic anatomy.
#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include "app/viewer/document.h"
#include "app/viewer/events.h"
#include "app/viewer/picking.h"
#include "app/viewer/slice_view.h"
#include "app/viewer/view_math.h"
#include "io/error.h"
#include "segmentation/phantoms.h"

namespace incise::viewer {
namespace {

TEST(ViewerUnitEvents, RoundTripKeepsEveryField) {
  EventLog log;
  log.width = 640;
  log.height = 420;
  log.events.push_back({0.5, EventType::Key, keyFromName("C"), 0, 1, 2});
  log.events.push_back({0.75, EventType::Button, 0, 2, 0, 0, 10.5, 20.0});
  log.events.push_back({1.0, EventType::Scroll, 0, 0, 1, 1, 3, 4, 0.0, -1.0});
  log.events.push_back({1.5, EventType::WaitIdle});
  const EventLog back = parseEventLog(eventLogToJson(log), "x.json");
  ASSERT_EQ(back.events.size(), 4u);
  EXPECT_EQ(back.width, 640);
  EXPECT_EQ(back.events[0].key, keyFromName("C"));
  EXPECT_EQ(back.events[0].mods, 2);
  EXPECT_EQ(back.events[1].button, 2);
  EXPECT_EQ(back.events[1].action, 0);
  EXPECT_DOUBLE_EQ(back.events[1].x, 10.5);
  EXPECT_DOUBLE_EQ(back.events[2].dy, -1.0);
  EXPECT_EQ(back.events[3].type, EventType::WaitIdle);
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
            "ev.json: events[0].type: expected key, button, cursor, scroll or wait_idle, got 'jump'");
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
