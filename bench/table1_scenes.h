#pragma once
// The scenes of the Table 1 benchmark (bench_table1.cpp) and of its VTK peer
// (vtk_peer/vtk_peer.cpp), GL-free so both programs build the same volume, transfer
// function, camera, step and clip objects from one definition.
//
// Data sets: "engine" and "bonsai" (../shared/data/opensciviz-engine-bonsai, uint8, 1 mm)
// and "ct" (TotalSegmentator example_ct_sm, int16 HU, 3 mm, with its 41-label map; the
// segment clip is the liver, label 5). The step is one voxel (the finest spacing); the
// camera is Camera::framing at azimuth 30, elevation 20 (what `incise render` picks).
#include <string>
#include <vector>

#include "render/scene.h"
#include "render/volume_data.h"

namespace incise::bench {

struct Dataset {
  std::string name;
  std::string path, labelsPath;
  VolumeData data;
  TransferFunction tf;
  Camera camera;
  double stepMm = 1.0;
  std::vector<int> segment;  // the segment clip (labels), empty without a label map
  double loadMs = 0.0;       // file read + conversion to physical floats
  double convertMs = 0.0;    // of which the conversion (VolumeData::fromVolume)
};

// `dataRoot`: the folder holding opensciviz-engine-bonsai/ and totalsegmentator-ct-mr-examples/.
// Throws InputError (from io) when a file is missing or unreadable.
Dataset loadDataset(const std::string& name, const std::string& dataRoot);
const std::vector<std::string>& datasetNames();  // engine, bonsai, ct

enum class RowRenderer { Ray, Slice };
// What cuts the volume in a row: nothing, a half-space through the centre (normal +x of the
// view's right, removing half the volume), a sphere (convex), the concave object (a torus
// through the volume for engine/bonsai, the segment for the CT).
enum class RowObject { None, HalfSpace, Sphere, Concave };
enum class RowShading { Off, Volume, OnTheFly, Skin, Impregnation, Surface };

struct Row {
  std::string id;  // stable key ("ray.none.off") for scripts joining runs
  RowRenderer renderer;
  ClipTechnique technique;
  ClipMode mode;
  RowObject object;
  RowShading shading;
};
const char* rowShadingName(RowShading s);
const char* rowObjectName(RowObject o, const Dataset& d);

// Every row of the table (no clipping, each depth technique, ray-depth, voxel binary and
// distance, both renderers, shading off and on with each clip-surface model; the ray caster's
// probes too: sphere, ray-depth and voxel distance, whose screen footprints are those of the
// probe, docs/performance.md).
std::vector<Row> table1Rows();

// The scene of `row` on `d` at size x size.
Scene sceneFor(const Dataset& d, const Row& row, int size);

// A synthetic int16 CT (HU) of `dims` voxels at `spacing` mm: air around an elliptic body
// (soft tissue 40 HU with +-30 HU texture), two lungs (-800), a spine (700) and a liver
// (60); labels 1 lung, 2 spine, 3 liver, 4.. small nodules. For scale tests (512x512x1000).
struct SyntheticCt {
  Volume volume;
  LabelMap labels;
};
SyntheticCt syntheticCt(glm::ivec3 dims, glm::dvec3 spacing);
// A dataset from a synthetic CT (TF ct-soft-tissue, the table's camera and step).
Dataset syntheticDataset(glm::ivec3 dims, glm::dvec3 spacing);

}  // namespace incise::bench
