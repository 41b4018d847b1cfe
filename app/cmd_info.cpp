// `incise info PATH`: what a file or DICOM folder holds, as the loaders see it.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "app/commands.h"
#include "io/error.h"
#include "io/grid_mapping.h"
#include "io/load.h"

namespace incise::app {
namespace {

const char* kUsage =
    "usage: incise info PATH [--series N|UID] [--labels] [--resample]\n"
    "  PATH: a DICOM folder or file, .nii/.nii.gz, .nrrd/.nhdr/.seg.nrrd, or a mesh\n"
    "        (.stl .obj .ply .off .vtk .vtp)\n"
    "  --series   choose a series in a folder holding several\n"
    "  --labels   read the image as a label map\n"
    "  --resample allow resampling an irregular or tilted DICOM series\n";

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

}  // namespace

int runInfo(const Args& args) {
  std::string path;
  LoadOptions options;
  bool asLabels = false;
  for (size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--series" && i + 1 < args.size()) options.series = args[++i];
    else if (args[i] == "--labels") asLabels = true;
    else if (args[i] == "--resample") options.allowResample = true;
    else if (args[i] == "-h" || args[i] == "--help") { std::cout << kUsage; return 0; }
    else if (!args[i].empty() && args[i][0] == '-') { std::cerr << "incise info: unknown option " << args[i] << "\n" << kUsage; return 2; }
    else if (path.empty()) path = args[i];
    else { std::cerr << kUsage; return 2; }
  }
  if (path.empty()) { std::cerr << kUsage; return 2; }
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
      const LabelMap lm = loadLabelMap(path, options);
      out << path << ": label map\n";
      printGrid(out, lm.grid);
      const auto counts = lm.voxelCounts();
      out << "  labels:      " << counts.size() << " present, " << lm.table.size() << " in the table\n";
      for (const auto& [value, count] : counts)
        out << "    " << value << "\t" << lm.nameOf(value) << "\t" << count << " voxels\n";
    } else {
      if (std::filesystem::is_directory(path)) {
        const auto series = listDicomSeries(path, options);
        out << path << ": DICOM folder, " << series.size() << " series\n";
        for (size_t i = 0; i < series.size(); ++i)
          out << "  [" << i << "] " << series[i].modality << " '" << series[i].description << "', "
              << series[i].slices << " slice(s) of " << series[i].columns << "x" << series[i].rows << ", UID "
              << (series[i].uid.empty() ? "(empty or missing)" : series[i].uid) << "\n";
        if (series.size() > 1 && options.series.empty()) {
          printNotes(out, notes);
          std::cout << out.str() << "choose one with --series N for details\n";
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

}  // namespace incise::app
