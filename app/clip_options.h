#pragma once
// Clipping from the command line for the common cases, so a quick illustration needs no
// scene file (issue 15). Given options replace the scene file's clip objects; everything
// ends up in the Scene, so --save-scene writes it and the file re-renders the same image.
//   --cut-labels 5,1          cut segments 5 and 1 of the label map away
//   --probe-labels 5          keep only segment 5 (a probe)
//   --clip-sphere X,Y,Z,R     a sphere (mm, world LPS)
//   --clip-box X,Y,Z,HX,HY,HZ a box by centre and half extents (axis aligned)
//   --clip-plane X,Y,Z,NX,NY,NZ  the half-space behind the plane through X,Y,Z with normal N
//                             (a cut removes it, keeping the side N points to)
//   --clip-mode cut|probe, --clip-combine union|intersection
//   --technique NAME          default: analytic for shapes alone, ray-depth with segments
//   --clip-surface MODEL      none|skin|impregnation|surface (turns on shading with a headlight)
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "render/scene.h"

namespace incise::app {

struct ClipArgs {
  std::string cutLabels, probeLabels, technique, clipSurface, mode, combine;
  std::vector<std::string> spheres, boxes, planes;
  bool any() const {
    return !cutLabels.empty() || !probeLabels.empty() || !spheres.empty() || !boxes.empty() || !planes.empty();
  }
};

void addClipOptions(CLI::App& command, ClipArgs& args);
// Throws UsageError for contradictions (--cut-labels with --probe-labels, ...).
void applyClipOptions(const ClipArgs& args, Scene& scene, std::vector<std::string>& notes);

}  // namespace incise::app
