#include "segmentation/distance_transform.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "io/error.h"
#include "segmentation/parallel.h"

namespace incise {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// Scratch space for one thread's 1D transforms.
struct LineBuffers {
  std::vector<float> f, d;
  std::vector<int32_t> arg, v, nearIn;
  std::vector<double> z;
  explicit LineBuffers(int n) : f(n), d(n), arg(n), v(n), nearIn(n), z(size_t(n) + 1) {}
};

// Lower envelope of the parabolas w (p - q)^2 + f(q) over the finite samples q; w is the
// squared spacing. d[p] = min_q (...) and arg[p] = the minimizing q, or -1 with d = inf
// when the line has no finite sample.
void edt1d(LineBuffers& b, int n, double w) {
  const float* f = b.f.data();
  int32_t* v = b.v.data();
  double* z = b.z.data();
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (!(f[q] < kInf)) continue;
    const double fq = double(f[q]) + w * double(q) * double(q);
    if (k < 0) {
      k = 0;
      v[0] = q;
      z[0] = -std::numeric_limits<double>::infinity();
      z[1] = std::numeric_limits<double>::infinity();
      continue;
    }
    double s;
    for (;;) {
      const int r = v[k];
      s = (fq - (double(f[r]) + w * double(r) * double(r))) / (2.0 * w * double(q - r));
      if (s <= z[k] && k > 0) {
        --k;
        continue;
      }
      break;
    }
    if (s <= z[k]) {  // k == 0 and q dominates everywhere
      v[0] = q;
      z[1] = std::numeric_limits<double>::infinity();
      continue;
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = std::numeric_limits<double>::infinity();
  }
  if (k < 0) {
    std::fill(b.d.begin(), b.d.begin() + n, kInf);
    std::fill(b.arg.begin(), b.arg.begin() + n, -1);
    return;
  }
  k = 0;
  for (int p = 0; p < n; ++p) {
    while (z[k + 1] < double(p)) ++k;
    const double dp = double(p - v[k]);
    b.d[p] = float(w * dp * dp + double(f[v[k]]));
    b.arg[p] = v[k];
  }
}

// The first pass over a binary input (0 at features, inf elsewhere) is a plain 1D
// distance to the nearest feature: two scans instead of the parabola envelope.
void binaryLine(LineBuffers& b, int n, double w) {
  int last = -1;
  for (int p = 0; p < n; ++p) {
    if (b.f[p] == 0.0f) last = p;
    b.arg[p] = last;
  }
  int next = -1;
  for (int p = n - 1; p >= 0; --p) {
    if (b.f[p] == 0.0f) next = p;
    const int prev = b.arg[p];
    const int q = prev < 0 ? next : next < 0 ? prev : (p - prev <= next - p ? prev : next);
    b.arg[p] = q;
    const double dp = double(p - q);
    b.d[p] = q < 0 ? kInf : float(w * dp * dp);
  }
}

void squaredEdt(std::vector<float>& f, glm::ivec3 dims, glm::dvec3 spacing, std::vector<int32_t>* nearest, int threads,
                bool binaryInput);

}  // namespace

void squaredDistanceTransform(std::vector<float>& f, glm::ivec3 dims, glm::dvec3 spacing, std::vector<int32_t>* nearest,
                              int threads) {
  squaredEdt(f, dims, spacing, nearest, threads, false);
}

