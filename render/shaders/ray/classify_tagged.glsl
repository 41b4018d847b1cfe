// Fills hook `classify` with volume tagging (common/classify_tagged.glsl) on the RayParams
// block's transfer mapping.
#define INCISE_TRANSFER_MAP ray.transfer
#include "common/classify_tagged.glsl"
