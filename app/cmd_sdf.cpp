// incise sdf (LABELS --label N | --mesh M) --out sdf.nii.gz [--spacing MM]: a signed
// distance volume (mm, negative inside) for voxel clipping, cached on disk by its inputs.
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
#include "segmentation/distance_transform.h"
#include "segmentation/geometry_cache.h"
#include "segmentation/label_to_mesh.h"
#include "segmentation/mesh_distance.h"

namespace incise::app {
namespace {

struct SdfArgs {
  std::string labels, label, mesh, out, cache;
  double spacing = 0.0, band = 3.0;
  bool noCache = false;
};

int runSdf(const SdfArgs& a) {
  const bool fromMesh = !a.mesh.empty();
  if (fromMesh == !a.labels.empty() || (fromMesh && !a.label.empty()) || (!fromMesh && a.label.empty()))
    throw UsageError("give either LABELS with --label N, or --mesh MESH");
  if (a.out.empty()) throw UsageError("--out is required");
  const std::filesystem::path out = a.out;
  const std::string name = out.filename().string();
  if (name.size() < 4 ||
      (name.substr(name.size() - 4) != ".nii" && (name.size() < 7 || name.substr(name.size() - 7) != ".nii.gz")))
    throw UsageError("--out: '" + out.string() + "' must end in .nii or .nii.gz");
  const double spacing = a.spacing;
  const bool tty = ::isatty(2);
  const bool useCache = !a.noCache;
  const GeometryCache cache(!a.cache.empty() ? std::filesystem::path(a.cache) : GeometryCache::defaultDirectory());

  std::optional<SignedDistanceVolume> sdf;
  std::string summary;
  auto store = [&](const CacheKey& key) {
    try {
      cache.storeSdf(key, *sdf);
    } catch (const std::exception& e) {
      std::cerr << "incise sdf: warning: not cached: " << e.what() << "\n";
    }
  };
  const auto start = std::chrono::steady_clock::now();
  if (!fromMesh) {
    const std::filesystem::path in = a.labels;
    std::vector<int32_t> labels;
    try {
      labels = parseLabelSet(a.label);
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--label: ") + e.what());
    }
    CacheKey key("label-sdf-v1");
    key.addFile("labels", in).add("label", labels).add("spacing", spacing);
    if (useCache) sdf = cache.loadSdf(key);
    if (sdf) {
      summary = "from cache " + cache.entryPath(key).string();
    } else {
      const LabelMap lm = loadLabelMap(in);
      try {
        requireLabelsPresent(lm, labels);
      } catch (const std::invalid_argument& e) {
        throw InputError(in.string(), "label", e.what());
      }
      ProgressBar bar("distance", 1, tty);
      LabelDistanceOptions o;
      o.spacing = spacing;
      sdf = signedDistanceFromLabels(lm, labels, o);
      bar.finish();
      summary = "exact EDT of label(s) " + a.label;
      if (useCache) store(key);
    }
  } else {
    const std::filesystem::path in = a.mesh;
    const double band = a.band;
    CacheKey key("mesh-sdf-v1");
    key.addFile("mesh", in).add("spacing", spacing).add("band", band);
    if (useCache) sdf = cache.loadSdf(key);
    if (sdf) {
      summary = "from cache " + cache.entryPath(key).string();
    } else {
      const TriangleMesh mesh = loadMesh(in);
      glm::dvec3 lo, hi;
      mesh.bounds(lo, hi);
      const double h = spacing > 0.0 ? spacing : std::max(glm::length(hi - lo) / 128.0, 1e-6);
      const Grid grid = gridAroundMesh(mesh, h, (band > 0.0 ? band + 1.0 : 4.0) * h);
      ProgressBar bar("distance", 1, tty);
      MeshDistanceOptions o;
      o.bandVoxels = band;
      MeshDistanceReport rep;
      try {
        sdf = meshSignedDistance(mesh, grid, o, &rep);
      } catch (const MeshSignError& e) {
        throw InputError(in.string(), "mesh", e.what());
      }
      bar.finish();
      summary = rep.describe();
      if (useCache) store(key);
    }
  }
  saveNifti(out, sdf->toVolume());  // atomic: no partial file on failure
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  float lo, hi;
  sdf->range(lo, hi);
  std::cout << "wrote " << out.string() << ": " << sdf->grid.describe() << ", distance " << lo << " .. " << hi
            << " mm, " << secs << " s\n"
            << summary << "\n";
  return 0;
}

}  // namespace

void addSdfCommand(CLI::App& root) {
  auto a = std::make_shared<SdfArgs>();
  CLI::App& cmd = addCommand(root, "sdf", "compute a signed distance volume from segments or a mesh");
  cmd.footer(
      "LABELS --label N: exact Euclidean distance transform of the segment(s), surface between voxel\n"
      "centres, on the label grid or (--spacing) a grid over its extent. --mesh MESH: AABB-tree distance\n"
      "in a narrow band, sign by ray parity; open or overlapping meshes are refused.");
  cmd.add_option("LABELS", a->labels, "label map (with --label)");
  cmd.add_option("--label", a->label, "the segment(s); several labels form one object")->type_name("N[,M...]");
  cmd.add_option("--mesh", a->mesh, "closed mesh (.stl .obj .ply .off .vtk .vtp)")->type_name("MESH");
  cmd.add_option("--out", a->out, "NIfTI float32, mm, negative inside; required")->type_name("FILE.nii.gz");
  cmd.add_option("--spacing", a->spacing,
                 "isotropic grid spacing (labels: default the label grid; mesh: default 1/128 of the mesh's "
                 "bounding-box diagonal)")
      ->type_name("MM")
      ->check(numberIn(0.0, 1000.0));
  cmd.add_option("--band", a->band,
                 "mesh: exact distances within V voxels of the surface, clamped beyond "
                 "(default 3; 0 = everywhere)")
      ->type_name("V")
      ->check(numberIn(0.0, 1000.0));
  cmd.add_option("--cache", a->cache, "cache folder (default $XDG_CACHE_HOME/incise)")->type_name("DIR");
  cmd.add_flag("--no-cache", a->noCache, "do not read or write the cache");
  onRun(cmd, [a] { return runSdf(*a); });
}

}  // namespace incise::app
