// The free-disk leapfrog eight disks at a time with AVX-512, for the variants
// without held degrees of freedom or applied loads (with or without energy):
// the scalar loop spent ~70 instructions a disk, this ~15. Eight 64-byte
// DiskKin records are one 8 x 8 block of doubles: transposed into a register
// per field, advanced, transposed back. Same operations in the same order as
// the scalar advance<I> (core/integrator.cpp), multiply-adds written out as
// the FMAs the compiler makes of the scalar code.
#pragma once

#if defined(__AVX512F__)
// GCC 12's AVX-512 intrinsics pass an "undefined" register to their masked
// builtins and then warn that it is uninitialised (a known false positive);
// the warnings are located in the intrinsics header, so it is included here,
// first, inside the suppression.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>

#include <cstddef>

#include "core/disks.hpp"

namespace grainlab::avx512 {

// Rows to columns of an 8 x 8 block of doubles (its own inverse). Every
// shuffle takes its lanes by an immediate and writes a register of its own
// (the two-source permutes by an index register overwrite a source, so each
// input used twice cost a copy: 15 register moves per block).
inline void transpose8(__m512d r[8]) {
    // t[2k], t[2k+1]: the even and odd columns of rows 2k, 2k+1, paired in each 128-bit lane.
    __m512d t[8], u[8];
    for (int k = 0; k < 4; ++k) {
        t[2 * k] = _mm512_unpacklo_pd(r[2 * k], r[2 * k + 1]);
        t[2 * k + 1] = _mm512_unpackhi_pd(r[2 * k], r[2 * k + 1]);
    }
    // Lanes (0, 2) and (1, 3) of rows 0-3 and 4-7: u[0] = columns 0|4 of rows
    // 0-3 (by row pairs: c0 r01, c4 r01, c0 r23, c4 r23), u[1] = 2|6, u[2] = 1|5, u[3] = 3|7.
    constexpr int kLanes02 = 0x88, kLanes13 = 0xdd;   // (0, 2 | 0, 2) and (1, 3 | 1, 3)
    for (int h = 0; h < 2; ++h) {
        u[4 * h + 0] = _mm512_shuffle_f64x2(t[4 * h + 0], t[4 * h + 2], kLanes02);
        u[4 * h + 1] = _mm512_shuffle_f64x2(t[4 * h + 0], t[4 * h + 2], kLanes13);
        u[4 * h + 2] = _mm512_shuffle_f64x2(t[4 * h + 1], t[4 * h + 3], kLanes02);
        u[4 * h + 3] = _mm512_shuffle_f64x2(t[4 * h + 1], t[4 * h + 3], kLanes13);
    }
    r[0] = _mm512_shuffle_f64x2(u[0], u[4], kLanes02);
    r[4] = _mm512_shuffle_f64x2(u[0], u[4], kLanes13);
    r[2] = _mm512_shuffle_f64x2(u[1], u[5], kLanes02);
    r[6] = _mm512_shuffle_f64x2(u[1], u[5], kLanes13);
    r[1] = _mm512_shuffle_f64x2(u[2], u[6], kLanes02);
    r[5] = _mm512_shuffle_f64x2(u[2], u[6], kLanes13);
    r[3] = _mm512_shuffle_f64x2(u[3], u[7], kLanes02);
    r[7] = _mm512_shuffle_f64x2(u[3], u[7], kLanes13);
}

inline __m512d pick(__m512d a, __m512i index, __m512d b) { return _mm512_permutex2var_pd(a, index, b); }
inline __m512i lanes(long e7, long e6, long e5, long e4, long e3, long e2, long e1, long e0) {
    return _mm512_set_epi64(e7, e6, e5, e4, e3, e2, e1, e0);
}
// Elements 0, 2, ..., 14 and 1, 3, ..., 15 of the pair (a, b).
inline __m512d evens(__m512d a, __m512d b) { return pick(a, lanes(14, 12, 10, 8, 6, 4, 2, 0), b); }
inline __m512d odds(__m512d a, __m512d b) { return pick(a, lanes(15, 13, 11, 9, 7, 5, 3, 1), b); }
// a0 b0 a1 b1 a2 b2 a3 b3, and the same of lanes 4-7.
inline __m512d zip_low(__m512d a, __m512d b) { return pick(a, lanes(11, 3, 10, 2, 9, 1, 8, 0), b); }
inline __m512d zip_high(__m512d a, __m512d b) { return pick(a, lanes(15, 7, 14, 6, 13, 5, 12, 4), b); }

// fx, fy, t of the eight Loads at l (24 doubles).
inline void split_loads(const double* l, __m512d& fx, __m512d& fy, __m512d& t) {
    const __m512d l0 = _mm512_loadu_pd(l), l1 = _mm512_loadu_pd(l + 8), l2 = _mm512_loadu_pd(l + 16);
    fx = pick(pick(l0, lanes(0, 0, 15, 12, 9, 6, 3, 0), l1), lanes(13, 10, 5, 4, 3, 2, 1, 0), l2);
    fy = pick(pick(l0, lanes(0, 0, 0, 13, 10, 7, 4, 1), l1), lanes(14, 11, 8, 4, 3, 2, 1, 0), l2);
    t = pick(pick(l0, lanes(0, 0, 0, 14, 11, 8, 5, 2), l1), lanes(15, 12, 9, 4, 3, 2, 1, 0), l2);
}

// x and y of eight consecutive Vec2 at v, and back.
inline void split_vec2(const Vec2* v, __m512d& x, __m512d& y) {
    const __m512d a = _mm512_loadu_pd(&v[0].x), b = _mm512_loadu_pd(&v[4].x);
    x = evens(a, b);
    y = odds(a, b);
}
inline void store_vec2(Vec2* v, __m512d x, __m512d y) {
    _mm512_storeu_pd(&v[0].x, zip_low(x, y));
    _mm512_storeu_pd(&v[4].x, zip_high(x, y));
}

// sign(v) in {-1, 0, 1} per lane.
inline __m512d sign(__m512d v) {
    const __m512d zero = _mm512_setzero_pd();
    const __mmask8 pos = _mm512_cmp_pd_mask(v, zero, _CMP_GT_OQ), neg = _mm512_cmp_pd_mask(v, zero, _CMP_LT_OQ);
    return _mm512_mask_blend_pd(neg, _mm512_mask_blend_pd(pos, zero, _mm512_set1_pd(1.0)), _mm512_set1_pd(-1.0));
}

struct Block {
    double max_d2 = 0.0, poison = 0.0;
    // Energy terms (with Energy), as the scalar loop's Sums: kinetic, gravity
    // potential, local damping's work. Summed in eight lanes, so they differ
    // from the scalar loop's sums in round-off (they enter no state).
    double ke = 0.0, pe = 0.0, damp = 0.0;
};

// Advances free disks [begin, begin + 8 n). Damping, gravity and the energy
// bookkeeping as the flags say.
template <bool Damping, bool Gravity, bool Energy>
Block advance_disks(DiskKin* __restrict kin, Load* __restrict load, const Vec2* __restrict ref,
                    double* __restrict angle, const double* __restrict inv_mass,
                    const double* __restrict inv_inertia, std::size_t begin, std::size_t n, Vec2 gravity,
                    double alpha, double dt_velocity, double dt) {
    const __m512d hv = _mm512_set1_pd(dt_velocity), hx = _mm512_set1_pd(dt);
    const __m512d neg_alpha = _mm512_set1_pd(-alpha);
    const __m512d gx = _mm512_set1_pd(gravity.x), gy = _mm512_set1_pd(gravity.y);
    const __m512d zero = _mm512_setzero_pd();
    __m512d max_d2 = zero, poison = zero, ke = zero, pe = zero, damp = zero;
    for (std::size_t b = 0; b < n; ++b) {
        const std::size_t k = begin + 8 * b;
        // The arrays the contact stage does not touch, well ahead (past the
        // range too: the next range is usually next): at 1M disks their loads
        // waited on memory for over a third of the loop's samples. A hint only.
        constexpr std::size_t kAhead = 64;
        __builtin_prefetch(ref + k + kAhead, 0);
        __builtin_prefetch(ref + k + kAhead + 4, 0);
        __builtin_prefetch(angle + k + kAhead, 1);
        __builtin_prefetch(inv_mass + k + kAhead, 0);
        __builtin_prefetch(inv_inertia + k + kAhead, 0);
        double* rows = &kin[k].x;
        __m512d r[8];
        for (int q = 0; q < 8; ++q) r[q] = _mm512_load_pd(rows + 8 * q);
        transpose8(r);   // r[0..7] = x, y, vx, vy, w, r, m, (mat, fixity)
        double* l = &load[k].fx;
        __m512d fx, fy, ft;
        split_loads(l, fx, fy, ft);   // Load is {fx, fy, t}: 24 doubles for 8 disks
        _mm512_storeu_pd(l, zero);
        _mm512_storeu_pd(l + 8, zero);
        _mm512_storeu_pd(l + 16, zero);
        if constexpr (Gravity) {
            fx = _mm512_fmadd_pd(r[6], gx, fx);
            fy = _mm512_fmadd_pd(r[6], gy, fy);
            if constexpr (Energy)   // pe -= m (g . x), before the move
                pe = _mm512_fnmadd_pd(r[6], _mm512_fmadd_pd(gx, r[0], _mm512_mul_pd(gy, r[1])), pe);
        }
        __m512d dfx = zero, dfy = zero, dft = zero;
        if constexpr (Damping) {
            dfx = _mm512_mul_pd(_mm512_mul_pd(neg_alpha, _mm512_abs_pd(fx)), sign(r[2]));
            dfy = _mm512_mul_pd(_mm512_mul_pd(neg_alpha, _mm512_abs_pd(fy)), sign(r[3]));
            dft = _mm512_mul_pd(_mm512_mul_pd(neg_alpha, _mm512_abs_pd(ft)), sign(r[4]));
        }
        const __m512d im = _mm512_loadu_pd(inv_mass + k), ii = _mm512_loadu_pd(inv_inertia + k);
        const __m512d vx = r[2], vy = r[3], w = r[4];
        r[2] = _mm512_fmadd_pd(_mm512_mul_pd(_mm512_add_pd(fx, dfx), im), hv, r[2]);
        r[3] = _mm512_fmadd_pd(_mm512_mul_pd(_mm512_add_pd(fy, dfy), im), hv, r[3]);
        r[4] = _mm512_fmadd_pd(_mm512_mul_pd(_mm512_add_pd(ft, dft), ii), hv, r[4]);
        if constexpr (Energy) {
            // ke += (m (vx nvx + vy nvy) + I w nw) / 2, I = 1 / inv_inertia as in the scalar loop.
            const __m512d lin = _mm512_fmadd_pd(vx, r[2], _mm512_mul_pd(vy, r[3]));
            const __m512d rot = _mm512_div_pd(_mm512_mul_pd(w, r[4]), ii);
            ke = _mm512_fmadd_pd(_mm512_set1_pd(0.5), _mm512_fmadd_pd(r[6], lin, rot), ke);
            if constexpr (Damping) {
                // damp -= hv (dfx (vx + nvx) + dfy (vy + nvy) + dft (w + nw)) / 2
                const __m512d p = _mm512_fmadd_pd(
                    dfx, _mm512_add_pd(vx, r[2]),
                    _mm512_fmadd_pd(dfy, _mm512_add_pd(vy, r[3]), _mm512_mul_pd(dft, _mm512_add_pd(w, r[4]))));
                damp = _mm512_fnmadd_pd(_mm512_mul_pd(_mm512_set1_pd(0.5), hv), p, damp);
            }
        }
        r[0] = _mm512_fmadd_pd(r[2], hx, r[0]);
        r[1] = _mm512_fmadd_pd(r[3], hx, r[1]);
        _mm512_storeu_pd(angle + k, _mm512_fmadd_pd(r[4], hx, _mm512_loadu_pd(angle + k)));
        __m512d refx, refy;
        split_vec2(ref + k, refx, refy);
        const __m512d ex = _mm512_sub_pd(r[0], refx), ey = _mm512_sub_pd(r[1], refy);
        const __m512d e2 = _mm512_fmadd_pd(ex, ex, _mm512_mul_pd(ey, ey));
        max_d2 = _mm512_max_pd(max_d2, e2);
        poison = _mm512_add_pd(poison, _mm512_mul_pd(zero, _mm512_add_pd(e2, r[4])));
        transpose8(r);
        for (int q = 0; q < 8; ++q) _mm512_store_pd(rows + 8 * q, r[q]);
    }
    Block out{_mm512_reduce_max_pd(max_d2), _mm512_reduce_add_pd(poison)};
    if constexpr (Energy) {
        out.ke = _mm512_reduce_add_pd(ke);
        out.pe = _mm512_reduce_add_pd(pe);
        out.damp = _mm512_reduce_add_pd(damp);
    }
    return out;
}

}  // namespace grainlab::avx512
#pragma GCC diagnostic pop
#endif
