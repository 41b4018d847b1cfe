// Fills hook `shade` for unshaded variants: the emission colour as is (no gradient fetch).
vec3 shadeSample(vec3 p, vec3 tex, vec3 colour, vec3 d, bool skin, vec3 clipNormal) { return colour; }
