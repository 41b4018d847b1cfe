// Fills hook `clip_surface` without a clip surface model: the volume-lit colour, no layer.
vec3 clipSurfaceShade(vec3 p, vec3 colour, vec3 toEye, bool skin, vec3 clipNormal, vec3 volumeLit) { return volumeLit; }
vec4 clipSurfaceLayer(vec3 tex, vec3 d, vec3 n, float len) { return vec4(0.0); }
