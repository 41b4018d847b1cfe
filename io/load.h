#pragma once
// Loading by path: the one entry point the app and the renderers use. The format is
// chosen from the path (folder: DICOM series; .nii/.nii.gz; .nrrd/.nhdr/.seg.nrrd;
// mesh extensions); every failure throws InputError naming the file and the field.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "io/label_map.h"
#include "io/triangle_mesh.h"
#include "io/volume.h"

namespace incise {

struct LoadOptions {
  std::string series;          // DICOM folder with several series: index ("0") or SeriesInstanceUID
  bool allowResample = false;  // DICOM with uneven spacing: resample (reported) instead of refusing
  bool progress = true;        // progress bar on stderr when it is a terminal
  // Receives one line per thing the loader did or noticed that the user should know:
  // resampling, narrowed data types, labels missing from the table. May be null.
  std::vector<std::string>* notes = nullptr;
};

// A summary of one DICOM series in a folder (for listing and choosing).
struct SeriesSummary {
  std::string uid;  // may be empty
  std::string description;
  int slices = 0;
  int rows = 0, columns = 0;
  std::string modality;  // "CT", "MR", ...
};

Volume loadVolume(const std::filesystem::path& path, const LoadOptions& options = {});
LabelMap loadLabelMap(const std::filesystem::path& path, const LoadOptions& options = {});
// Files in the folder that claim to be DICOM but cannot be read go to options.notes.
std::vector<SeriesSummary> listDicomSeries(const std::filesystem::path& folder, const LoadOptions& options = {});
// True when the file declares itself a label map (.seg.nrrd, NIfTI label intent, an
// embedded or sidecar label table): what `incise info` uses to choose.
bool looksLikeLabelMap(const std::filesystem::path& path);
bool looksLikeMesh(const std::filesystem::path& path);

// A label map on another grid: resampled (nearest) onto `target` when both cover the
// same patient space (`report` says so), InputError when they do not overlap.
LabelMap resampleLabelsOnto(const LabelMap& labels, const Grid& target, const std::string& file,
                            std::string* report = nullptr);

// Meshes: STL (ASCII/binary), OBJ, PLY, OFF, VTK, VTP; mm in the patient frame.
TriangleMesh loadMesh(const std::filesystem::path& path);
// The same, then `transform` (e.g. a registration, mm to mm) applied to the vertices.
TriangleMesh loadMesh(const std::filesystem::path& path, const glm::dmat4& transform);
void saveMesh(const std::filesystem::path& path, const TriangleMesh& mesh);  // .stl .obj .ply .off .vtp

// NIfTI output (written atomically): volumes keep their scalar type, label maps are int32
// (uint8/int16 when their labels fit) and carry their label table.
void saveNifti(const std::filesystem::path& path, const Volume& volume);
void saveNifti(const std::filesystem::path& path, const LabelMap& labels);

}  // namespace incise
