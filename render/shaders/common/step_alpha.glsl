// Opacity of a step of optical depth x = tau ds >= 0, optics::stepAlpha (render/optical_model.h).
// 1 - exp(-x) in float keeps one or two digits for x ~ 1e-6 (a very transparent transfer
// function, the sliver of a shortened last step): exp(-x) rounds to a float within 6e-8
// of 1. Below 1e-2 the series to x^4 is exact to float precision (its error is x^5 / 120);
// above, 1 - exp(-x) loses less than 1e-5 of its value.
float stepAlpha(float x) {
  return x < 1.0e-2 ? x * (1.0 - x * (0.5 - x * (1.0 / 6.0 - x * (1.0 / 24.0)))) : 1.0 - exp(-x);
}
