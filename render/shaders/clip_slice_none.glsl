// No clipping.
bool clipKeep(vec3 world) { return true; }
