// Fills hook `gradient` for unshaded variants: nothing calls it, so no texture is read.
vec3 volumeGradient(vec3 tex) { return vec3(0.0); }
