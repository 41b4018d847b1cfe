// Fills hook `classify` with the 1D transfer function (common/classify_tf.glsl) of the RayParams block.
#define INCISE_TRANSFER_MAP ray.transfer
#include "common/classify_tf.glsl"