namespace {

constexpr int kGroup = 16;

// The 1D transform along `axis` (1: y, 2: z) of every line, kGroup lines with consecutive
// x at a time: reads and writes then touch whole cache lines.
void transformStridedLines(std::vector<float>& f, std::vector<int32_t>* nearest, glm::ivec3 dims, int axis, double w,
                           int threads) {
  const int len = dims[axis];
  const size_t slice = size_t(dims.x) * size_t(dims.y);
  const size_t stride = axis == 1 ? size_t(dims.x) : slice;
  const int outer = axis == 1 ? dims.z : dims.y;  // the other axis
  const size_t outerStride = axis == 1 ? slice : size_t(dims.x);
  const int chunks = (dims.x + kGroup - 1) / kGroup;
  parallelFor(size_t(outer) * size_t(chunks), threads, [&](size_t begin, size_t end) {
    std::vector<LineBuffers> bufs;
    bufs.reserve(kGroup);
    for (int g = 0; g < kGroup; ++g) bufs.emplace_back(len);
    for (size_t job = begin; job < end; ++job) {
      const int o = int(job / size_t(chunks));
      const int x0 = int(job % size_t(chunks)) * kGroup;
      const int G = std::min(kGroup, dims.x - x0);
      const size_t base = size_t(o) * outerStride + size_t(x0);
      bool any[kGroup] = {};
      for (int p = 0; p < len; ++p) {
        const float* src = &f[base + size_t(p) * stride];
        for (int g = 0; g < G; ++g) {
          bufs[g].f[p] = src[g];
          any[g] = any[g] || src[g] < kInf;
        }
      }
      for (int g = 0; g < G; ++g)
        if (any[g]) edt1d(bufs[g], len, w);
      for (int p = 0; p < len; ++p) {
        float* dst = &f[base + size_t(p) * stride];
        for (int g = 0; g < G; ++g)
          if (any[g]) dst[g] = bufs[g].d[p];
      }
      if (nearest) {
        for (int p = 0; p < len; ++p) {
          const int32_t* src = &(*nearest)[base + size_t(p) * stride];
          for (int g = 0; g < G; ++g) bufs[g].nearIn[p] = src[g];
        }
        for (int p = 0; p < len; ++p) {
          int32_t* dst = &(*nearest)[base + size_t(p) * stride];
          for (int g = 0; g < G; ++g)
            if (any[g]) dst[g] = bufs[g].arg[p] < 0 ? -1 : bufs[g].nearIn[bufs[g].arg[p]];
        }
      }
    }
  });
}

void squaredEdt(std::vector<float>& f, glm::ivec3 dims, glm::dvec3 spacing, std::vector<int32_t>* nearest, int threads,
                bool binaryInput) {
  const size_t n = size_t(dims.x) * size_t(dims.y) * size_t(dims.z);
  INCISE_CHECK(f.size() == n, "distance transform input size does not match the grid");
  if (n == 0) return;
  if (nearest) {
    nearest->resize(n);
    for (size_t i = 0; i < n; ++i) (*nearest)[i] = f[i] < kInf ? int32_t(i) : -1;
  }
  const size_t sliceStride = size_t(dims.x) * size_t(dims.y);
  for (int axis = 0; axis < 3; ++axis) {
    const int len = dims[axis];
    const size_t lines = n / size_t(len);
    const size_t stride = axis == 0 ? 1 : axis == 1 ? size_t(dims.x) : sliceStride;
    const double w = spacing[axis] * spacing[axis];
    // Line L starts at: x-lines L*dx; y-lines (x = L % dx, z = L / dx); z-lines L.
    auto lineStart = [&](size_t L) -> size_t {
      if (axis == 0) return L * size_t(dims.x);
      if (axis == 1) return (L / size_t(dims.x)) * sliceStride + L % size_t(dims.x);
      return L;
    };
    if (axis > 0) {
      // y and z lines are strided: gather kGroup neighbouring lines (consecutive x) at a
      // time so every cache line read serves kGroup lines instead of one.
      transformStridedLines(f, nearest, dims, axis, w, threads);
      continue;
    }
    parallelFor(lines, threads, [&](size_t begin, size_t end) {
      LineBuffers b(len);
      for (size_t L = begin; L < end; ++L) {
        const size_t s0 = lineStart(L);
        bool any = false;
        for (int p = 0; p < len; ++p) {
          b.f[p] = f[s0 + size_t(p) * stride];
          any = any || b.f[p] < kInf;
        }
        if (!any) continue;  // stays infinite, nearest stays -1
        if (axis == 0 && binaryInput)
          binaryLine(b, len, w);
        else
          edt1d(b, len, w);
        for (int p = 0; p < len; ++p) f[s0 + size_t(p) * stride] = b.d[p];
        if (nearest) {
          for (int p = 0; p < len; ++p) b.nearIn[p] = (*nearest)[s0 + size_t(p) * stride];
          for (int p = 0; p < len; ++p) (*nearest)[s0 + size_t(p) * stride] = b.arg[p] < 0 ? -1 : b.nearIn[b.arg[p]];
        }
      }
    });
  }
}

}  // namespace

