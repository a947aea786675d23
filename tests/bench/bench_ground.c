/*
 * bench_ground.c — transformed-flexibility evaluations per second (issue 2):
 * one evaluation is Q33 and Q23 at the surface for one (k, ω), single thread,
 * for a 1-layer (table 1.7), the 2-layer Ledsgård (table 8.1) and a 10-layer
 * ground, over k ∈ (0, 20) rad/m and f ∈ (1, 100) Hz.
 *
 * Operation count of one evaluation (by reading core/ground/ground.c): per
 * layer ≈ 1000 flops — two complex square roots, two complex exponentials with
 * an expm1-type divided difference, 12 2×2 complex products and 4 2×2 inverses
 * for the symmetric/antisymmetric layer stiffness and the condensation — and
 * ≈ 250 for the half-space: ≈ 1250 + 1000·n. The figure printed as GFLOP/s
 * uses that count; scalar double precision on this machine peaks at 2 FMA
 * ports × 2 flops × the clock (≈ 10–12 GFLOP/s at 2.5–3 GHz), AVX-512 at 8×
 * that, which this branchy complex code does not use.
 */
#include "ground/rv_ground.h"

#include <stdio.h>
#include <time.h>

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static void run(const char *name, size_t n, const rv_layer *layers, rv_layer base)
{
    rv_ground *g;
    rv_ground_work *w;
    rv_ground_desc d = {n, layers, RV_BASE_HALFSPACE, base};
    if (rv_ground_create(&d, &g) != RV_OK || rv_ground_work_create(g, &w) != RV_OK) {
        printf("%s: could not create the ground\n", name);
        return;
    }
    size_t N = 2000000 / (n + 1);
    double complex acc = 0;
    double best = 1e300;
    for (int rep = 0; rep < 3; rep++) {
        double t0 = now();
        for (size_t i = 0; i < N; i++) {
            rv_ground_radial r;
            double k = 0.01 + 0.02 * (double)(i % 1000), om = 6.283185307179586 * (1.0 + (double)((i / 1000) % 100));
            rv_ground_eval(g, w, k, om, 0, RV_GROUND_PSV, &r);
            acc += r.q33 + r.q23;
        }
        double el = now() - t0;
        if (el < best) best = el;
    }
    double rate = (double)N / best, flops = 1250.0 + 1000.0 * (double)n;
    printf("%-22s %2zu layers: %9.0f evaluations/s  (%.0f ns each, ≈ %.1f GFLOP/s at %.0f flops) [%g]\n",
           name, n, rate, 1e9 / rate, rate * flops * 1e-9, flops, creal(acc) * 0);
    rv_ground_work_destroy(w);
    rv_ground_destroy(g);
}

void rv_bench_ground(void)
{
    const rv_layer soft = {2.0, 3e7, 0.47, 1550, 0.1, 0}, hs = {0, 3.6e8, 0.49, 2000, 0.1, 0};
    const rv_layer led[2] = {{1.6, 1.9e7, 0.491, 1500, 0.15, 0}, {3.0, 3.84e6, 0.498, 1250, 0.15, 0}};
    const rv_layer led_hs = {0, 3.182e7, 0.498, 1470, 0.15, 0};
    rv_layer ten[10];
    for (int i = 0; i < 10; i++) {
        ten[i] = led[i % 2];
        ten[i].thickness = 0.5 + 0.3 * i;
    }
    printf("Q33 + Q23 at the surface, one (k, ω) per evaluation, one thread (target: 2e6/s for 2 layers)\n");
    run("softer (table 1.7)", 1, &soft, hs);
    run("Ledsgård (table 8.1)", 2, led, led_hs);
    run("10 layers", 10, ten, led_hs);
}
