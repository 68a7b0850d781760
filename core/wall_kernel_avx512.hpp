// The linear model's disk-wall kernel eight pairs at a time with AVX-512
// (core/model_linear_avx512.cpp picks it).
//
// The one-pair kernel (core/contact_kernel_impl.hpp, WallContact) waits per
// pair on two divisions and two square roots (the closest point of the wall,
// the normal, the dashpot): about 18 ns a pair, 6% of the side-by-side step
// for its 2% of the pairs. Here they run eight lanes wide. The pairs come by
// wall (a part's wall pairs are in (wall, disk) order), so each run of pairs
// on one wall takes that wall's ends, velocity and pivot as constants. A block
// of eight in which a touching disk's closest point is a wall's end point
// (where the joint rule of duplicate_at_joint may give the contact to the
// joined wall) or sits on the wall's line (the fixed normal) goes the
// one-pair way, as does a wall of zero length.
//
// As the disk-disk kernel: every operation is the one GCC 12 makes of the
// one-pair kernel's source at -O3 (read off its assembly; the closest point's
// a + s (b - a), for one, is not fused), and the loads are added pair after
// pair in list order, so the results are the same to the last bit
// (tests/core/test_contact_avx512.cpp). The energy terms are summed in eight
// lanes: the same to round-off (they enter no state).
#pragma once

#if defined(__AVX512F__)
#include "core/contact_kernel_avx512.hpp"   // first: the intrinsics inside their warning suppression

#include "core/contact_kernel_impl.hpp"