SignedDistanceVolume signedDistanceFromMask(const std::vector<uint8_t>& inside, const Grid& grid, int threads) {
  const size_t n = grid.voxelCount();
  INCISE_CHECK(inside.size() == n, "mask size does not match the grid");
  SignedDistanceVolume out;
  out.grid = grid;
  out.distance.assign(n, 0.0f);
  const size_t insideCount = size_t(std::count_if(inside.begin(), inside.end(), [](uint8_t m) { return m != 0; }));
  if (insideCount == 0 || insideCount == n) {
    std::fill(out.distance.begin(), out.distance.end(), float(insideCount == 0 ? grid.diagonal() : -grid.diagonal()));
    return out;
  }
  const glm::ivec3 dims = grid.dims;
  const glm::dvec3 h = grid.spacing;
  // The nearest outside voxel of an inside voxel lies within the inside set's bounding
  // box grown by one voxel (projecting any farther one onto that box comes closer and
  // stays outside), so the inside pass runs on that box only.
  glm::ivec3 blo(dims), bhi(-1);
  {
    size_t li = 0;
    for (int k = 0; k < dims.z; ++k)
      for (int j = 0; j < dims.y; ++j) {
        const uint8_t* row = &inside[li];
        li += size_t(dims.x);
        // Only rows with an inside voxel matter; find their first and last one.
        const uint8_t* first = std::find_if(row, row + dims.x, [](uint8_t m) { return m != 0; });
        if (first == row + dims.x) continue;
        const uint8_t* last = row + dims.x - 1;
        while (*last == 0) --last;
        blo = glm::min(blo, glm::ivec3(int(first - row), j, k));
        bhi = glm::max(bhi, glm::ivec3(int(last - row), j, k));
      }
  }
  blo = glm::max(blo - 1, glm::ivec3(0));
  bhi = glm::min(bhi + 1, dims - 1);
  // On an isotropic grid the half-voxel offset is the same in every direction and the
  // nearest feature need not be tracked.
  const bool isotropic = std::max({h.x, h.y, h.z}) - std::min({h.x, h.y, h.z}) <= 1e-9 * h.x;
  std::vector<float> f;
  std::vector<int32_t> nearest;
  // Pass 0: distances of outside voxels to the inside set; pass 1: inside to outside.
  for (int pass = 0; pass < 2; ++pass) {
    const bool featureIsInside = pass == 0;
    const glm::ivec3 lo = pass == 0 ? glm::ivec3(0) : blo;
    const glm::ivec3 bd = pass == 0 ? dims : bhi - blo + 1;
    const size_t bn = size_t(bd.x) * size_t(bd.y) * size_t(bd.z);
    auto local = [&](int i, int j, int k) { return (size_t(k) * size_t(bd.y) + size_t(j)) * size_t(bd.x) + size_t(i); };
    f.resize(bn);
    parallelFor(size_t(bd.z), threads, [&](size_t k0, size_t k1) {
      for (size_t k = k0; k < k1; ++k)
        for (int j = 0; j < bd.y; ++j)
          for (int i = 0; i < bd.x; ++i) {
            const bool in = inside[grid.linearIndex(i + lo.x, j + lo.y, int(k) + lo.z)] != 0;
            f[local(i, j, int(k))] = in == featureIsInside ? 0.0f : kInf;
          }
    });
    squaredEdt(f, bd, h, isotropic ? nullptr : &nearest, threads, true);
    const float sign = featureIsInside ? 1.0f : -1.0f;
    parallelFor(size_t(bd.z), threads, [&](size_t k0, size_t k1) {
      for (size_t k = k0; k < k1; ++k)
        for (int j = 0; j < bd.y; ++j)
          for (int i = 0; i < bd.x; ++i) {
            const size_t li = grid.linearIndex(i + lo.x, j + lo.y, int(k) + lo.z), bi = local(i, j, int(k));
            if ((inside[li] != 0) == featureIsInside) continue;  // a feature: the other pass
            if (isotropic) {
              out.distance[li] = sign * float(std::sqrt(double(f[bi])) - 0.5 * h.x);
              continue;
            }
            const int32_t q = nearest[bi];
            const int qi = int(q % bd.x), qj = int((q / bd.x) % bd.y), qk = int(q / (size_t(bd.x) * bd.y));
            const glm::dvec3 v = glm::dvec3(i - qi, j - qj, int(k) - qk) * h;
            const double len = glm::length(v);
            // Half the voxel's extent along v: the surface midway between the two centres.
            const double half = 0.5 * glm::length(h * (v / len));
            out.distance[li] = sign * float(len - half);
          }
    });
  }
  return out;
}

