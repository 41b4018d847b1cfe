// No clipping.
float clipWeight(vec3 world) { return 1.0; }
// Depth-based tests see only this fragment's own pixel and depth: no exploded view.
float removedWeight(vec3 world) { return 0.0; }
