// The clump leapfrog eight binary clumps at a time with AVX-512, for the
// variants without held degrees of freedom or applied loads. The one-clump
// loop (core/integrator.cpp) spent ~90 cycles a clump gathering two members,
// advancing the body and placing the members back, one dependent chain after
// another. Scene::sort_by_cell puts each clump's members in consecutive rows
// and the clumps in row order, so eight binary clumps are sixteen consecutive
// member rows: two 8 x 8 blocks of DiskKin, transposed as the free disks'
// (core/integrator_avx512.hpp), members 0 in the even rows, 1 in the odd.
// Same operations in the same order as the one-clump loop, its multiply-adds
// written out as the FMAs GCC makes of it: the state is bit for bit the
// same (tests/core/test_clump_integrator.cpp checks every variant).
#pragma once

#include "core/integrator_avx512.hpp"   // first: the intrinsics inside its warning suppression

#if defined(__AVX512F__)
#include <cstdint>

#include "core/clumps.hpp"

namespace grainlab::avx512 {

// The lane sums the clump blocks carry from block to block (see Block).
struct ClumpLanes {
    __m512d max_d2 = _mm512_setzero_pd(), poison = _mm512_setzero_pd();
    __m512d ke = _mm512_setzero_pd(), pe = _mm512_setzero_pd(), damp = _mm512_setzero_pd();
};

struct ClumpStep {
    Vec2 gravity;
    double alpha, dt_velocity, dt;
};

namespace clump_detail {
// Eight clumps' members are binary and in rows first_row, first_row + 1, ...
inline bool binary_in_consecutive_rows(const std::uint32_t* first, const std::uint32_t* member_row, std::size_t k) {
    const __m512i iota = _mm512_set_epi32(15, 14, 13, 12, 11, 10, 9, 8, 7, 6, 5, 4, 3, 2, 1, 0);
    const std::uint32_t f0 = first[k];
    const __m512i firsts = _mm512_maskz_loadu_epi32(0x1ff, first + k);   // first[k .. k + 8]
    const __m512i want_first = _mm512_add_epi32(_mm512_set1_epi32(int(f0)), _mm512_add_epi32(iota, iota));
    if (_mm512_mask_cmpeq_epi32_mask(0x1ff, firsts, want_first) != 0x1ff) return false;
    const __m512i rows = _mm512_loadu_si512(member_row + f0);
    const __m512i want_rows = _mm512_add_epi32(_mm512_set1_epi32(int(member_row[f0])), iota);
    return _mm512_cmpeq_epi32_mask(rows, want_rows) == 0xffff;
}
}  // namespace clump_detail

// Advances clumps [k, k + 8) if they are binary, their members in consecutive
// rows and every turn small enough for the Taylor rotation (clumps.hpp's
// turned()); otherwise touches nothing and returns false.
template <bool Damping, bool Gravity, bool Energy>
bool advance_binary_clumps(DiskStore& s, ClumpStore& c, std::size_t k, const ClumpStep& step, ClumpLanes& sums) {
    using namespace clump_detail;
    if (!binary_in_consecutive_rows(c.first.data(), c.member_row.data(), k)) return false;
    const __m512d hv = _mm512_set1_pd(step.dt_velocity), hx = _mm512_set1_pd(step.dt);
    const __m512d zero = _mm512_setzero_pd(), one = _mm512_set1_pd(1.0);
    const std::size_t f0 = c.first[k], row = c.member_row[f0];

    // The bodies.
    __m512d px, py, vx, vy, rx, ry;
    split_vec2(&c.pos[k], px, py);
    split_vec2(&c.vel[k], vx, vy);
    split_vec2(&c.rot[k], rx, ry);
    const __m512d w = _mm512_loadu_pd(&c.w[k]), turn = _mm512_loadu_pd(&c.angle[k]);
    const __m512d m = _mm512_loadu_pd(&c.mass[k]), im = _mm512_loadu_pd(&c.inv_mass[k]);
    const __m512d ii = _mm512_loadu_pd(&c.inv_inertia[k]);

    // The members: rows row + 2j (member 0 of clump k + j) and row + 2j + 1.
    double* rows = &s.kin[row].x;
    __m512d a[8], b[8];
    for (int q = 0; q < 8; ++q) a[q] = _mm512_load_pd(rows + 8 * q), b[q] = _mm512_load_pd(rows + 64 + 8 * q);
    transpose8(a);   // a[0..7]: x, y, vx, vy, w, r, m, (mat, fixity) of rows row .. row + 7
    transpose8(b);   // of rows row + 8 .. row + 15
    double* loads = &s.load[row].fx;
    __m512d fxa, fya, ta, fxb, fyb, tb;
    split_loads(loads, fxa, fya, ta);
    split_loads(loads + 24, fxb, fyb, tb);

    // Gather: the members' forces, and their moments about the centroid, in
    // member order onto a zero load, as the one-clump loop.
    const __m512d fx0 = evens(fxa, fxb), fx1 = odds(fxa, fxb), fy0 = evens(fya, fyb), fy1 = odds(fya, fyb);
    const __m512d ax0 = _mm512_sub_pd(evens(a[0], b[0]), px), ay0 = _mm512_sub_pd(evens(a[1], b[1]), py);
    const __m512d ax1 = _mm512_sub_pd(odds(a[0], b[0]), px), ay1 = _mm512_sub_pd(odds(a[1], b[1]), py);
    const __m512d cross0 = _mm512_fmsub_pd(ax0, fy0, _mm512_mul_pd(ay0, fx0));
    const __m512d cross1 = _mm512_fmsub_pd(ax1, fy1, _mm512_mul_pd(ay1, fx1));
    __m512d fx = _mm512_add_pd(_mm512_add_pd(zero, fx0), fx1);
    __m512d fy = _mm512_add_pd(_mm512_add_pd(zero, fy0), fy1);
    const __m512d ft = _mm512_add_pd(_mm512_add_pd(zero, _mm512_add_pd(evens(ta, tb), cross0)),
                                     _mm512_add_pd(odds(ta, tb), cross1));

    // The body's step, as advance<I>.
    if constexpr (Gravity) {
        const __m512d gx = _mm512_set1_pd(step.gravity.x), gy = _mm512_set1_pd(step.gravity.y);
        fx = _mm512_fmadd_pd(m, gx, fx);
        fy = _mm512_fmadd_pd(m, gy, fy);
    }
    __m512d dfx = zero, dfy = zero, dft = zero;
    if constexpr (Damping) {
        const __m512d neg_alpha = _mm512_set1_pd(-step.alpha);
        dfx = _mm512_mul_pd(_mm512_mul_pd(neg_alpha, _mm512_abs_pd(fx)), sign(vx));
        dfy = _mm512_mul_pd(_mm512_mul_pd(neg_alpha, _mm512_abs_pd(fy)), sign(vy));
        dft = _mm512_mul_pd(_mm512_mul_pd(neg_alpha, _mm512_abs_pd(ft)), sign(w));
    }
    const __m512d nvx = _mm512_fmadd_pd(_mm512_mul_pd(_mm512_add_pd(fx, dfx), im), hv, vx);
    const __m512d nvy = _mm512_fmadd_pd(_mm512_mul_pd(_mm512_add_pd(fy, dfy), im), hv, vy);
    const __m512d nw = _mm512_fmadd_pd(_mm512_mul_pd(_mm512_add_pd(ft, dft), ii), hv, w);
    const __m512d npx = _mm512_fmadd_pd(nvx, hx, px), npy = _mm512_fmadd_pd(nvy, hx, py);
    const __m512d nturn = _mm512_fmadd_pd(nw, hx, turn);

    // The rotation turned by nw dt, as turned(): its Taylor series, renormalised.
    const __m512d d = _mm512_mul_pd(nw, hx), d2 = _mm512_mul_pd(d, d);
    const __mmask8 small = _mm512_cmp_pd_mask(d, _mm512_set1_pd(-1e-2), _CMP_GT_OQ) &
                           _mm512_cmp_pd_mask(d, _mm512_set1_pd(1e-2), _CMP_LT_OQ);
    if (small != 0xff) return false;   // nothing stored yet: the one-clump loop takes them
    const __m512d cs = _mm512_fnmadd_pd(
        d2, _mm512_fnmadd_pd(d2, _mm512_sub_pd(_mm512_set1_pd(1.0 / 24.0), _mm512_div_pd(d2, _mm512_set1_pd(720.0))),
                             _mm512_set1_pd(0.5)),
        one);
    const __m512d sn = _mm512_mul_pd(
        d, _mm512_fnmadd_pd(d2,
                            _mm512_fnmadd_pd(d2,
                                             _mm512_sub_pd(_mm512_set1_pd(1.0 / 120.0),
                                                           _mm512_div_pd(d2, _mm512_set1_pd(5040.0))),
                                             _mm512_set1_pd(1.0 / 6.0)),
                            one));
    const __m512d ox = _mm512_fmsub_pd(cs, rx, _mm512_mul_pd(sn, ry));
    const __m512d oy = _mm512_fmadd_pd(sn, rx, _mm512_mul_pd(cs, ry));
    const __m512d renorm =
        _mm512_mul_pd(_mm512_set1_pd(0.5), _mm512_sub_pd(_mm512_set1_pd(3.0), _mm512_fmadd_pd(ox, ox, _mm512_mul_pd(oy, oy))));
    const __m512d nrx = _mm512_mul_pd(renorm, ox), nry = _mm512_mul_pd(renorm, oy);

    if constexpr (Energy) {   // after the last way out: a block not taken books nothing
        if constexpr (Gravity) {
            const __m512d gx = _mm512_set1_pd(step.gravity.x), gy = _mm512_set1_pd(step.gravity.y);
            sums.pe = _mm512_fnmadd_pd(m, _mm512_fmadd_pd(gx, px, _mm512_mul_pd(gy, py)), sums.pe);
        }
        const __m512d lin = _mm512_fmadd_pd(vx, nvx, _mm512_mul_pd(vy, nvy));
        const __m512d spin = _mm512_mul_pd(_mm512_mul_pd(_mm512_loadu_pd(&c.inertia[k]), w), nw);
        sums.ke = _mm512_fmadd_pd(_mm512_set1_pd(0.5), _mm512_fmadd_pd(m, lin, spin), sums.ke);
        if constexpr (Damping) {
            const __m512d p = _mm512_fmadd_pd(
                dfx, _mm512_add_pd(vx, nvx),
                _mm512_fmadd_pd(dfy, _mm512_add_pd(vy, nvy), _mm512_mul_pd(dft, _mm512_add_pd(w, nw))));
            sums.damp = _mm512_fnmadd_pd(_mm512_mul_pd(_mm512_set1_pd(0.5), hv), p, sums.damp);
        }
    }

    // Place the members: x = X + R(angle) offset, v = V + w x (x - X).
    const __m512d o0 = _mm512_loadu_pd(&c.member_offset[f0].x), o1 = _mm512_loadu_pd(&c.member_offset[f0 + 4].x);
    const __m512d o2 = _mm512_loadu_pd(&c.member_offset[f0 + 8].x), o3 = _mm512_loadu_pd(&c.member_offset[f0 + 12].x);
    // Per clump j the offsets are (ox0, oy0, ox1, oy1) at doubles 4j .. 4j + 3.
    const __m512i first_pair = lanes(13, 9, 5, 1, 12, 8, 4, 0), second_pair = lanes(15, 11, 7, 3, 14, 10, 6, 2);
    const __m512i low = lanes(11, 10, 9, 8, 3, 2, 1, 0), high = lanes(15, 14, 13, 12, 7, 6, 5, 4);
    const __m512d e01 = pick(o0, first_pair, o1), e23 = pick(o2, first_pair, o3);
    const __m512d g01 = pick(o0, second_pair, o1), g23 = pick(o2, second_pair, o3);
    const __m512d offx[2] = {pick(e01, low, e23), pick(g01, low, g23)};
    const __m512d offy[2] = {pick(e01, high, e23), pick(g01, high, g23)};
    __m512d mx[2], my[2], mvx[2], mvy[2];
    for (int i = 0; i < 2; ++i) {
        const __m512d armx = _mm512_fmsub_pd(nrx, offx[i], _mm512_mul_pd(nry, offy[i]));
        const __m512d army = _mm512_fmadd_pd(nry, offx[i], _mm512_mul_pd(nrx, offy[i]));
        mx[i] = _mm512_add_pd(npx, armx);
        my[i] = _mm512_add_pd(npy, army);
        mvx[i] = _mm512_fnmadd_pd(nw, army, nvx);
        mvy[i] = _mm512_fmadd_pd(nw, armx, nvy);
    }
    a[0] = zip_low(mx[0], mx[1]), b[0] = zip_high(mx[0], mx[1]);
    a[1] = zip_low(my[0], my[1]), b[1] = zip_high(my[0], my[1]);
    a[2] = zip_low(mvx[0], mvx[1]), b[2] = zip_high(mvx[0], mvx[1]);
    a[3] = zip_low(mvy[0], mvy[1]), b[3] = zip_high(mvy[0], mvy[1]);
    a[4] = zip_low(nw, nw), b[4] = zip_high(nw, nw);

    // The displacements since the last pair-list build, in row order.
    __m512d refxa, refya, refxb, refyb;
    split_vec2(&s.ref[row], refxa, refya);
    split_vec2(&s.ref[row + 8], refxb, refyb);
    auto displaced = [&](__m512d x, __m512d y, __m512d refx, __m512d refy, __m512d spin) {
        const __m512d ex = _mm512_sub_pd(x, refx), ey = _mm512_sub_pd(y, refy);
        const __m512d e2 = _mm512_fmadd_pd(ex, ex, _mm512_mul_pd(ey, ey));
        sums.max_d2 = _mm512_max_pd(sums.max_d2, e2);
        sums.poison = _mm512_add_pd(sums.poison, _mm512_mul_pd(zero, _mm512_add_pd(e2, spin)));
    };
    displaced(a[0], a[1], refxa, refya, a[4]);
    displaced(b[0], b[1], refxb, refyb, b[4]);

    // Stores.
    store_vec2(&c.pos[k], npx, npy);
    store_vec2(&c.vel[k], nvx, nvy);
    store_vec2(&c.rot[k], nrx, nry);
    _mm512_storeu_pd(&c.w[k], nw);
    _mm512_storeu_pd(&c.angle[k], nturn);
    transpose8(a);
    transpose8(b);
    for (int q = 0; q < 8; ++q) _mm512_store_pd(rows + 8 * q, a[q]), _mm512_store_pd(rows + 64 + 8 * q, b[q]);
    _mm512_storeu_pd(&s.angle[row], zip_low(nturn, nturn));
    _mm512_storeu_pd(&s.angle[row + 8], zip_high(nturn, nturn));
    for (int q = 0; q < 6; ++q) _mm512_storeu_pd(loads + 8 * q, zero);
    return true;
}

}  // namespace grainlab::avx512
#endif
