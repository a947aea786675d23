/*
 * rv_timehistory.h — time histories of vertical ground velocity at a receiver
 * during a pass-by (MODEL.md §7; docs/time_histories.md): the deterministic
 * quasi-static signal of the moving axle loads, and random-phase realisations
 * of a one-sided PSD (the dynamic part), so that peak and running-rms metrics
 * can be computed (running rms: rv_running_rms in rv_bands.h).
 *
 * Random phase. From the mean squares p_k of the components at f_k = kΔf,
 * Δf = 1/(n dt), the signal
 *
 *     v(t_i) = Σ_{k ≥ 1} √(2 p_k) cos(2π f_k t_i + φ_k),   t_i = i·dt,
 *
 * φ_k uniform on [0, 2π) from a splitmix64 stream of the seed: identical on
 * every platform. By orthogonality its mean square over the n samples is
 * Σ p_k exactly; p_k = G(f_k)Δf for a PSD G, or better the integral of G over
 * the bin around f_k (rv_timehistory_bin_powers), which keeps Σ p_k = ∫G df.
 *
 * Quasi-static. Axle l at a_l + ct (c > 0) with load P_l; the receiver at
 * (0, y, z). With w₁(r) the ground displacement at distance r ahead of a unit
 * constant load (rv_moving.h, moving frame), the total moving-frame field is
 * W(r) = Σ_l P_l w₁(r − a_l), W̃(β) = w̃₁(β) L(β), L = rv_load_spectrum, and
 * at the receiver w(t) = W(−ct), v(t) = −c W'(−ct). A frequency f of the
 * fixed point is the wavenumber |β| = 2π|f|/c of the moving frame, so the
 * band-pass [f_lo, f_hi] is applied exactly on the β grid, and the samples
 * t_i = t0 + i/fs land on the r grid r = −c t when Δr = c/fs.
 */
#ifndef RV_TIMEHISTORY_H
#define RV_TIMEHISTORY_H

#include "../track/rv_moving.h"

#include <stdint.h>

/* splitmix64 (Steele, Lea & Flood 2014): a 64-bit state, one add and a mix per
 * draw; portable and reproducible, which rand() is not. */
typedef struct {
    uint64_t state;
} rv_rng;

void rv_rng_seed(rv_rng *rng, uint64_t seed);
uint64_t rv_rng_next(rv_rng *rng);
/* Uniform on [0, 1), 53 random bits. */
double rv_rng_uniform(rv_rng *rng);

/* Mean squares of the bins of a piecewise-constant one-sided PSD: intervals
 * [edges[j], edges[j+1]] (j < n_intervals, edges ascending, ≥ 0) of value
 * psd[j] ≥ 0 (units²/Hz); bin k (k < n_bins) covers [(k−½)Δf, (k+½)Δf] ∩
 * [0, ∞) and bin_ms[k] = ∫_bin G df. Power above (n_bins − ½)Δf is not in any
 * bin. RV_EINVAL for bad arguments. */
rv_status rv_timehistory_bin_powers(size_t n_intervals, const double *edges, const double *psd,
                                    double df, size_t n_bins, double *bin_ms);

/* v[0 … n−1] = Σ_{k=1}^{n_bins−1} √(2 bin_ms[k]) cos(2πki/n + φ_k), the
 * random-phase realisation above with Δf = 1/(n dt) (dt does not enter the
 * samples). bin_ms[0] (the mean) is ignored: the signal has zero mean. n ≥ 2,
 * n_bins ≤ (n + 1)/2 (every component below the Nyquist frequency), bin_ms ≥ 0
 * and finite, else RV_EINVAL; RV_ENOMEM. The phases φ_1, φ_2, … are the
 * consecutive draws of rv_rng seeded with seed, times 2π. */
rv_status rv_timehistory_random_phase(size_t n, size_t n_bins, const double *bin_ms, uint64_t seed,
                                      double *v);

/* Largest |x_i| (the peak particle velocity for a velocity signal); 0 for n = 0. */
double rv_timehistory_peak(size_t n, const double *x);

/* The quasi-static velocity at the receiver (0, y, z) of the axles moving at
 * c > 0, band-limited to f_lo ≤ |f| ≤ f_hi (Hz, 0 < f_lo < f_hi ≤ fs/2), at
 * t_i = t0 + i/fs for i < n; t0·fs must be a whole number (within 1e-9), so
 * that the samples fall on the moving-frame grid. sys: the track on a ground
 * (its coupling gives G). The moving-frame period is a power of two of
 * samples at least twice n plus the axle span: images of the signal (the FFT
 * is periodic) lie beyond the record by more than its length. *outside (may
 * be NULL): the share of the signal's energy over that period which falls
 * outside the record — the ideal band-pass rings like a sinc, so a record
 * cut short of the ring-down loses energy against the band levels. Only the
 * band's bins of the moving-frame spectrum are evaluated
 * (rv_system_ground_transformed). progress (may be NULL) goes over them;
 * RV_ECANCELLED when it asks to stop. RV_EINVAL for bad arguments, RV_ERANGE if
 * the period would exceed 2^23 samples, or the failures of
 * rv_system_ground_transformed. */
rv_status rv_timehistory_quasi_static(rv_system *sys, size_t n_axles, const rv_axle *axles,
                                      double c, double y, double z, double f_lo, double f_hi,
                                      double fs, double t0, size_t n, double *v, double *outside,
                                      rv_progress_fn progress, void *user);

#endif
