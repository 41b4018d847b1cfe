// incise mesh LABELS --label N[,M...] --out seg.stl|.obj|.ply: a closed, outward mesh of
// segments for depth-based clipping (cached on disk by its inputs).
#include <chrono>
#include <filesystem>
#include <iostream>
#include <unistd.h>

#include "app/arg_parser.h"
#include "app/commands.h"
#include "io/error.h"
#include "io/load.h"
#include "io/progress.h"
#include "segmentation/geometry_cache.h"
#include "segmentation/label_to_mesh.h"
#include "segmentation/mesh_repair.h"

namespace incise::app {
namespace {

constexpr const char* kUsage = R"(usage: incise mesh LABELS --label N[,M...] --out FILE [options]
       incise mesh --repair MESH --out FILE
  LABELS            label map (NIfTI, NRRD, DICOM SEG-like NIfTI)
  --label N[,M...]  the segment(s); several labels form one object
  --out FILE        .stl, .obj, .ply, .off or .vtp (mm, patient frame LPS)
  --smooth S        windowed-sinc smoothing strength 0..1 (default 0.5; 0 = off)
  --triangles N     decimate to at most N triangles (default: no decimation)
  --cache DIR       cache folder (default $XDG_CACHE_HOME/incise); --no-cache to bypass
  --repair          MESH is a mesh file (.stl .obj .ply .off .vtk .vtp): merge duplicates,
                    split non-manifold places, stitch borders, fill holes, orient outward
A mesh that is not closed and 2-manifold after repair is refused (exit 1) with the
counts; clip with `incise sdf` (voxel clipping) instead.
)";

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

}  // namespace

int runMesh(const Args& args) {
  try {
    ArgParser p(args, {"label", "out", "smooth", "triangles", "cache"}, {"no-cache", "repair"});
    if (p.help() || p.positional().size() != 1) {
      (p.help() ? std::cout : std::cerr) << kUsage;
      return p.help() ? 0 : 2;
    }
    const std::filesystem::path in = p.positional()[0];
    const std::filesystem::path out = p.require("out");
    const std::string ext = out.extension().string();
    if (ext != ".stl" && ext != ".obj" && ext != ".ply" && ext != ".off" && ext != ".vtp")
      throw UsageError("--out: '" + out.string() + "' must end in .stl, .obj, .ply, .off or .vtp");
    if (p.has("repair")) return repairMeshFile(in, out);
    std::vector<int32_t> labels;
    try {
      labels = parseLabelSet(p.require("label"));
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--label: ") + e.what());
    }
    MeshOptions options;
    options.smoothing = p.number("smooth", 0.5, 0.0, 1.0);
    options.smooth = options.smoothing > 0.0;
    options.maxTriangles = size_t(p.integer("triangles", 0, 0, 100000000));
    const bool tty = ::isatty(2);

    CacheKey key("segment-mesh-v1");
    key.addFile("labels", in).add("label", labels).add("smooth", options.smoothing)
        .add("triangles", double(options.maxTriangles));
    const GeometryCache cache(p.get("cache") ? std::filesystem::path(*p.get("cache")) : GeometryCache::defaultDirectory());
    const bool useCache = !p.has("no-cache");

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
    std::cout << "wrote " << out.string() << ": " << mesh->triangleCount() << " triangles, "
              << mesh->vertexCount() << " vertices\n" << summary << "\n";
    return 0;
  } catch (const UsageError& e) {
    std::cerr << "incise mesh: " << e.what() << "\n" << kUsage;
    return 2;
  } catch (const std::filesystem::filesystem_error& e) {
    std::cerr << "incise mesh: " << e.what() << "\n";
    return 1;
  } catch (const InputError& e) {
    std::cerr << "incise mesh: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace incise::app
