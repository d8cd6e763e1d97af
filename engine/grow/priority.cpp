// SPDX-License-Identifier: MIT
#include "engine/grow/priority.h"

#include <algorithm>
#include <atomic>
#include <cmath>

#include "engine/base/check.h"
#include "engine/base/memory_stage.h"
#include "engine/base/parallel.h"

namespace seed {

PriorityFunction::PriorityFunction(const Sampler& sampler, const PriorityField* vesselness,
                                   const PriorityWeights& weights, const TargetMaterial& material, glm::ivec3 seedVoxel,
                                   float positionFalloffMm)
    : sampler_(&sampler), vessel_(vesselness), material_(material), seed_(seedVoxel), spacing_(sampler.spacingMm()) {
  const float sum = weights.sum();
  SEED_CHECK(sum > 0);
  wClass_ = weights.classification / sum;
  wGrad_ = weights.gradient / sum;
  wPos_ = weights.position / sum;
  wVessel_ = weights.vesselness / sum;
  if (wVessel_ > 0) {
    SEED_CHECK(vessel_ != nullptr);
    SEED_CHECK(vessel_->dims == sampler.volume().dims());
  }
  if (material_.halfMaximum && material_.source == MaterialSource::ValueRange)
    material_.lo = std::min(material_.hi, halfMaximumLevel(sampler, material));
  invFalloff_ = positionFalloffMm > 0 ? 1.0f / positionFalloffMm : 1e30f;
  invMaxGradient_ = sampler.maxGradientMagnitude() > 0 ? 1.0f / sampler.maxGradientMagnitude() : 0;
}

float halfMaximumLevel(const Sampler& sampler, const TargetMaterial& m) {
  const double lo = sampler.minValue(), hi = sampler.maxValue();
  if (!(hi > lo)) return m.lo;
  constexpr int kBins = 4096;
  const double scale = kBins / (hi - lo);
  std::vector<int64_t> all(kBins, 0), inside(kBins, 0);
  const glm::ivec3 d = sampler.volume().dims();
  for (int k = 0; k < d.z; ++k)
    for (int j = 0; j < d.y; ++j)
      for (int i = 0; i < d.x; ++i) {
        const float v = sampler.voxelValue(i, j, k);
        if (!std::isfinite(v)) continue;
        const int bin = std::clamp(int((double(v) - lo) * scale), 0, kBins - 1);
        ++all[size_t(bin)];
        if (v >= m.lo && v <= m.hi) ++inside[size_t(bin)];
      }
  // The value at the middle of the bin holding the median.
  auto median = [&](const std::vector<int64_t>& h) {
    int64_t total = 0;
    for (int64_t c : h) total += c;
    if (total == 0) return std::nan("");
    int64_t seen = 0;
    for (int b = 0; b < kBins; ++b)
      if ((seen += h[size_t(b)]) * 2 >= total) return lo + (b + 0.5) / scale;
    return hi;
  };
  const double background = median(all), material = median(inside);
  if (std::isnan(material) || std::isnan(background)) return m.lo;
  return float(0.5 * (background + material));
}

namespace {

// Sampled Gaussian and its first two derivatives for correlation (out[x] = sum in[x+t] w[t]),
// corrected so they are exact on constants, ramps and parabolas.
struct Kernels {
  int radius = 0;
  std::vector<float> g, d1, d2;  // index t + radius
};

Kernels makeKernels(double sigma) {
  Kernels k;
  k.radius = std::max(1, int(std::ceil(3.0 * sigma)));
  const int n = 2 * k.radius + 1;
  std::vector<double> g(n), d1(n), d2(n);
  double sg = 0;
  for (int t = -k.radius; t <= k.radius; ++t) sg += g[t + k.radius] = std::exp(-t * t / (2 * sigma * sigma));
  double m1 = 0, mean2 = 0;
  for (int t = -k.radius; t <= k.radius; ++t) {
    const double w = g[t + k.radius] / sg;
    g[t + k.radius] = w;
    d1[t + k.radius] = t * w;
    m1 += t * t * w;
    d2[t + k.radius] = (t * t - sigma * sigma) * w;
    mean2 += d2[t + k.radius];
  }
  double m2 = 0;
  for (int t = -k.radius; t <= k.radius; ++t) {
    d2[t + k.radius] -= mean2 / n;
    m2 += t * t * d2[t + k.radius];
  }
  for (int i = 0; i < n; ++i) {
    k.g.push_back(float(g[i]));
    k.d1.push_back(float(d1[i] / m1));        // sum t * d1 = 1
    k.d2.push_back(float(2.0 * d2[i] / m2));  // sum t^2 * d2 = 2, sum d2 = 0
  }
  return k;
}

// Eigenvalues of a symmetric 3x3 matrix (trigonometric method), sorted by |lambda| ascending.
void sortedEigen(double a11, double a22, double a33, double a12, double a13, double a23, double out[3]) {
  const double p1 = a12 * a12 + a13 * a13 + a23 * a23;
  const double q = (a11 + a22 + a33) / 3.0;
  const double b11 = a11 - q, b22 = a22 - q, b33 = a33 - q;
  const double p2 = b11 * b11 + b22 * b22 + b33 * b33 + 2.0 * p1;
  double e[3];
  if (p2 <= 1e-30) {
    e[0] = e[1] = e[2] = q;
  } else {
    const double p = std::sqrt(p2 / 6.0), ip = 1.0 / p;
    const double c11 = b11 * ip, c22 = b22 * ip, c33 = b33 * ip;
    const double c12 = a12 * ip, c13 = a13 * ip, c23 = a23 * ip;
    const double det = c11 * (c22 * c33 - c23 * c23) - c12 * (c12 * c33 - c23 * c13) + c13 * (c12 * c23 - c22 * c13);
    const double r = std::clamp(det * 0.5, -1.0, 1.0);
    const double phi = std::acos(r) / 3.0;
    e[0] = q + 2.0 * p * std::cos(phi);
    e[2] = q + 2.0 * p * std::cos(phi + 2.0943951023931953);
    e[1] = 3.0 * q - e[0] - e[2];
  }
  if (std::abs(e[0]) > std::abs(e[1])) std::swap(e[0], e[1]);
  if (std::abs(e[1]) > std::abs(e[2])) std::swap(e[1], e[2]);
  if (std::abs(e[0]) > std::abs(e[1])) std::swap(e[0], e[1]);
  out[0] = e[0];
  out[1] = e[1];
  out[2] = e[2];
}

struct Scale {
  Kernels k[3];  // per axis (sigma in voxels along that axis)
  glm::dvec3 invSpacing;
  double normalization;  // sigmaMm^2
};

}  // namespace

PriorityField computeVesselness(const Sampler& sampler, const VesselnessParams& params, Progress* progress) {
  MemoryStage stage("vesselness");
  const glm::ivec3 d = sampler.volume().dims();
  const int nx = d.x, ny = d.y, nz = d.z;
  const int64_t slice = int64_t(nx) * ny;
  PriorityField out;
  out.dims = d;
  out.values.assign(size_t(slice) * nz, 0.0f);
  std::vector<float> src(out.values.size());
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) src[(int64_t(k) * ny + j) * nx + i] = sampler.voxelValue(i, j, k);

