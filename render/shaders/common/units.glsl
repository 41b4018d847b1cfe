// Texture units and uniform-block bindings of the GL renderers, named once. GLSL
// includes this file (`layout(binding = UNIT_VOLUME)`), C++ includes it through
// render/common/units.h (`bindTexture(unit::Volume, ...)`): plain #defines and line
// comments, valid in both languages. A number appears here and nowhere else.
#ifndef INCISE_UNITS_GLSL
#define INCISE_UNITS_GLSL

// Both renderers: the data (render/common/volume_textures.h).
#define UNIT_VOLUME 0            // R32F 3D: physical values (ray caster: R16_SNORM / R16 for integer data)
#define UNIT_TRANSFER 1          // RGBA32F 1D: transfer table (colour, tau)
#define UNIT_GRADIENT 2          // RGBA32F 3D: precomputed gradient (shading; ray caster on integer data: RGBA16F)

// Ray caster techniques (render/ray/).
#define UNIT_RAY_CLIP_LAYERS 3   // RG32F 2D array: peeled depth layers (ray-depth)
#define UNIT_RAY_CLIP_NORMALS 4  // RGBA32F 2D array: their face normals
#define UNIT_RAY_CLIP_VOLUME 5   // R32F 3D: clip mask / signed distance (voxel)
#define UNIT_LABELS 6            // R32I / R16I / R8I 3D: label map (tagging)
#define UNIT_TAG_TRANSFER 7      // RGBA32F 1D array: per-segment transfer tables (tagging)
#define UNIT_SEGMENT_DISTANCE0 8 // RGBA32F 3D: segment distances 0-3 (smooth boundaries)
#define UNIT_SEGMENT_DISTANCE1 9 // RGBA32F 3D: segment distances 4-7
#define UNIT_OCCUPANCY 10        // R8 3D: one texel per brick, 0 where empty (empty-space skipping)

// Slice techniques (render/slice/): a technique's own textures, and the clip-face passes.
#define UNIT_SLICE_CLIP0 4       // first technique texture (z_front, z_mid/scale, pairs, clip volume)
#define UNIT_SLICE_CLIP1 5       // second (z_back, layer normals)
#define UNIT_SLICE_PASS0 6       // near-plane closing pass: z_front
#define UNIT_SLICE_PASS1 7       // near-plane closing pass: z_back
#define UNIT_SLICE_FACE_DEPTH 11   // the convex techniques' nearest clip faces (skin, surface model): window depth
#define UNIT_SLICE_FACE_NORMALS 12 // and their unit normals (apart from tagging's units 6 and 7)
#define UNIT_PEEL_PREVIOUS 0     // depth peeling: the previous layer's depth and key (render/common/depth_layers.h)
#define UNIT_PEEL_NEAREST 1      // depth peeling: this layer's depth (found by the depth pass)

// Uniform blocks (std140).
#define BLOCK_RAY_PARAMS 0       // the ray caster's camera and step block
#define BLOCK_CLIP_SHAPES 1      // the analytic technique's posed shapes
#define BLOCK_SHADING 2          // the optical model's parameters (both renderers)
#define BLOCK_SEGMENT_STYLES 3   // volume tagging's style table
#define BLOCK_SLICE_PARAMS 4     // the slice renderer's camera, step and transfer block

// Atomic counters.
#define ATOMIC_RAY_INTERVAL_OVERFLOW 0  // ray caster: pixels whose clip intervals exceeded MAX_INTERVALS

// Image units.
#define IMAGE_BRICK_ACCUM 0  // RGBA32F 2D: ray caster over bricks, colour and transmittance between the draws
#define IMAGE_BRICK_INTERVALS 1       // RGBA32F 2D array: bricks with voxel clipping, each ray's clip intervals (two a layer)
#define IMAGE_BRICK_INTERVAL_FLAGS 2  // R32UI 2D: their count (bits 0-7) and which start on the clip surface (bit 8 + i)
// Depth layers in one draw (render/common/depth_layers.h: depth_fragments.frag, depth_resolve.frag).
#define IMAGE_PEEL_COUNT 3             // R32UI 2D: fragments per pixel (then the layers the resolve wrote there)
#define IMAGE_PEEL_WRITTEN 4           // R32UI 2D: the layers the previous build wrote per pixel
#define IMAGE_PEEL_FRAGMENTS 5         // RGBA32F 2D array: each pixel's fragments (depth, key, code, 0), unsorted
#define IMAGE_PEEL_FRAGMENT_NORMALS 6  // RGBA32F 2D array: their face normals
#define IMAGE_PEEL_LAYERS 7            // RG32F 2D array: the layers (DepthLayers::texture)
#define IMAGE_PEEL_LAYER_NORMALS 8     // RGBA32F 2D array: their normals (DepthLayers::normals)
#define IMAGE_PEEL_STATS 9             // R32UI 2D, 4 x height: per row the longest list, first / last x, cap-hit pixels

#endif