namespace grainlab::avx512 {

template <typename Law, unsigned E>
void linear_wall_contacts(const WallContactArgs& a) {
    constexpr bool kFric = has(E, kFriction), kVisc = has(E, kViscous), kRoll = has(E, kRolling);
    constexpr bool kEnergy = has(E, kTrackEnergy);
    EnergyLanes energy;
    double* dashpot = a.pairs->dashpot.data();
    using OnePair = kernels::WallContact<Law, E>;
    const DiskKin* kin = a.kin;
    Load* load = a.load;
    const WallPair* pairs = a.pairs->pairs.data();
    double* shear = a.pairs->shear.data();
    double* rolling = a.pairs->rolling.data();
    double* normal = a.pairs->normal.data();
    const double* dashpot_c =
        a.pairs->dashpot_coefficient.size() == a.pairs->size() ? a.pairs->dashpot_coefficient.data() : nullptr;
    const double* coeff = reinterpret_cast<const double*>(a.coeff);
    const bool one_material = a.materials == 1;

    const __m512d zero = _mm512_setzero_pd(), one = _mm512_set1_pd(1.0), half = _mm512_set1_pd(0.5);
    const __m512d dt = _mm512_set1_pd(a.dt), coincident = _mm512_set1_pd(kCoincidentFraction);
    const __m512d joint_tolerance = _mm512_set1_pd(1e-18);   // duplicate_at_joint's

    alignas(64) double out_fx[8], out_fy[8], out_wx[8], out_wy[8], out_s[8], out_arm[8], out_m[8], out_kn[8],
        out_moment[8];
    // With friction, dashpots and the bookkeeping (the dashpot force then has
    // uses of its own) GCC rounds c vn before adding it, and forms the force
    // twice: the disk's load with the normal product fused, the wall's with the
    // shear product fused.
    constexpr bool kTwoForces = kFric && kVisc && kEnergy;
    alignas(64) std::uint64_t rows[8];

    for (std::size_t r0 = a.begin; r0 < a.end;) {
        // The run of pairs on one wall.
        const std::uint32_t w = pairs[r0].wall;
        std::size_t r1 = r0 + 1;
        while (r1 < a.end && pairs[r1].wall == w) ++r1;
        const Wall& W = (*a.walls)[w];
        const double abx_s = W.b.x - W.a.x, aby_s = W.b.y - W.a.y;
        const double len2_s = std::fma(abx_s, abx_s, aby_s * aby_s);
        WallLoad& on_wall = a.wall_loads[w];
        if (!(len2_s > 0.0)) {   // a wall of zero length: its closest point is its end
            WallContactArgs run = a;
            run.begin = r0, run.end = r1;
            OnePair::run(run);
            r0 = r1;
            continue;
        }
        const __m512d ax = _mm512_set1_pd(W.a.x), ay = _mm512_set1_pd(W.a.y);
        const __m512d bx = _mm512_set1_pd(W.b.x), by = _mm512_set1_pd(W.b.y);
        const __m512d abx = _mm512_set1_pd(abx_s), aby = _mm512_set1_pd(aby_s), len2 = _mm512_set1_pd(len2_s);
        const __m512d mvx = _mm512_set1_pd(W.moved_velocity.x), mvy = _mm512_set1_pd(W.moved_velocity.y);
        const __m512d om = _mm512_set1_pd(W.moved_omega);
        const __m512d pivx = _mm512_set1_pd(W.pivot.x), pivy = _mm512_set1_pd(W.pivot.y);
        const __m512i wall_mat = _mm512_set1_epi64(W.mat);

        for (std::size_t k = r0; k < r1; k += 8) {
            const unsigned lanes = static_cast<unsigned>(std::min<std::size_t>(8, r1 - k));
            const __mmask8 live = static_cast<__mmask8>((1u << lanes) - 1);
            // Dead lanes repeat the block's first disk.
            for (unsigned q = 0; q < 8; ++q) rows[q] = pairs[q < lanes ? k + q : k].disk;
            __m512d D[8];
            for (unsigned q = 0; q < 8; ++q) D[q] = _mm512_load_pd(&kin[rows[q]].x);
            transpose8(D);   // x, y, vx, vy, w, r, m, (mat, fixity)
            const __m512d px = D[0], py = D[1], r = D[5];

            // The closest point of the wall (closest_on_segment), the offset to it.
            __m512d s = _mm512_div_pd(_mm512_fmadd_pd(_mm512_sub_pd(px, ax), abx,
                                                      _mm512_mul_pd(_mm512_sub_pd(py, ay), aby)),
                                      len2);
            s = _mm512_mask_blend_pd(_mm512_cmp_pd_mask(s, zero, _CMP_LT_OQ), s, zero);
            s = _mm512_mask_blend_pd(_mm512_cmp_pd_mask(s, one, _CMP_GT_OQ), s, one);
            // a + s (b - a), the product rounded on its own as in the one-pair kernel:
            // the rounding-mode form of the multiply is one GCC does not fuse.
            const __m512d qx = _mm512_add_pd(ax, _mm512_mul_round_pd(s, abx, _MM_FROUND_CUR_DIRECTION));
            const __m512d qy = _mm512_add_pd(ay, _mm512_mul_round_pd(s, aby, _MM_FROUND_CUR_DIRECTION));
            const __m512d dx = _mm512_sub_pd(qx, px), dy = _mm512_sub_pd(qy, py);
            const __m512d d2 = _mm512_fmadd_pd(dx, dx, _mm512_mul_pd(dy, dy));
            const __mmask8 touch = _mm512_mask_cmp_pd_mask(live, d2, _mm512_mul_pd(r, r), _CMP_LT_OQ);
            // The cases the one-pair kernel decides otherwise: an end point (the joint
            // rule), a centre on the wall (the fixed normal).
            const __m512d tol2 = _mm512_mul_pd(_mm512_mul_pd(joint_tolerance, r), r);
            const __m512d eax = _mm512_sub_pd(qx, ax), eay = _mm512_sub_pd(qy, ay);
            const __m512d ebx = _mm512_sub_pd(qx, bx), eby = _mm512_sub_pd(qy, by);
            const __mmask8 at_end =
                _mm512_mask_cmp_pd_mask(touch, _mm512_fmadd_pd(eax, eax, _mm512_mul_pd(eay, eay)), tol2, _CMP_LE_OQ) |
                _mm512_mask_cmp_pd_mask(touch, _mm512_fmadd_pd(ebx, ebx, _mm512_mul_pd(eby, eby)), tol2, _CMP_LE_OQ);
            const __m512d d = _mm512_sqrt_pd(d2);
            const __mmask8 on_line =
                _mm512_mask_cmp_pd_mask(touch, d, _mm512_mul_pd(coincident, r), _CMP_LE_OQ);
            if (at_end | on_line) {
                WallContactArgs block = a;
                block.begin = k, block.end = k + lanes;
                OnePair::run(block);
                continue;
            }

            // The contact's geometry (core/contact_geometry.hpp, disk-wall).
            const __m512d inv_d = _mm512_div_pd(one, d);
            const __m512d nx = _mm512_mul_pd(dx, inv_d), ny = _mm512_mul_pd(dy, inv_d);
            const __m512d overlap = _mm512_sub_pd(r, d);
            const __m512d arm = _mm512_fnmadd_pd(half, overlap, r);
            const __m512d relx = _mm512_sub_pd(_mm512_fmadd_pd(arm, nx, px), pivx);   // contact point - pivot
            const __m512d rely = _mm512_sub_pd(_mm512_fmadd_pd(arm, ny, py), pivy);
            const __m512d vx = _mm512_sub_pd(D[2], _mm512_fnmadd_pd(om, rely, mvx));   // minus the wall's velocity there
            const __m512d vy = _mm512_sub_pd(D[3], _mm512_fmadd_pd(om, relx, mvy));

            auto coefficient = [&](int slot) {
                return pair_coefficient(coeff, one_material, material_of(D[7]), wall_mat, a.materials, live, slot);
            };

            const __m512d kn = coefficient(kKn);
            const __m512d fe = _mm512_mul_pd(kn, overlap);
            __m512d neg_fn = _mm512_xor_pd(fe, _mm512_set1_pd(-0.0));
            if constexpr (kEnergy) energy.add_spring(touch, fe, coefficient(kInvKn));
            if constexpr (kVisc) {
                const __m512d c = dashpot_c ? _mm512_maskz_loadu_pd(live, dashpot_c + k)
                                            : _mm512_mul_pd(_mm512_add_pd(coefficient(kDamping), coefficient(kDamping)),
                                                            _mm512_sqrt_pd(_mm512_mul_pd(D[6], kn)));
                const __m512d vn = _mm512_fmadd_pd(vx, nx, _mm512_mul_pd(vy, ny));
                neg_fn = kTwoForces ? _mm512_xor_pd(_mm512_add_pd(fe, _mm512_mul_round_pd(c, vn, _MM_FROUND_CUR_DIRECTION)),
                                                    _mm512_set1_pd(-0.0))
                                    : _mm512_fnmsub_pd(c, vn, fe);   // -(c vn + fe)
                if constexpr (kEnergy) {
                    // The dashpot's work by the trapezoid rule; a contact that ended in
                    // the last step books its last force along the line to the wall's
                    // closest point, moving with the wall (the one-pair kernel's terms).
                    const __m512d f = _mm512_mul_pd(c, vn);
                    const __m512d last = _mm512_maskz_loadu_pd(live, dashpot + k);
                    const __m512d hdt = _mm512_mul_pd(half, dt);
                    energy.viscous = _mm512_mask_add_pd(energy.viscous, touch, energy.viscous,
                                                        _mm512_mul_pd(_mm512_mul_pd(hdt, vn), _mm512_add_pd(last, f)));
                    const __mmask8 ended = _mm512_mask_cmp_pd_mask(
                        _mm512_mask_cmp_pd_mask(static_cast<__mmask8>(live & ~touch), d2, zero, _CMP_GT_OQ), last,
                        zero, _CMP_NEQ_UQ);
                    if (ended) {
                        const __m512d qrx = _mm512_sub_pd(qx, pivx), qry = _mm512_sub_pd(qy, pivy);
                        const __m512d ux = _mm512_sub_pd(D[2], _mm512_fnmadd_pd(om, qry, mvx));
                        const __m512d uy = _mm512_sub_pd(D[3], _mm512_fmadd_pd(om, qrx, mvy));
                        const __m512d along = _mm512_div_pd(_mm512_fmadd_pd(ux, dx, _mm512_mul_pd(uy, dy)), d);
                        energy.viscous = _mm512_mask_add_pd(energy.viscous, ended, energy.viscous,
                                                            _mm512_mul_pd(_mm512_mul_pd(hdt, along), last));
                    }
                    _mm512_mask_storeu_pd(dashpot + k, live, _mm512_maskz_mov_pd(touch, f));
                }
            }
            __m512d fx, fy, wx, wy, sh = zero;
            if constexpr (kFric) {
                const __m512d ks = coefficient(kKs);
                __m512d vt = _mm512_fnmadd_pd(vx, ny, _mm512_mul_pd(vy, nx));
                vt = _mm512_fmadd_pd(D[4], arm, vt);
                const __m512d old = _mm512_maskz_loadu_pd(live, shear + k);
                sh = capped_spring<kEnergy>(old, ks, vt, dt, _mm512_mul_pd(fe, coefficient(kMu)), touch,
                                            kEnergy ? coefficient(kInvKs) : zero, energy.slip, energy.elastic);
                _mm512_mask_storeu_pd(shear + k, live, sh);
                // Here GCC fuses the shear's product, not the normal one (the disk-disk
                // kernel's is the other way round).
                wx = _mm512_fnmadd_pd(sh, ny, _mm512_mul_pd(neg_fn, nx));
                wy = _mm512_fmadd_pd(sh, nx, _mm512_mul_pd(neg_fn, ny));
                if constexpr (kTwoForces) {
                    fx = _mm512_fmsub_pd(neg_fn, nx, _mm512_mul_pd(sh, ny));
                    fy = _mm512_fmadd_pd(neg_fn, ny, _mm512_mul_pd(sh, nx));
                } else {
                    fx = wx, fy = wy;
                }
            } else {
                fx = wx = _mm512_mul_pd(neg_fn, nx);
                fy = wy = _mm512_mul_pd(neg_fn, ny);
            }
            if constexpr (kRoll) {
                // Against a wall R_r is the disk's radius, the rotation relative to the wall's.
                const __m512d kr_set = coefficient(kKr);
                const __m512d kr = _mm512_mask_blend_pd(_mm512_cmp_pd_mask(kr_set, zero, _CMP_GT_OQ),
                                                        _mm512_mul_pd(_mm512_mul_pd(coefficient(kKs), r), r), kr_set);
                const __m512d cap = _mm512_mul_pd(_mm512_mul_pd(coefficient(kMuR), r), fe);
                const __m512d old = _mm512_maskz_loadu_pd(live, rolling + k);
                const __m512d m = capped_spring<kEnergy>(old, kr, _mm512_sub_pd(D[4], om), dt, cap, touch,
                                                         kEnergy ? _mm512_div_pd(one, kr) : zero, energy.roll,
                                                         energy.elastic);
                _mm512_mask_storeu_pd(rolling + k, live, m);
                _mm512_store_pd(out_m, m);
            }
            _mm512_mask_storeu_pd(normal + k, live, _mm512_maskz_mov_pd(touch, fe));
            _mm512_store_pd(out_fx, fx);
            _mm512_store_pd(out_fy, fy);
            _mm512_store_pd(out_wx, wx);
            _mm512_store_pd(out_wy, wy);
            _mm512_store_pd(out_s, sh);
            _mm512_store_pd(out_arm, arm);
            _mm512_store_pd(out_kn, kn);
            _mm512_store_pd(out_moment, _mm512_fmsub_pd(relx, fy, _mm512_mul_pd(rely, fx)));

            // The loads, pair after pair, as the one-pair kernel adds them.
            for (unsigned bits = touch; bits != 0; bits &= bits - 1) {
                const unsigned q = static_cast<unsigned>(__builtin_ctz(bits));
                Load& ld = load[rows[q]];
                if constexpr (kFric) ld.t = std::fma(out_arm[q], out_s[q], ld.t);
                if constexpr (kRoll) ld.t += out_m[q];
                ld.fx += out_fx[q];
                ld.fy += out_fy[q];
                on_wall.force.x -= out_wx[q];
                on_wall.force.y -= out_wy[q];
                ++on_wall.contacts;
                on_wall.contact_stiffness += out_kn[q];
                on_wall.moment -= out_moment[q];
            }
        }
        r0 = r1;
    }
    if constexpr (kEnergy) energy.book(a.energy);
}

}  // namespace grainlab::avx512

#endif
