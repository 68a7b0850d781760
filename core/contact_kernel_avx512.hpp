// The linear model's disk-disk kernel eight pairs at a time with AVX-512, for
// every variant of the effects (core/model_linear_avx512.cpp picks it).
// The one-pair kernel (core/contact_kernel_impl.hpp) waits on a square root
// and two divisions per pair; here they run eight lanes wide.
//
// Two passes over chunks of pairs. First, for eight pairs at once: the two
// bodies' 64-byte rows, transposed into a register per field; the narrow
// phase; the linear laws; the pair's history written back; per pair what it
// puts on its bodies. Then the loads, pair after pair in list order: the same
// additions in the same order as the one-pair kernel. Every operation is the
// one GCC 12 makes of the one-pair kernel's source (read off its assembly),
// multiply-adds fused where it fuses them, so the results are the same to the
// last bit. tests/core/test_contact_avx512.cpp compares the two on the same
// pairs: another compiler that contracts differently fails it, and the
// wide kernel must then follow (or be dropped for that compiler).
#pragma once

#if defined(__AVX512F__)
#include "core/integrator_avx512.hpp"   // first: the intrinsics inside its warning suppression

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "core/contact_kernels.hpp"
#include "core/contact_model.hpp"
#include "core/contact_normal.hpp"
#include "core/effects.hpp"