Grid resampledGrid(const Grid& g, double spacingMm) {
  if (!(spacingMm > 0.0) || !std::isfinite(spacingMm))
    throw std::invalid_argument("distance grid spacing must be a positive number of mm");
  Grid r = g;
  r.spacing = glm::dvec3(spacingMm);
  const glm::dvec3 extent = glm::dvec3(g.dims) * g.spacing;
  r.dims = glm::max(glm::ivec3(glm::ceil(extent / spacingMm - 1e-9)), glm::ivec3(1));
  r.origin = g.centre() - r.direction * (r.spacing * (glm::dvec3(r.dims) - 1.0) * 0.5);
  return r;
}

std::vector<uint8_t> labelMaskOnGrid(const LabelMap& labelMap, const std::vector<int32_t>& labels, const Grid& target,
                                     int threads) {
  const Grid& lg = labelMap.grid;
  std::vector<uint8_t> src(lg.voxelCount());
  // A lookup table over the wanted labels' range (labels are small integers).
  const auto [mn, mx] = std::minmax_element(labels.begin(), labels.end());
  const int64_t lo = labels.empty() ? 0 : *mn, hi = labels.empty() ? -1 : *mx;
  std::vector<uint8_t> lut(size_t(std::max<int64_t>(hi - lo + 1, 0)), 0);
  for (int32_t l : labels) lut[size_t(l - lo)] = 1;
  parallelFor(src.size(), threads, [&](size_t b, size_t e) {
    for (size_t i = b; i < e; ++i) {
      const int64_t v = labelMap.labels[i];
      src[i] = v >= lo && v <= hi && lut[size_t(v - lo)];
    }
  });
  if (target.sameAs(lg)) return src;
  std::vector<uint8_t> out(target.voxelCount(), 0);
  auto at = [&](int i, int j, int k) -> double {
    if (i < 0 || j < 0 || k < 0 || i >= lg.dims.x || j >= lg.dims.y || k >= lg.dims.z) return 0.0;
    return src[lg.linearIndex(i, j, k)];
  };
  parallelFor(size_t(target.dims.z), threads, [&](size_t k0, size_t k1) {
    for (size_t k = k0; k < k1; ++k)
      for (int j = 0; j < target.dims.y; ++j)
        for (int i = 0; i < target.dims.x; ++i) {
          const glm::dvec3 p = lg.toIndex(target.toWorld(glm::dvec3(i, j, double(k))));
          const glm::dvec3 fl = glm::floor(p);
          const glm::ivec3 c(fl);
          const glm::dvec3 t = p - fl;
          double s = 0.0;
          for (int dz = 0; dz < 2; ++dz)
            for (int dy = 0; dy < 2; ++dy)
              for (int dx = 0; dx < 2; ++dx) {
                const double wgt = (dx ? t.x : 1 - t.x) * (dy ? t.y : 1 - t.y) * (dz ? t.z : 1 - t.z);
                if (wgt > 0.0) s += wgt * at(c.x + dx, c.y + dy, c.z + dz);
              }
          out[target.linearIndex(i, j, int(k))] = s > 0.5 ? 1 : 0;
        }
  });
  return out;
}

SignedDistanceVolume signedDistanceFromLabels(const LabelMap& labelMap, const std::vector<int32_t>& labels,
                                              const LabelDistanceOptions& options) {
  Grid target = labelMap.grid;
  if (options.target)
    target = *options.target;
  else if (options.spacing > 0.0)
    target = resampledGrid(labelMap.grid, options.spacing);
  return signedDistanceFromMask(labelMaskOnGrid(labelMap, labels, target, options.threads), target, options.threads);
}

}  // namespace incise
