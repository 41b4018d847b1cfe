// incise sdf (LABELS --label N | --mesh M) --out sdf.nii.gz [--spacing MM]: a signed
// distance volume (mm, negative inside) for voxel clipping, cached on disk by its inputs.
#include <chrono>
#include <filesystem>
#include <iostream>
#include <unistd.h>

#include "app/arg_parser.h"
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

constexpr const char* kUsage = R"(usage: incise sdf (LABELS --label N[,M...] | --mesh MESH) --out FILE.nii.gz [options]
  LABELS --label N  exact Euclidean distance transform of the segment(s), surface between
                    voxel centres, on the label grid or (--spacing) a grid over its extent
  --mesh MESH       closed mesh (.stl .obj .ply .off .vtk .vtp): AABB-tree distance in a
                    narrow band, sign by ray parity; open or overlapping meshes are refused
  --out FILE        NIfTI float32, mm, negative inside
  --spacing MM      isotropic grid spacing (labels: default the label grid; mesh: default
                    1/128 of the mesh's bounding-box diagonal)
  --band V          mesh: exact distances within V voxels of the surface, clamped beyond
                    (default 3; 0 = everywhere)
  --cache DIR       cache folder (default $XDG_CACHE_HOME/incise); --no-cache to bypass
)";

}  // namespace

int runSdf(const Args& args) {
  try {
    ArgParser p(args, {"label", "mesh", "out", "spacing", "band", "cache"}, {"no-cache"});
    if (p.help()) {
      std::cout << kUsage;
      return 0;
    }
    const bool fromMesh = p.has("mesh");
    if (fromMesh == (p.positional().size() == 1) || p.positional().size() > 1 || (fromMesh && p.has("label")) ||
        (!fromMesh && !p.has("label")))
      throw UsageError("give either LABELS with --label N, or --mesh MESH");
    const std::filesystem::path out = p.require("out");
    const std::string name = out.filename().string();
    if (name.size() < 4 || (name.substr(name.size() - 4) != ".nii" && (name.size() < 7 || name.substr(name.size() - 7) != ".nii.gz")))
      throw UsageError("--out: '" + out.string() + "' must end in .nii or .nii.gz");
    const double spacing = p.number("spacing", 0.0, 0.0, 1000.0);
    const bool tty = ::isatty(2);
    const bool useCache = !p.has("no-cache");
    const GeometryCache cache(p.get("cache") ? std::filesystem::path(*p.get("cache")) : GeometryCache::defaultDirectory());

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
      const std::filesystem::path in = p.positional()[0];
      std::vector<int32_t> labels;
      try {
        labels = parseLabelSet(p.require("label"));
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
        summary = "exact EDT of label(s) " + p.require("label");
        if (useCache) store(key);
      }
    } else {
      const std::filesystem::path in = *p.get("mesh");
      const double band = p.number("band", 3.0, 0.0, 1000.0);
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
              << " mm, " << secs << " s\n" << summary << "\n";
    return 0;
  } catch (const UsageError& e) {
    std::cerr << "incise sdf: " << e.what() << "\n" << kUsage;
    return 2;
  } catch (const std::filesystem::filesystem_error& e) {
    std::cerr << "incise sdf: " << e.what() << "\n";
    return 1;
  } catch (const InputError& e) {
    std::cerr << "incise sdf: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace incise::app
