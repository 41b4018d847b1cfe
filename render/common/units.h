#pragma once
// Texture units and uniform-block bindings for C++: the numbers come from
// render/shaders/common/units.glsl, the one place they are written, which the shaders
// include too. Use these names, never a bare unit number.
#include "render/gl/gl_functions.h"
#include "render/shaders/common/units.glsl"

namespace incise::unit {

inline constexpr GLuint Volume = UNIT_VOLUME;
inline constexpr GLuint Transfer = UNIT_TRANSFER;
inline constexpr GLuint Gradient = UNIT_GRADIENT;
inline constexpr GLuint RayClipLayers = UNIT_RAY_CLIP_LAYERS;
inline constexpr GLuint RayClipNormals = UNIT_RAY_CLIP_NORMALS;
inline constexpr GLuint RayClipVolume = UNIT_RAY_CLIP_VOLUME;
inline constexpr GLuint Labels = UNIT_LABELS;
inline constexpr GLuint TagTransfer = UNIT_TAG_TRANSFER;
inline constexpr GLuint SegmentDistance0 = UNIT_SEGMENT_DISTANCE0;
inline constexpr GLuint SegmentDistance1 = UNIT_SEGMENT_DISTANCE1;
inline constexpr GLuint Occupancy = UNIT_OCCUPANCY;
inline constexpr GLuint SliceClip0 = UNIT_SLICE_CLIP0;
inline constexpr GLuint SliceClip1 = UNIT_SLICE_CLIP1;
inline constexpr GLuint SlicePass0 = UNIT_SLICE_PASS0;
inline constexpr GLuint SlicePass1 = UNIT_SLICE_PASS1;
inline constexpr GLuint SliceFaceDepth = UNIT_SLICE_FACE_DEPTH;
inline constexpr GLuint SliceFaceNormals = UNIT_SLICE_FACE_NORMALS;
inline constexpr GLuint PeelPrevious = UNIT_PEEL_PREVIOUS;
inline constexpr GLuint PeelNearest = UNIT_PEEL_NEAREST;

}  // namespace incise::unit

namespace incise::block {

inline constexpr GLuint RayParams = BLOCK_RAY_PARAMS;
inline constexpr GLuint ClipShapes = BLOCK_CLIP_SHAPES;
inline constexpr GLuint Shading = BLOCK_SHADING;
inline constexpr GLuint SegmentStyles = BLOCK_SEGMENT_STYLES;
inline constexpr GLuint SliceParams = BLOCK_SLICE_PARAMS;
inline constexpr GLuint RayIntervalOverflow = ATOMIC_RAY_INTERVAL_OVERFLOW;  // atomic counter buffer binding

}  // namespace incise::block

namespace incise::image {

inline constexpr GLuint PeelCount = IMAGE_PEEL_COUNT;  // image units (glBindImageTexture)
inline constexpr GLuint PeelWritten = IMAGE_PEEL_WRITTEN;
inline constexpr GLuint PeelFragments = IMAGE_PEEL_FRAGMENTS;
inline constexpr GLuint PeelFragmentNormals = IMAGE_PEEL_FRAGMENT_NORMALS;
inline constexpr GLuint PeelLayers = IMAGE_PEEL_LAYERS;
inline constexpr GLuint PeelLayerNormals = IMAGE_PEEL_LAYER_NORMALS;
inline constexpr GLuint PeelStats = IMAGE_PEEL_STATS;

}  // namespace incise::image
