// incise mesh LABELS --label N[,M...] --out seg.stl|.obj|.ply: a closed, outward mesh of
// segments for depth-based clipping (cached on disk by its inputs).
// incise mesh --repair MESH --out FILE: a mesh file closed for depth clipping (CGAL), with a report.
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <unistd.h>

#include "app/cli.h"
#include "app/commands.h"
#include "io/error.h"
#include "io/load.h"
#include "io/progress.h"
#include "segmentation/geometry_cache.h"
#include "segmentation/label_to_mesh.h"
#include "segmentation/mesh_repair.h"

namespace incise::app {
namespace {

struct MeshArgs {
  std::string labels, label, out, cache;
  double smooth = 0.5;
  long long triangles = 0;
  bool noCache = false;
  bool repair = false;
};

// --repair: the mesh file closed for depth-based clipping, with a report of what changed.
int repairMeshFile(const std::filesystem::path& in, const std::filesystem::path& out) {
  RepairOptions options;
  options.fillHoles = true;
  const RepairedMesh repaired = repairMesh(loadMesh(in), options);
  const RepairReport& r = repaired.report;
  std::cout << in.string() << ": before: " << r.before.describe() << "\n";
  if (!r.usableForDepthClipping) {
    std::cerr << "incise mesh: " << in.string() << ": " << r.message << "\n";
    return 1;
  }
  saveMesh(out, repaired.mesh);
  std::cout << "wrote " << out.string() << ": " << r.after.describe() << "\n" << r.message << "\n";
  return 0;
}

int runMesh(const MeshArgs& a) {
  if (a.labels.empty()) throw UsageError("expected a LABELS file");
  if (a.out.empty()) throw UsageError("--out is required");
  const std::filesystem::path in = a.labels;
  const std::filesystem::path out = a.out;
  const std::string ext = out.extension().string();
  if (ext != ".stl" && ext != ".obj" && ext != ".ply" && ext != ".off" && ext != ".vtp")
    throw UsageError("--out: '" + out.string() + "' must end in .stl, .obj, .ply, .off or .vtp");
  if (a.repair) return repairMeshFile(in, out);
  if (a.label.empty()) throw UsageError("--label is required");
  std::vector<int32_t> labels;
  try {
    labels = parseLabelSet(a.label);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--label: ") + e.what());
  }
  MeshOptions options;
  options.smoothing = a.smooth;
  options.smooth = options.smoothing > 0.0;
  options.maxTriangles = size_t(a.triangles);
  const bool tty = ::isatty(2);

  CacheKey key("segment-mesh-v1");
  key.addFile("labels", in)
      .add("label", labels)
      .add("smooth", options.smoothing)
      .add("triangles", double(options.maxTriangles));
  const GeometryCache cache(!a.cache.empty() ? std::filesystem::path(a.cache) : GeometryCache::defaultDirectory());
  const bool useCache = !a.noCache;

  std::optional<TriangleMesh> mesh = useCache ? cache.loadMesh(key) : std::nullopt;
  std::string summary;
  if (mesh) {
    summary = "from cache " + cache.entryPath(key).string();
  } else {
    const LabelMap lm = loadLabelMap(in);
    try {
      requireLabelsPresent(lm, labels);
    } catch (const std::invalid_argument& e) {
      throw InputError(in.string(), "label", e.what());
    }
    ProgressBar bar("mesh", 2, tty);
    SegmentMeshReport rep;
    const TriangleMesh raw = labelToMesh(lm, labels, options, &rep);
    bar.advance();
    RepairedMesh repaired = repairMesh(raw);
    bar.finish();
    if (!repaired.report.usableForDepthClipping) {
      std::cerr << "incise mesh: " << rep.describe() << "\nincise mesh: " << repaired.report.message << "\n";
      return 1;
    }
    summary = rep.describe() + "\n" + repaired.report.message;
    mesh = std::move(repaired.mesh);
    if (useCache) {
      try {
        cache.storeMesh(key, *mesh);
      } catch (const std::exception& e) {
        std::cerr << "incise mesh: warning: not cached: " << e.what() << "\n";
      }
    }
  }
  saveMesh(out, *mesh);  // atomic: no partial file on failure
  std::cout << "wrote " << out.string() << ": " << mesh->triangleCount() << " triangles, " << mesh->vertexCount()
            << " vertices\n"
            << summary << "\n";
  return 0;
}

}  // namespace

void addMeshCommand(CLI::App& root) {
  auto a = std::make_shared<MeshArgs>();
  CLI::App& cmd = addCommand(root, "mesh", "extract a closed mesh from segments of a label map");
  cmd.footer(
      "A mesh that is not closed and 2-manifold after repair is refused (exit 1) with the\n"
      "counts; clip with `incise sdf` (voxel clipping) instead.");
  cmd.add_option("LABELS", a->labels, "label map (NIfTI, NRRD, DICOM SEG-like NIfTI)");
  cmd.add_option("--label", a->label, "the segment(s); several labels form one object; required")
      ->type_name("N[,M...]");
  cmd.add_option("--out", a->out, ".stl, .obj, .ply, .off or .vtp (mm, patient frame LPS); required")
      ->type_name("FILE");
  cmd.add_option("--smooth", a->smooth, "windowed-sinc smoothing strength (default 0.5; 0 = off)")
      ->type_name("S")
      ->check(numberIn(0.0, 1.0));
  cmd.add_option("--triangles", a->triangles, "decimate to at most N triangles (default: no decimation)")
      ->type_name("N")
      ->check(integerIn(0, 100000000));
  cmd.add_option("--cache", a->cache, "cache folder (default $XDG_CACHE_HOME/incise)")->type_name("DIR");
  cmd.add_flag("--no-cache", a->noCache, "do not read or write the cache");
  cmd.add_flag("--repair", a->repair,
               "LABELS is a mesh file (.stl .obj .ply .off .vtk .vtp): merge duplicates, split non-manifold places, "
               "stitch borders, fill holes, orient outward; refused (exit 1) with counts if it stays open");
  onRun(cmd, [a] { return runMesh(*a); });
}

}  // namespace incise::app
