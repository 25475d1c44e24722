#include "pair_timing.hpp"

#include <algorithm>
#include <cstddef>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

namespace granfd {

EarliestCollision earliest_collision_portable(const Disk* disks, std::size_t p, const std::uint32_t* candidates,
                                              std::size_t n, double now, double box) {
  const Disk& a = disks[p];
  const double L = box;
  const double h = now - a.t;  // positions are advanced lazily
  const double x = a.x + a.vx * h, y = a.y + a.vy * h;
  EarliestCollision best;
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t q = candidates[k];
    const Disk& b = disks[q];
    const double hb = now - b.t;
    const double rx = nearest(b.x + b.vx * hb - x, L), ry = nearest(b.y + b.vy * hb - y, L);
    const double ux = b.vx - a.vx, uy = b.vy - a.vy;
    const double s = a.radius + b.radius;
    const double approach = rx * ux + ry * uy;  // r·u, < 0 when approaching
    const double gap = rx * rx + ry * ry - s * s;
    const double u2 = ux * ux + uy * uy;
    const double disc = approach * approach - u2 * gap;
    // Whether the pair can meet before the first of the two next kicks (a collision after the
    // partner's kick is not stored, as that kick re-predicts it; one after p's own is not
    // scheduled), without the square root: with f(t) = u²t² + 2(r·u)t + gap and f(0) = gap > 0,
    // the first root is before H if f(H) ≤ 0 or if the minimum of f, at −(r·u)/u², is.
    const double H = std::min(b.kick_time, a.kick_time) - now;
    const double u2H = u2 * H;
    const bool soon = ((u2H + (approach + approach)) * H + gap <= 0) | (-approach <= u2H);
    const bool meets = (approach < 0) & ((gap <= 0) | ((disc > 0) & soon));
    if (!meets) continue;  // mostly: the square root and the division skipped (as by four in AVX2)
    // The stable root of u²t² + 2(r·u)t + gap = 0. It is ≤ 0 for a pair overlapping by round-off
    // and approaching, which then collides now.
    const double root = gap / (-approach + std::sqrt(disc > 0 ? disc : 0.0));
    const double t = now + (root > 0 ? root : 0.0);
    const double horizon = q == p ? -INFINITY : b.kick_time;
    const double t_k = t <= horizon ? t : INFINITY;
    best.k = t_k < best.time ? k : best.k;
    best.time = t_k < best.time ? t_k : best.time;
  }
  return best;
}

#if defined(__x86_64__) && defined(__GNUC__)
namespace {
// nearest() on four separations.
__attribute__((target("avx2"))) inline __m256d nearest_image(__m256d r, __m256d box, __m256d half_box,
                                                             __m256d minus_half_box) {
  r = _mm256_blendv_pd(r, _mm256_sub_pd(r, box), _mm256_cmp_pd(r, half_box, _CMP_GT_OQ));
  return _mm256_blendv_pd(r, _mm256_add_pd(r, box), _mm256_cmp_pd(r, minus_half_box, _CMP_LT_OQ));
}
// Fields f and f + 1 of four records d0..d3: loaded as (d0, d2) and (d1, d3) halves and unpacked.
__attribute__((target("avx2"))) inline void fields(const double* d0, const double* d1, const double* d2,
                                                   const double* d3, std::size_t f, __m256d& first,
                                                   __m256d& second) {
  const __m256d even = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(d0 + f)), _mm_loadu_pd(d2 + f), 1);
  const __m256d odd = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(d1 + f)), _mm_loadu_pd(d3 + f), 1);
  first = _mm256_unpacklo_pd(even, odd);
  second = _mm256_unpackhi_pd(even, odd);
}
// The least of four values, in every lane.
__attribute__((target("avx2"))) inline __m256d all_lanes_min(__m256d v) {
  v = _mm256_min_pd(v, _mm256_permute_pd(v, 0b0101));
  return _mm256_min_pd(v, _mm256_permute2f128_pd(v, v, 1));
}
}  // namespace

