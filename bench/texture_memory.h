#pragma once
// The GPU texture memory of the current context, for the table and scaling benchmarks.
#include <algorithm>
#include <cstdint>

#include "render/gl/context.h"

namespace incise::bench {

struct TextureMemory {
  uint64_t bytes3d = 0;     // 3D textures (volume, gradients, labels, clip volumes, ...)
  uint64_t bytesOther = 0;  // 1D / 2D textures (transfer tables, render targets, depth layers)
  int count3d = 0;
};

// Sums level 0 of every texture name of the current context (names 1..maxName): the bytes
// per texel from the component sizes GL reports (red..alpha, depth, stencil bits).
inline TextureMemory textureMemory(const gl::GlContext& ctx, unsigned maxName = 4096) {
  using IsTexture = unsigned char (*)(unsigned);
  using LevelParam = void (*)(unsigned, int, unsigned, int*);
  auto isTexture = reinterpret_cast<IsTexture>(ctx.getProcAddress("glIsTexture"));
  auto param = reinterpret_cast<LevelParam>(ctx.getProcAddress("glGetTextureLevelParameteriv"));
  TextureMemory m;
  if (!isTexture || !param) return m;
  const unsigned kSizes[] = {0x805C /*RED*/,   0x805D /*GREEN*/, 0x805E /*BLUE*/,
                             0x805F /*ALPHA*/, 0x884A /*DEPTH*/, 0x88F1 /*STENCIL*/};
  for (unsigned name = 1; name <= maxName; ++name) {
    if (!isTexture(name)) continue;
    int w = 0, h = 0, d = 0;
    param(name, 0, 0x1000 /*GL_TEXTURE_WIDTH*/, &w);
    param(name, 0, 0x1001 /*GL_TEXTURE_HEIGHT*/, &h);
    param(name, 0, 0x8071 /*GL_TEXTURE_DEPTH*/, &d);
    if (w <= 0) continue;
    int bits = 0;
    for (unsigned q : kSizes) {
      int b = 0;
      param(name, 0, q, &b);
      bits += b;
    }
    const uint64_t bytes = uint64_t(w) * uint64_t(std::max(h, 1)) * uint64_t(std::max(d, 1)) * uint64_t(bits) / 8;
    if (d > 1) {
      m.bytes3d += bytes;
      ++m.count3d;
    } else {
      m.bytesOther += bytes;
    }
  }
  // Clear any error the probes left (a name that is not a texture of a supported target).
  using GetError = unsigned (*)();
  if (auto ge = reinterpret_cast<GetError>(ctx.getProcAddress("glGetError")))
    while (ge() != 0) {}
  return m;
}

}  // namespace incise::bench