namespace grainlab::avx512 {

static_assert(sizeof(PairCoefficients) == 8 * sizeof(double), "the kernel gathers a pair's coefficients as 8 doubles");
static_assert(sizeof(DiskPair) == 8, "the kernel loads 8 pairs as 8 64-bit lanes");

// The linear model's coefficient slots (core/contact_laws.hpp).
enum CoefficientSlot : int { kKn = 0, kInvKn = 1, kKs = 2, kInvKs = 3, kMu = 4, kMuR = 5, kKr = 6, kDamping = 7 };

// Pairs per chunk: the per-pair results of one chunk stay in L1.
constexpr std::size_t kChunk = 128;
// Pair lists longer than this (about 13k disks, whose rows fill a megabyte)
// have their second bodies fetched ahead.
constexpr std::size_t kFetchAheadPairs = std::size_t(1) << 15;
// ... and longer than this (about 400k disks) fetched farther ahead.
constexpr std::size_t kFarAheadPairs = std::size_t(1) << 20;

// The energy terms of the one-pair kernel's laws (core/contact_laws.hpp),
// summed in eight lanes: they differ from its sums in round-off (they enter
// no state).
struct EnergyLanes {
    __m512d elastic = _mm512_setzero_pd(), slip = _mm512_setzero_pd(), viscous = _mm512_setzero_pd(),
            roll = _mm512_setzero_pd();
    // The slip work of a capped spring update: (sign(trial) s_old + cap) max(|trial| - cap, 0) / (2 k).
    static __m512d slip_work(__m512d trial, __m512d old, __m512d cap, __m512d inv_k) {
        const __m512d sign = _mm512_or_pd(_mm512_and_pd(trial, _mm512_set1_pd(-0.0)), _mm512_set1_pd(1.0));
        const __m512d excess = _mm512_max_pd(_mm512_sub_pd(_mm512_abs_pd(trial), cap), _mm512_setzero_pd());
        return _mm512_mul_pd(_mm512_mul_pd(_mm512_fmadd_pd(sign, old, cap), excess),
                             _mm512_mul_pd(_mm512_set1_pd(0.5), inv_k));
    }
    // The normal spring's energy fe^2 / (2 kn) where the pair touches.
    void add_spring(__mmask8 touch, __m512d fe, __m512d inv_kn) {
        elastic = _mm512_mask_add_pd(elastic, touch, elastic,
                                     _mm512_mul_pd(_mm512_mul_pd(_mm512_mul_pd(_mm512_set1_pd(0.5), fe), fe), inv_kn));
    }
    // The lanes' sums into a kernel call's energies.
    void book(EnergyStep* e) const {
        e->elastic += _mm512_reduce_add_pd(elastic);
        e->friction += _mm512_reduce_add_pd(slip);
        e->viscous_damping += _mm512_reduce_add_pd(viscous);
        e->rolling += _mm512_reduce_add_pd(roll);
    }
};

// A body's material index in each lane, from the last field of its transposed
// rows (mat in the low 32 bits, fixity in the high).
inline __m512i material_of(__m512d last_field) {
    return _mm512_and_si512(_mm512_castpd_si512(last_field), _mm512_set1_epi64(0xffffffff));
}

// Double `field` of the 64-byte rows of the first (or the second) bodies of
// eight pairs, gathered: the mass and the material, which most scenes never
// read here (one material, dashpots cached), so that the rows' transposes
// need not produce them (GCC drops what no path reads).
inline __m512d gather_field(const DiskKin* kin, const DiskPair* pairs, bool second, long field) {
    const __m512i ij = _mm512_loadu_si512(pairs);   // (i, j) per 64-bit lane, i in the low half
    const __m512i row = second ? _mm512_srli_epi64(ij, 32) : _mm512_and_si512(ij, _mm512_set1_epi64(0xffffffff));
    return _mm512_i64gather_pd(_mm512_add_epi64(_mm512_slli_epi64(row, 3), _mm512_set1_epi64(field)), &kin->x, 8);
}

// Coefficient `slot` of each lane's pair: one material's, or gathered by the
// pair of materials (mi, mj) from the table of `materials` squared rows.
inline __m512d pair_coefficient(const double* coeff, bool one_material, __m512i mi, __m512i mj, unsigned materials,
                                __mmask8 live, int slot) {
    if (one_material) return _mm512_set1_pd(coeff[slot]);
    const __m512i row = _mm512_add_epi64(_mm512_mullo_epi64(mi, _mm512_set1_epi64(materials)), mj);
    const __m512i at = _mm512_add_epi64(_mm512_slli_epi64(row, 3), _mm512_set1_epi64(slot));
    return _mm512_mask_i64gather_pd(_mm512_setzero_pd(), live, at, coeff, 8);
}

// The capped spring of the shear force and the rolling torque (the one-pair
// kernel's shear_update): clamp(old - k rate dt, +-cap) where the pair touches
// and k > 0, else 0. With Energy, its slip work and stored energy are added
// where it acts; inv_k (1/k) is read only then.
template <bool Energy>
inline __m512d capped_spring(__m512d old, __m512d k, __m512d rate, __m512d dt, __m512d cap, __mmask8 touch,
                             __m512d inv_k, __m512d& dissipated, __m512d& elastic) {
    const __m512d trial = _mm512_fnmadd_pd(_mm512_mul_pd(k, rate), dt, old);
    const __m512d clamped = _mm512_min_pd(cap, _mm512_max_pd(_mm512_xor_pd(cap, _mm512_set1_pd(-0.0)), trial));
    const __mmask8 spring = _mm512_mask_cmp_pd_mask(touch, k, _mm512_setzero_pd(), _CMP_GT_OQ);
    const __m512d out = _mm512_maskz_mov_pd(spring, clamped);
    if constexpr (Energy) {
        dissipated = _mm512_mask_add_pd(dissipated, spring, dissipated, EnergyLanes::slip_work(trial, old, cap, inv_k));
        elastic = _mm512_mask_add_pd(elastic, spring, elastic,
                                     _mm512_mul_pd(_mm512_mul_pd(_mm512_mul_pd(_mm512_set1_pd(0.5), out), out), inv_k));
    } else {
        (void)inv_k, (void)dissipated, (void)elastic;
    }
    return out;
}

// Pairs [begin, end) of a.pairs. Effects: the bits of E (kFriction, kViscous,
// kRolling, kTrackEnergy); Defer: the cross-pair variant, the second body's
// load into a.deferred[k - a.begin].
template <unsigned E, bool Defer>
void linear_disk_contacts(const DiskContactArgs& a) {
    constexpr bool kFric = has(E, kFriction), kVisc = has(E, kViscous), kRoll = has(E, kRolling);
    constexpr bool kEnergy = has(E, kTrackEnergy);
    EnergyLanes energy;
    double* dashpot = a.pairs->dashpot.data();
    // The pairs' dashpot coefficients where Scene::bound_groups cached them.
    const double* dashpot_c =
        a.pairs->dashpot_coefficient.size() == a.pairs->size() ? a.pairs->dashpot_coefficient.data() : nullptr;
    const DiskKin* kin = a.kin;
    Load* load = a.load;
    const DiskPair* pairs = a.pairs->pairs.data();
    double* shear = a.pairs->shear.data();
    double* rolling = a.pairs->rolling.data();
    double* normal = a.pairs->normal.data();
    if (a.begin >= a.end) return;
    const double* coeff = reinterpret_cast<const double*>(a.coeff);   // PairCoefficients: 8 doubles
    const bool one_material = a.materials == 1;
    // Fetching the second bodies ahead pays where the rows outgrow the cache
    // (100k disks: 39 -> 33 ns per particle-step; 1M: 54 -> 43) and costs
    // where they sit in it (5792 disks: ~1 ns).
    const bool fetch_ahead = a.pairs->size() > kFetchAheadPairs;
    // How far ahead: farther where the rows come from memory, not the last
    // cache (pairs ahead 32 / 64 / 128 / 256: 1M disks 24.6 / 23.5 / 23.2 /
    // 25.0 ns per particle-step; 100k disks 20.9 at 32, 21.3 at 128).
    const std::size_t second_ahead = a.pairs->size() > kFarAheadPairs ? 128 : 32;

    const __m512d zero = _mm512_setzero_pd(), one = _mm512_set1_pd(1.0), half = _mm512_set1_pd(0.5);
    const __m512d dt = _mm512_set1_pd(a.dt), coincident = _mm512_set1_pd(kCoincidentFraction);
    const __m512d sign_bit = _mm512_set1_pd(-0.0);

    alignas(64) double out_fx[kChunk], out_fy[kChunk], out_s[kChunk], out_ai[kChunk], out_aj[kChunk],
        out_m[kChunk];
    std::uint8_t out_touch[kChunk / 8];   // per block of eight pairs, lane q in bit q
    DiskPair last_block[8];
    // The load of one body, held in registers over its consecutive pairs.
    constexpr std::uint32_t kNone = 0xffffffffu;
    std::uint32_t held_row = kNone;
    double hx = 0.0, hy = 0.0, ht = 0.0;

    for (std::size_t c0 = a.begin; c0 < a.end; c0 += kChunk) {
        const std::size_t n = std::min(kChunk, a.end - c0);
        for (std::size_t q0 = 0; q0 < n; q0 += 8) {
            const std::size_t k = c0 + q0;
            const unsigned lanes = static_cast<unsigned>(std::min<std::size_t>(8, n - q0));
            const __mmask8 live = static_cast<__mmask8>((1u << lanes) - 1);
            // The rows straight from the pair list (read from a vector register,
            // the sixteen indices cost about three times the instructions). Dead
            // lanes of the last block repeat its first pair: they read only rows
            // this part's pairs read (another part's rows may be advancing meanwhile).
            const DiskPair* rows = pairs + k;
            if (lanes < 8) {
                for (unsigned q = 0; q < 8; ++q) last_block[q] = pairs[k + (q < lanes ? q : 0)];
                rows = last_block;
            }
            if (fetch_ahead) {
                // The pairs' own arrays, a line a block, well ahead: they stream,
                // but among a dozen streams the masked loads of the history still
                // waited on memory (a tenth of the kernel's samples at 1M disks).
                constexpr std::size_t kAhead = 256;
                __builtin_prefetch(pairs + k + kAhead, 0);
                __builtin_prefetch(shear + k + kAhead, 1);
                __builtin_prefetch(normal + k + kAhead, 1);
                if (kRoll) __builtin_prefetch(rolling + k + kAhead, 1);
                if (kVisc && dashpot_c) __builtin_prefetch(dashpot_c + k + kAhead, 0);
                if (kEnergy) __builtin_prefetch(dashpot + k + kAhead, 1);
                // The second bodies of the pairs ahead, into the cache (the first
                // bodies come in row order; the hardware prefetcher follows them).
                for (unsigned q = 0; q < 8 && k + second_ahead + q < a.end; ++q) {
                    const std::uint32_t ahead = pairs[k + second_ahead + q].j;
                    __builtin_prefetch(kin + ahead, 0);
                    __builtin_prefetch(load + ahead, 1);
                }
            }
            __m512d A[8], B[8];   // 6 (the mass) and 7 (the material) unread: gather_field
            for (unsigned q = 0; q < 8; ++q) {
                A[q] = _mm512_load_pd(&kin[rows[q].i].x);
                B[q] = _mm512_load_pd(&kin[rows[q].j].x);
            }
            transpose8(A);   // x, y, vx, vy, w, r, m, (mat, fixity)
            transpose8(B);

            // Narrow phase (core/contact_geometry.hpp, core/contact_normal.hpp).
            const __m512d dx = _mm512_sub_pd(B[0], A[0]), dy = _mm512_sub_pd(B[1], A[1]);
            const __m512d d2 = _mm512_fmadd_pd(dx, dx, _mm512_mul_pd(dy, dy));
            const __m512d reach = _mm512_add_pd(A[5], B[5]);
            const __mmask8 touch = _mm512_mask_cmp_pd_mask(live, d2, _mm512_mul_pd(reach, reach), _CMP_LT_OQ);
            const __m512d d = _mm512_sqrt_pd(d2);
            const __mmask8 apart = _mm512_cmp_pd_mask(d, _mm512_mul_pd(reach, coincident), _CMP_GT_OQ);
            const __m512d inv_d = _mm512_div_pd(one, d);
            const __m512d nx = _mm512_mask_blend_pd(apart, one, _mm512_mul_pd(dx, inv_d));
            const __m512d ny = _mm512_mask_blend_pd(apart, zero, _mm512_mul_pd(dy, inv_d));
            const __m512d overlap = _mm512_sub_pd(reach, _mm512_mask_blend_pd(apart, zero, d));
            const __m512d arm_i = _mm512_fnmadd_pd(half, overlap, A[5]);
            const __m512d arm_j = _mm512_fnmadd_pd(half, overlap, B[5]);
            const __m512d vx = _mm512_sub_pd(A[2], B[2]), vy = _mm512_sub_pd(A[3], B[3]);

            // The pair's coefficients: one material, or gathered by the pair of materials.
            __m512i mi = _mm512_setzero_si512(), mj = _mm512_setzero_si512();
            if (!one_material) {
                mi = material_of(gather_field(kin, rows, false, 7));
                mj = material_of(gather_field(kin, rows, true, 7));
            }
            auto coefficient = [&](int slot) {
                return pair_coefficient(coeff, one_material, mi, mj, a.materials, live, slot);
            };

            // Linear normal spring and dashpot: fe = kn overlap, fn = fe + 2 z sqrt(m_eff kn) vn.
            const __m512d kn = coefficient(kKn);
            const __m512d fe = _mm512_mul_pd(kn, overlap);
            __m512d neg_fn = _mm512_xor_pd(fe, sign_bit);
            if constexpr (kEnergy) energy.add_spring(touch, fe, coefficient(kInvKn));
            if constexpr (kVisc) {
                __m512d c;
                if (dashpot_c) {
                    c = _mm512_maskz_loadu_pd(live, dashpot_c + k);
                } else {
                    const __m512d mi_mass = gather_field(kin, rows, false, 6), mj_mass = gather_field(kin, rows, true, 6);
                    const __m512d m_eff =
                        _mm512_div_pd(_mm512_mul_pd(mi_mass, mj_mass), _mm512_add_pd(mi_mass, mj_mass));
                    const __m512d z2 = _mm512_add_pd(coefficient(kDamping), coefficient(kDamping));
                    c = _mm512_mul_pd(z2, _mm512_sqrt_pd(_mm512_mul_pd(m_eff, kn)));
                }
                const __m512d vn = _mm512_fmadd_pd(vx, nx, _mm512_mul_pd(vy, ny));
                neg_fn = _mm512_fnmsub_pd(c, vn, fe);   // -(c vn + fe)
                if constexpr (kEnergy) {
                    // The dashpot's work over the step by the trapezoid rule; a contact
                    // that ended in the last step still books its last force F(n-1),
                    // with F(n) = 0, along the centre line (the one-pair kernel's terms).
                    const __m512d f = _mm512_mul_pd(c, vn);
                    const __m512d last = _mm512_maskz_loadu_pd(live, dashpot + k);
                    const __m512d on = _mm512_mul_pd(_mm512_mul_pd(_mm512_mul_pd(half, dt), vn),
                                                     _mm512_add_pd(last, f));
                    const __m512d along = _mm512_div_pd(_mm512_fmadd_pd(vx, dx, _mm512_mul_pd(vy, dy)), d);
                    const __m512d off = _mm512_mul_pd(_mm512_mul_pd(_mm512_mul_pd(half, dt), along), last);
                    const __mmask8 ended =
                        _mm512_mask_cmp_pd_mask(static_cast<__mmask8>(live & ~touch), last, zero, _CMP_NEQ_UQ);
                    energy.viscous = _mm512_mask_add_pd(energy.viscous, touch, energy.viscous, on);
                    energy.viscous = _mm512_mask_add_pd(energy.viscous, ended, energy.viscous, off);
                    _mm512_mask_storeu_pd(dashpot + k, live, _mm512_maskz_mov_pd(touch, f));
                }
            }
            __m512d fx, fy, s = zero;
            if constexpr (kFric) {
                // Coulomb shear spring: s = clamp(s_old - ks vt dt, +-mu fe); none where ks = 0.
                const __m512d ks = coefficient(kKs);
                const __m512d cap = _mm512_mul_pd(fe, coefficient(kMu));
                __m512d vt = _mm512_fnmadd_pd(vx, ny, _mm512_mul_pd(vy, nx));
                vt = _mm512_fmadd_pd(A[4], arm_i, vt);
                vt = _mm512_fmadd_pd(B[4], arm_j, vt);
                const __m512d old = _mm512_maskz_loadu_pd(live, shear + k);
                s = capped_spring<kEnergy>(old, ks, vt, dt, cap, touch, kEnergy ? coefficient(kInvKs) : zero,
                                           energy.slip, energy.elastic);
                _mm512_mask_storeu_pd(shear + k, live, s);
                fx = _mm512_fmsub_pd(neg_fn, nx, _mm512_mul_pd(s, ny));
                fy = _mm512_fmadd_pd(neg_fn, ny, _mm512_mul_pd(s, nx));
            } else {
                fx = _mm512_mul_pd(neg_fn, nx);
                fy = _mm512_mul_pd(neg_fn, ny);
            }
            // Without friction or rolling the one-pair kernel fuses the force into the
            // loads (load += -fn n as one multiply-add): pass -fn and n instead.
            constexpr bool kFusedLoads = !kFric && !kRoll;
            if constexpr (kFusedLoads) {
                _mm512_store_pd(out_s + q0, neg_fn);
                _mm512_store_pd(out_ai + q0, nx);
                _mm512_store_pd(out_aj + q0, ny);
            }
            if constexpr (kRoll) {
                // Rolling resistance: M = clamp(M_old - kr w_rel dt, +-mu_r R_r fe), kr explicit
                // or ks R_r^2, none where kr = 0.
                const __m512d rr = _mm512_div_pd(_mm512_mul_pd(A[5], B[5]), reach);
                const __m512d kr_set = coefficient(kKr);
                const __m512d kr = _mm512_mask_blend_pd(_mm512_cmp_pd_mask(kr_set, zero, _CMP_GT_OQ),
                                                        _mm512_mul_pd(_mm512_mul_pd(coefficient(kKs), rr), rr),
                                                        kr_set);
                const __m512d cap = _mm512_mul_pd(_mm512_mul_pd(coefficient(kMuR), rr), fe);
                const __m512d w_rel = _mm512_sub_pd(A[4], B[4]);
                const __m512d old = _mm512_maskz_loadu_pd(live, rolling + k);
                const __m512d m = capped_spring<kEnergy>(old, kr, w_rel, dt, cap, touch,
                                                         kEnergy ? _mm512_div_pd(one, kr) : zero, energy.roll,
                                                         energy.elastic);
                _mm512_mask_storeu_pd(rolling + k, live, m);
                if constexpr (kFric) {
                    // Each body's torque from the pair as one sum, s arm + M and s arm - M
                    // (the one-pair kernel's order): one addition a body in the loads.
                    _mm512_store_pd(out_ai + q0, _mm512_fmadd_pd(s, arm_i, m));
                    _mm512_store_pd(out_aj + q0, _mm512_fmsub_pd(s, arm_j, m));
                } else {
                    _mm512_store_pd(out_m + q0, m);
                }
            }
            _mm512_mask_storeu_pd(normal + k, live, _mm512_maskz_mov_pd(touch, fe));
            if constexpr (!kFusedLoads) {
                _mm512_store_pd(out_fx + q0, fx);
                _mm512_store_pd(out_fy + q0, fy);
                if constexpr (kFric && !kRoll) {   // the loads' loop reads them only then
                    _mm512_store_pd(out_s + q0, s);
                    _mm512_store_pd(out_ai + q0, arm_i);
                    _mm512_store_pd(out_aj + q0, arm_j);
                }
            }
            out_touch[q0 / 8] = touch;
        }
        // The loads, in list order, as the one-pair kernel adds them. The pairs of
        // a first body come one after another: its load stays in registers
        // until the first body changes (the same additions in the same order;
        // through memory, each waited on the last one's store). It is written
        // back before the next pair's loads are added, so whatever that pair's
        // second body is (even the held one), it finds its load in memory.
        // The pairs that touch, block by block through their lanes' bits: no branch
        // on a coin toss per pair (about a quarter of the candidates are apart).
        if constexpr (Defer) std::memset(static_cast<void*>(a.deferred + (c0 - a.begin)), 0, n * sizeof(Load));
        for (std::size_t q0 = 0; q0 < n; q0 += 8) {
            for (unsigned bits = out_touch[q0 / 8]; bits != 0; bits &= bits - 1) {
                const std::size_t q = q0 + static_cast<unsigned>(__builtin_ctz(bits));
                const std::size_t k = c0 + q;
                const std::uint32_t i = pairs[k].i, j = pairs[k].j;
                Load& lj = Defer ? a.deferred[k - a.begin] : load[j];
                if (i != held_row) {
                    if (held_row != kNone) load[held_row] = {hx, hy, ht};
                    held_row = i;
                    hx = load[i].fx, hy = load[i].fy, ht = load[i].t;
                }
                if constexpr (!kFric && !kRoll) {
                    const double neg_fn = out_s[q], nx = out_ai[q], ny = out_aj[q];
                    hx = std::fma(neg_fn, nx, hx);
                    hy = std::fma(neg_fn, ny, hy);
                    lj.fx = std::fma(-neg_fn, nx, lj.fx);
                    lj.fy = std::fma(-neg_fn, ny, lj.fy);
                    continue;
                }
                if constexpr (kFric && kRoll) {
                    ht += out_ai[q];
                    lj.t += out_aj[q];
                } else if constexpr (kFric) {
                    ht = std::fma(out_s[q], out_ai[q], ht);
                    lj.t = std::fma(out_s[q], out_aj[q], lj.t);
                } else if constexpr (kRoll) {
                    ht += out_m[q];
                    lj.t -= out_m[q];
                }
                hx += out_fx[q];
                hy += out_fy[q];
                lj.fx -= out_fx[q];
                lj.fy -= out_fy[q];
            }
        }
    }
    if (held_row != kNone) load[held_row] = {hx, hy, ht};
    if constexpr (kEnergy) energy.book(a.energy);
}

}  // namespace grainlab::avx512

#endif
