// `incise info PATH`: what a file or DICOM folder holds, as the loaders see it.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "app/cli.h"
#include "app/commands.h"
#include "io/error.h"
#include "io/grid_mapping.h"
#include "io/load.h"

namespace incise::app {
namespace {

struct InfoArgs {
  std::string path;
  LoadOptions options;
  bool asLabels = false;
};

void printGrid(std::ostream& out, const Grid& g) {
  out << "  dimensions:  " << g.dims.x << " x " << g.dims.y << " x " << g.dims.z << " voxels\n"
      << "  spacing:     " << g.spacing.x << " x " << g.spacing.y << " x " << g.spacing.z << " mm\n"
      << "  origin:      (" << g.origin.x << ", " << g.origin.y << ", " << g.origin.z << ") mm, LPS\n"
      << "  orientation: " << orientationCode(g) << " (direction of increasing i, j, k)\n"
      << "  direction:   i (" << g.direction[0].x << ", " << g.direction[0].y << ", " << g.direction[0].z << ")\n"
      << "               j (" << g.direction[1].x << ", " << g.direction[1].y << ", " << g.direction[1].z << ")\n"
      << "               k (" << g.direction[2].x << ", " << g.direction[2].y << ", " << g.direction[2].z << ")\n";
}

std::string unitText(const Volume& v) {
  if (v.unit.empty()) return "(unit unknown)";
  std::string s = v.unit == "HU" ? "HU (Hounsfield units" : v.unit;
  if (!v.unitSource.empty()) s += (v.unit == "HU" ? ", from " : " (from ") + v.unitSource;
  return s + (v.unit == "HU" || !v.unitSource.empty() ? ")" : "");
}

void printNotes(std::ostream& out, const std::vector<std::string>& notes) {
  for (const auto& n : notes) out << "  note: " << n << "\n";
}

void printLabels(std::ostream& out, const std::string& path, const LoadOptions& options) {
  const LabelMap lm = loadLabelMap(path, options);
  out << path << ": label map\n";
  printGrid(out, lm.grid);
  const auto counts = lm.voxelCounts();
  out << "  labels:      " << counts.size() << " present, " << lm.table.size() << " in the table\n";
  for (const auto& [value, count] : counts)
    out << "    " << value << "\t" << lm.nameOf(value) << "\t" << count << " voxels\n";
}

int runInfo(InfoArgs a) {
  const std::string& path = a.path;
  LoadOptions& options = a.options;
  const bool asLabels = a.asLabels;
  if (path.empty()) throw UsageError("expected a PATH");
  std::vector<std::string> notes;
  options.notes = &notes;
  std::ostringstream out;
  out.precision(6);
  try {
    if (looksLikeMesh(path)) {
      const TriangleMesh mesh = loadMesh(path);
      glm::dvec3 lo, hi;
      mesh.bounds(lo, hi);
      out << path << ": triangle mesh\n  " << analyzeMesh(mesh).describe() << "\n"
          << "  bounds:      (" << lo.x << ", " << lo.y << ", " << lo.z << ") to (" << hi.x << ", " << hi.y << ", "
          << hi.z << ") mm\n";
    } else if (asLabels || looksLikeLabelMap(path)) {
      printLabels(out, path, options);
    } else {
      if (std::filesystem::is_directory(path)) {
        const auto series = listDicomSeries(path, options);
        out << path << ": DICOM folder, " << series.size() << " series\n";
        for (size_t i = 0; i < series.size(); ++i)
          out << "  [" << i << "] " << series[i].modality << " '" << series[i].description << "', " << series[i].slices
              << " slice(s) of " << series[i].columns << "x" << series[i].rows << ", UID "
              << (series[i].uid.empty() ? "(empty or missing)" : series[i].uid) << "\n";
        if (series.size() > 1 && options.series.empty()) {
          printNotes(out, notes);
          std::cout << out.str() << "choose one with --series N for details\n";
          return 0;
        }
        if (series.size() == 1 && series[0].modality == "SEG") {  // a folder holding a DICOM SEG
          printLabels(out, path, options);
          printNotes(out, notes);
          std::cout << out.str();
          return 0;
        }
      }
      const Volume v = loadVolume(path, options);
      out << path << ": volume\n";
      printGrid(out, v.grid());
      const ValueRange r = v.range();
      out << "  scalar type: " << scalarTypeName(v.scalarType()) << " (rescale slope " << v.rescaleSlope()
          << ", intercept " << v.rescaleIntercept() << ")\n"
          << "  value range: " << r.min << " .. " << r.max << " " << unitText(v) << "\n";
    }
    printNotes(out, notes);
  } catch (const InputError& e) {
    std::cerr << "incise info: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "incise info: " << path << ": " << e.what() << "\n";
    return 1;
  }
  std::cout << out.str();
  return 0;
}

}  // namespace

void addInfoCommand(CLI::App& root) {
  auto a = std::make_shared<InfoArgs>();
  CLI::App& cmd = addCommand(root, "info", "describe a volume, label map, DICOM folder or mesh");
  cmd.add_option("PATH", a->path,
                 "a DICOM folder or file, .nii/.nii.gz, .nrrd/.nhdr/.seg.nrrd, or a mesh (.stl .obj .ply .off .vtk "
                 ".vtp)");
  cmd.add_option("--series", a->options.series, "choose a series in a folder holding several")->type_name("N|UID");
  cmd.add_flag("--labels", a->asLabels, "read the image as a label map");
  cmd.add_flag("--resample", a->options.allowResample, "allow resampling an irregular or tilted DICOM series");
  onRun(cmd, [a] { return runInfo(*a); });
}

}  // namespace incise::app
