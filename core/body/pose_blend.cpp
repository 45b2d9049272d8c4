#include "core/body/pose_blend.h"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define S4D_POSE_BLEND_AVX2 1
#endif

namespace s4d {
namespace {

constexpr int kS = kPoseFeatureStride;

void genericKernel(const double* p, Eigen::Index rows, const double* f, int frames, double* out) {
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const Eigen::Map<const RowMajor> P(p, rows, kS);
  const Eigen::Map<const RowMajor> F(f, frames, kS);
  Eigen::Map<Eigen::MatrixXd>(out, rows, frames).noalias() = P * F.transpose();
}

#ifdef S4D_POSE_BLEND_AVX2
__attribute__((target("avx2,fma"))) inline double hsum(__m256d v) {
  const __m128d lo = _mm256_castpd256_pd128(v), hi = _mm256_extractf128_pd(v, 1);
  const __m128d s = _mm_add_pd(lo, hi);
  return _mm_cvtsd_f64(_mm_add_sd(s, _mm_unpackhi_pd(s, s)));
}

// Two posedirs rows against four frames at a time: eight accumulators, six loads per eight
// fused multiply-adds; the feature block of a batch stays in cache.
__attribute__((target("avx2,fma"))) void avx2Kernel(const double* p, Eigen::Index rows,
                                                    const double* f, int frames, double* out) {
  Eigen::Index r = 0;
  for (; r + 2 <= rows; r += 2) {
    const double* p0 = p + r * kS;
    const double* p1 = p0 + kS;
    int k = 0;
    for (; k + 4 <= frames; k += 4) {
      const double* f0 = f + k * kS;
      __m256d a[8];
      for (auto& x : a) x = _mm256_setzero_pd();
      for (int i = 0; i < kS; i += 4) {
        const __m256d x0 = _mm256_loadu_pd(p0 + i), x1 = _mm256_loadu_pd(p1 + i);
        for (int q = 0; q < 4; ++q) {
          const __m256d y = _mm256_loadu_pd(f0 + q * kS + i);
          a[q] = _mm256_fmadd_pd(x0, y, a[q]);
          a[4 + q] = _mm256_fmadd_pd(x1, y, a[4 + q]);
        }
      }
      for (int q = 0; q < 4; ++q) {
        out[(k + q) * rows + r] = hsum(a[q]);
        out[(k + q) * rows + r + 1] = hsum(a[4 + q]);
      }
    }
    for (; k < frames; ++k) {
      const double* fk = f + k * kS;
      __m256d a0 = _mm256_setzero_pd(), a1 = _mm256_setzero_pd();
      for (int i = 0; i < kS; i += 4) {
        const __m256d y = _mm256_loadu_pd(fk + i);
        a0 = _mm256_fmadd_pd(_mm256_loadu_pd(p0 + i), y, a0);
        a1 = _mm256_fmadd_pd(_mm256_loadu_pd(p1 + i), y, a1);
      }
      out[k * rows + r] = hsum(a0);
      out[k * rows + r + 1] = hsum(a1);
    }
  }
  for (; r < rows; ++r)
    for (int k = 0; k < frames; ++k) {
      __m256d a0 = _mm256_setzero_pd();
      for (int i = 0; i < kS; i += 4)
        a0 = _mm256_fmadd_pd(_mm256_loadu_pd(p + r * kS + i), _mm256_loadu_pd(f + k * kS + i), a0);
      out[k * rows + r] = hsum(a0);
    }
}
#endif

}  // namespace

bool poseBlendHasSimd() {
#ifdef S4D_POSE_BLEND_AVX2
  static const bool has = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return has;
#else
  return false;
#endif
}

void poseBlendOffsets(const double* posedirs, Eigen::Index rows, const double* features, int frames,
                      double* out, bool allowSimd) {
#ifdef S4D_POSE_BLEND_AVX2
  if (allowSimd && poseBlendHasSimd()) return avx2Kernel(posedirs, rows, features, frames, out);
#endif
  genericKernel(posedirs, rows, features, frames, out);
}

}  // namespace s4d