// The same arithmetic as earliest_collision_portable, four candidates at a time: each pair of fields of
// four disk records is loaded as two 256-bit halves and unpacked, two instructions for four
// values (a 4 × 4 transpose).
__attribute__((target("avx2"))) EarliestCollision earliest_collision_avx2(const Disk* disks, std::size_t p,
                                                                           const std::uint32_t* candidates,
                                                                           std::size_t n, double now_scalar,
                                                                           double box_side) {
  static_assert(offsetof(Disk, vx) == 16 && offsetof(Disk, t) == 32 && offsetof(Disk, radius) == 48);
  const Disk& a = disks[p];
  const double L = box_side;
  const double h = now_scalar - a.t;
  const __m256d now = _mm256_set1_pd(now_scalar), box = _mm256_set1_pd(L), half_box = _mm256_set1_pd(0.5 * L);
  const __m256d minus_half_box = _mm256_set1_pd(-0.5 * L), zero = _mm256_setzero_pd(), minus_zero = _mm256_set1_pd(-0.0);
  const __m256d infinity = _mm256_set1_pd(INFINITY), minus_infinity = _mm256_set1_pd(-INFINITY);
  const __m256d x = _mm256_set1_pd(a.x + a.vx * h), y = _mm256_set1_pd(a.y + a.vy * h);
  const __m256d vx_a = _mm256_set1_pd(a.vx), vy_a = _mm256_set1_pd(a.vy), r_a = _mm256_set1_pd(a.radius);
  const __m256d kick_a = _mm256_set1_pd(a.kick_time);
  const __m128i self = _mm_set1_epi32(static_cast<int>(p));
  const double* base = &disks->x;
  __m256d best_time = infinity, best_k = zero, k_of_lane = _mm256_setr_pd(0, 1, 2, 3);
  const __m256d four = _mm256_set1_pd(4.0);
  for (std::size_t k = 0; k < n; k += 4) {
    const __m128i q = _mm_loadu_si128(reinterpret_cast<const __m128i*>(candidates + k));
    const double* d0 = base + 8 * static_cast<std::size_t>(candidates[k]);
    const double* d1 = base + 8 * static_cast<std::size_t>(candidates[k + 1]);
    const double* d2 = base + 8 * static_cast<std::size_t>(candidates[k + 2]);
    const double* d3 = base + 8 * static_cast<std::size_t>(candidates[k + 3]);
    __m256d bx, by, bvx, bvy, bt, kick, r_b, unused;
    fields(d0, d1, d2, d3, 0, bx, by);
    fields(d0, d1, d2, d3, 2, bvx, bvy);
    fields(d0, d1, d2, d3, 4, bt, kick);
    fields(d0, d1, d2, d3, 6, r_b, unused);
    const __m256d hb = _mm256_sub_pd(now, bt);
    const __m256d rx = nearest_image(_mm256_sub_pd(_mm256_add_pd(bx, _mm256_mul_pd(bvx, hb)), x), box, half_box, minus_half_box);
    const __m256d ry = nearest_image(_mm256_sub_pd(_mm256_add_pd(by, _mm256_mul_pd(bvy, hb)), y), box, half_box, minus_half_box);
    const __m256d ux = _mm256_sub_pd(bvx, vx_a), uy = _mm256_sub_pd(bvy, vy_a);
    const __m256d s = _mm256_add_pd(r_a, r_b);
    const __m256d approach = _mm256_add_pd(_mm256_mul_pd(rx, ux), _mm256_mul_pd(ry, uy));
    const __m256d gap = _mm256_sub_pd(_mm256_add_pd(_mm256_mul_pd(rx, rx), _mm256_mul_pd(ry, ry)), _mm256_mul_pd(s, s));
    const __m256d u2 = _mm256_add_pd(_mm256_mul_pd(ux, ux), _mm256_mul_pd(uy, uy));
    const __m256d disc = _mm256_sub_pd(_mm256_mul_pd(approach, approach), _mm256_mul_pd(u2, gap));
    const __m256d disc_positive = _mm256_cmp_pd(disc, zero, _CMP_GT_OQ);
    const __m256d H = _mm256_sub_pd(_mm256_min_pd(kick, kick_a), now);
    const __m256d u2H = _mm256_mul_pd(u2, H);
    const __m256d f_H = _mm256_add_pd(_mm256_mul_pd(_mm256_add_pd(u2H, _mm256_add_pd(approach, approach)), H), gap);
    const __m256d soon = _mm256_or_pd(_mm256_cmp_pd(f_H, zero, _CMP_LE_OQ),
                                      _mm256_cmp_pd(_mm256_xor_pd(approach, minus_zero), u2H, _CMP_LE_OQ));
    const __m256d meets = _mm256_and_pd(
        _mm256_cmp_pd(approach, zero, _CMP_LT_OQ),
        _mm256_or_pd(_mm256_cmp_pd(gap, zero, _CMP_LE_OQ), _mm256_and_pd(disc_positive, soon)));
    if (_mm256_movemask_pd(meets) == 0) {  // mostly: the square root and the division skipped
      k_of_lane = _mm256_add_pd(k_of_lane, four);
      continue;
    }
    const __m256d root = _mm256_div_pd(
        gap, _mm256_add_pd(_mm256_xor_pd(approach, minus_zero), _mm256_sqrt_pd(_mm256_and_pd(disc, disc_positive))));
    const __m256d t = _mm256_add_pd(now, _mm256_and_pd(root, _mm256_cmp_pd(root, zero, _CMP_GT_OQ)));
    const __m256d is_self = _mm256_castsi256_pd(_mm256_cvtepi32_epi64(_mm_cmpeq_epi32(q, self)));
    const __m256d horizon = _mm256_blendv_pd(kick, minus_infinity, is_self);
    const __m256d valid = _mm256_and_pd(meets, _mm256_cmp_pd(t, horizon, _CMP_LE_OQ));
    const __m256d t_k = _mm256_blendv_pd(infinity, t, valid);
    const __m256d earlier = _mm256_cmp_pd(t_k, best_time, _CMP_LT_OQ);
    best_time = _mm256_blendv_pd(best_time, t_k, earlier);
    best_k = _mm256_blendv_pd(best_k, k_of_lane, earlier);
    k_of_lane = _mm256_add_pd(k_of_lane, four);
  }
  // Lane l holds the first earliest of candidates l, l + 4, …: the earliest of the lanes, and
  // the first of equal times, by two rounds of lane swaps (no branches).
  const __m256d earliest = all_lanes_min(best_time);
  const __m256d first = all_lanes_min(_mm256_blendv_pd(infinity, best_k, _mm256_cmp_pd(best_time, earliest, _CMP_EQ_OQ)));
  return {_mm256_cvtsd_f64(earliest), static_cast<std::size_t>(_mm256_cvtsd_f64(first))};
}
#else
EarliestCollision earliest_collision_avx2(const Disk* disks, std::size_t p, const std::uint32_t* candidates,
                                          std::size_t n, double now, double box) {
  return earliest_collision_portable(disks, p, candidates, n, now, box);
}
#endif


}  // namespace granfd