  const glm::dvec3 spacing = sampler.volume().spacingMm();
  const double minSpacing = std::min({spacing.x, spacing.y, spacing.z});
  std::vector<Scale> scales;
  for (float s : params.sigmasVoxels) {
    if (!(s > 0)) continue;
    Scale sc;
    const double sigmaMm = s * minSpacing;
    for (int a = 0; a < 3; ++a) sc.k[a] = makeKernels(sigmaMm / spacing[a]);
    sc.invSpacing = 1.0 / spacing;
    sc.normalization = sigmaMm * sigmaMm;
    scales.push_back(std::move(sc));
  }
  const double c =
      std::max(1e-20, double(params.cFraction) * (double(sampler.maxValue()) - double(sampler.minValue())));
  const double inv2a2 = 1.0 / (2.0 * params.alpha * params.alpha);
  const double inv2b2 = 1.0 / (2.0 * params.beta * params.beta);
  const double inv2c2 = 1.0 / (2.0 * c * c);

  std::atomic<int64_t> slicesDone{0};
  parallelFor(nz, params.threads, 4, [&](int64_t k0, int64_t k1) {
    // z-smoothed slices (G, D, DD), then y on top: GG, GD, GDD, DG, DD_, DDG; x gives Hessians.
    std::vector<float> zg(slice), zd(slice), zdd(slice);
    std::vector<float> gg(slice), gd(slice), gdd(slice), dg(slice), dd(slice), ddg(slice);
    std::vector<float> padded, hess(6 * size_t(nx));
    int maxRadius = 0;
    for (const Scale& sc : scales) maxRadius = std::max(maxRadius, sc.k[0].radius);
    padded.resize(6 * size_t(nx + 2 * maxRadius));
    for (int k = int(k0); k < k1; ++k) {
      float* best = out.values.data() + int64_t(k) * slice;
      for (const Scale& sc : scales) {
        const Kernels &kx = sc.k[0], &ky = sc.k[1], &kz = sc.k[2];
        std::fill(zg.begin(), zg.end(), 0.0f);
        std::fill(zd.begin(), zd.end(), 0.0f);
        std::fill(zdd.begin(), zdd.end(), 0.0f);
        for (int t = -kz.radius; t <= kz.radius; ++t) {
          const float* s = src.data() + int64_t(std::clamp(k + t, 0, nz - 1)) * slice;
          const float w0 = kz.g[t + kz.radius], w1 = kz.d1[t + kz.radius], w2 = kz.d2[t + kz.radius];
          float* __restrict a = zg.data();
          float* __restrict b = zd.data();
          float* __restrict c2 = zdd.data();
          for (int64_t v = 0; v < slice; ++v) {
            a[v] += w0 * s[v];
            b[v] += w1 * s[v];
            c2[v] += w2 * s[v];
          }
        }
        for (auto* b : {&gg, &gd, &gdd, &dg, &dd, &ddg}) std::fill(b->begin(), b->end(), 0.0f);
        for (int j = 0; j < ny; ++j) {
          float* __restrict rgg = gg.data() + int64_t(j) * nx;
          float* __restrict rgd = gd.data() + int64_t(j) * nx;
          float* __restrict rgdd = gdd.data() + int64_t(j) * nx;
          float* __restrict rdg = dg.data() + int64_t(j) * nx;
          float* __restrict rdd = dd.data() + int64_t(j) * nx;
          float* __restrict rddg = ddg.data() + int64_t(j) * nx;
          for (int t = -ky.radius; t <= ky.radius; ++t) {
            const int64_t row = int64_t(std::clamp(j + t, 0, ny - 1)) * nx;
            const float w0 = ky.g[t + ky.radius], w1 = ky.d1[t + ky.radius], w2 = ky.d2[t + ky.radius];
            const float* __restrict sg = zg.data() + row;
            const float* __restrict sd = zd.data() + row;
            const float* __restrict sdd = zdd.data() + row;
            for (int i = 0; i < nx; ++i) {
              rgg[i] += w0 * sg[i];
              rgd[i] += w1 * sg[i];
              rgdd[i] += w2 * sg[i];
              rdg[i] += w0 * sd[i];
              rdd[i] += w1 * sd[i];
              rddg[i] += w0 * sdd[i];
            }
          }
        }
        const double sxx = sc.normalization * sc.invSpacing.x * sc.invSpacing.x;
        const double syy = sc.normalization * sc.invSpacing.y * sc.invSpacing.y;
        const double szz = sc.normalization * sc.invSpacing.z * sc.invSpacing.z;
        const double sxy = sc.normalization * sc.invSpacing.x * sc.invSpacing.y;
        const double sxz = sc.normalization * sc.invSpacing.x * sc.invSpacing.z;
        const double syz = sc.normalization * sc.invSpacing.y * sc.invSpacing.z;
        for (int j = 0; j < ny; ++j) {
          const int64_t row = int64_t(j) * nx;
          const int r = kx.radius, w = nx + 2 * r;
          const float* srcRows[6] = {gg.data() + row, gd.data() + row, gdd.data() + row,
                                     dg.data() + row, dd.data() + row, ddg.data() + row};
          for (int c = 0; c < 6; ++c) {  // rows padded by replication: no clamps in the taps
            float* pr = padded.data() + c * int64_t(w);
            for (int i = -r; i < nx + r; ++i) pr[i + r] = srcRows[c][std::clamp(i, 0, nx - 1)];
          }
          std::fill(hess.begin(), hess.end(), 0.0f);
          // Hxx = d2(gg), Hxy = d1(gd), Hyy = g(gdd), Hxz = d1(dg), Hyz = g(dd), Hzz = g(ddg).
          const int kernelOf[6] = {2, 1, 0, 1, 0, 0};
          for (int c = 0; c < 6; ++c) {
            const float* kern = kernelOf[c] == 0 ? kx.g.data() : kernelOf[c] == 1 ? kx.d1.data() : kx.d2.data();
            float* __restrict h = hess.data() + c * int64_t(nx);
            const float* __restrict pr = padded.data() + c * int64_t(w);
            for (int t = 0; t <= 2 * r; ++t) {
              const float wt = kern[t];
              for (int i = 0; i < nx; ++i) h[i] += wt * pr[i + t];
            }
          }
          for (int i = 0; i < nx; ++i) {
            const float hxx = hess[i], hxy = hess[nx + i], hyy = hess[2 * nx + i];
            const float hxz = hess[3 * nx + i], hyz = hess[4 * nx + i], hzz = hess[5 * nx + i];
            const double axx = hxx * sxx, ayy = hyy * syy, azz = hzz * szz;
            if (axx + ayy + azz >= 0) continue;  // a bright tube has two strongly negative lambdas
            double l[3];
            sortedEigen(axx, ayy, azz, hxy * sxy, hxz * sxz, hyz * syz, l);
            if (l[1] >= 0 || l[2] >= 0) continue;
            const double ra2 = (l[1] * l[1]) / (l[2] * l[2]);
            const double rb2 = (l[0] * l[0]) / std::abs(l[1] * l[2]);
            const double s2 = l[0] * l[0] + l[1] * l[1] + l[2] * l[2];
            const double v = (1.0 - std::exp(-ra2 * inv2a2)) * std::exp(-rb2 * inv2b2) * (1.0 - std::exp(-s2 * inv2c2));
            best[row + i] = std::max(best[row + i], float(v));
          }
        }
      }
      reportProgress(progress, double(++slicesDone) / nz);
    }
  });
  float maxV = 0;
  for (float v : out.values) maxV = std::max(maxV, v);
  if (maxV > 0) {
    const float inv = 1.0f / maxV;
    for (float& v : out.values) v = std::min(1.0f, v * inv);
  }
  return out;
}

}  // namespace seed
