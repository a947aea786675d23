/*
 * rv_ground.h — the layered ground: transformed Green's functions (MODEL.md §2).
 *
 * A ground is n horizontal layers over a homogeneous half-space or a rigid base.
 * For a unit point load at the origin of the surface, harmonic in time (e^{iωt}),
 * the Fourier-transformed displacements at depth z depend on the wavenumbers
 * (β, γ) only through ρ = √(β²+γ²) (axisymmetry, thesis eqs 2.39–2.40). The
 * core evaluates the radial functions at β = 0, γ = ρ, where the problem splits
 * into SH (u along x) and P-SV (v along y, w along z, z downwards):
 *
 *   q11 = u per unit x-load (SH)        q22 = v per unit y-load (P-SV)
 *   q23 = v per unit z-load (P-SV)      q32 = w per unit y-load (P-SV)
 *   q33 = w per unit z-load (P-SV)
 *
 * and rv_ground_rotate() gives the full 3×3 Q(β, γ, ω). Units: m³/N (the
 * double Fourier transform of displacement in m per unit point force in N).
 *
 * Evaluation uses a direct-stiffness method with normalised exponentials, so it
 * stays bounded for thick layers and large wavenumbers, and a basis that stays
 * independent as ω → 0 (the static degeneracy), so ω = 0 is an ordinary point.
 * Damping is hysteretic, E(1 + iη sgn ω), or per material causal, E·M(ω)/E
 * with the constant-Q standard-linear-solid fit of rv_damping.h; either way
 * one complex factor multiplies E, so λ and μ share it. Negative ω gives the
 * conjugate-symmetric values real time signals need.
 *
 * Ownership: rv_ground_create() copies the description; the ground is immutable
 * and may be shared by threads. Each thread evaluates with its own
 * rv_ground_work.
 */
#ifndef RV_GROUND_H
#define RV_GROUND_H

#include "../rv_common.h"
#include "rv_damping.h"

/* How a material's loss factor enters its modulus (MODEL.md §1). */
typedef enum {
    RV_DAMPING_HYSTERETIC = 0, /* E(1 + iη sgn ω): the thesis's constant loss, not causal */
    RV_DAMPING_CAUSAL = 1      /* band-limited constant Q (rv_damping.h): E·M(ω), causal */
} rv_damping_model;

/* One layer, or the base (thickness ignored). Moduli in Pa, density kg/m³.
 * damping is last so that positional initialisers {h, E, ν, ρ, η} and zeroed
 * structs mean hysteretic. For RV_DAMPING_CAUSAL, youngs_modulus is Re M at
 * RV_DAMPING_F_REF (10 Hz) and η ≤ RV_DAMPING_MAX_ETA (0.5). */
typedef struct {
    double thickness;         /* m, > 0 */
    double youngs_modulus;    /* Pa, > 0 */
    double poisson_ratio;     /* -1 < ν < 0.5 */
    double density;           /* kg/m³, > 0 */
    double loss_factor;       /* η ≥ 0 */
    rv_damping_model damping; /* 0: hysteretic */
} rv_layer;

typedef enum { RV_BASE_HALFSPACE = 0, RV_BASE_RIGID = 1 } rv_base_type;

typedef struct {
    size_t n_layers;        /* may be 0 for a homogeneous half-space */
    const rv_layer *layers; /* top first */
    rv_base_type base_type;
    rv_layer base;          /* used when base_type == RV_BASE_HALFSPACE */
} rv_ground_desc;

/* Hard size limit; grounds beyond it are refused with RV_ERANGE. */
#define RV_GROUND_MAX_LAYERS 200

typedef struct rv_ground rv_ground;
typedef struct rv_ground_work rv_ground_work;

/* Validates and copies desc. Returns RV_EINVAL for a rule broken (see
 * rv_ground_check), RV_ERANGE for too many layers. */
rv_status rv_ground_create(const rv_ground_desc *desc, rv_ground **out);
void rv_ground_destroy(rv_ground *ground);

/* Checks desc without creating. On RV_EINVAL, *bad_layer is the index of the
 * offending layer (n_layers for the base, -1 for the whole) and *rule a static
 * text naming the field and the rule. Either pointer may be NULL. */
rv_status rv_ground_check(const rv_ground_desc *desc, long *bad_layer, const char **rule);

/* Converts wave speeds (m/s) and density to youngs_modulus, poisson_ratio and
 * density of *inout (thickness and loss_factor are left as they are). Needs
 * c_s > 0 and c_p > (2/√3)·c_s (that is ν > -1); ν < 0.5 holds for any finite c_p. */
rv_status rv_layer_from_wave_speeds(double shear_wave_speed, double compression_wave_speed,
                                    double density, rv_layer *inout);

size_t rv_ground_layer_count(const rv_ground *ground);
rv_base_type rv_ground_base_type(const rv_ground *ground);
/* Layer j (0-based); j == layer count gives the half-space. NULL when out of
 * range and for j == layer count on a rigid base. */
const rv_layer *rv_ground_layer(const rv_ground *ground, size_t j);
/* The complex factor on E (and on λ, μ) of layer j (j == count: the
 * half-space) at omega rad/s: 1 + iη sgn ω for a hysteretic material, the
 * fitted M(ω)/E for a causal one. 0 when j is out of range or the rigid base. */
rv_complex rv_ground_modulus_factor(const rv_ground *ground, size_t j, double omega);
/* Undamped shear / compression / Rayleigh speeds of layer j (j == count: base);
 * for a causal material those of E, the modulus at the reference frequency. */
double rv_layer_shear_speed(const rv_layer *layer);
double rv_layer_compression_speed(const rv_layer *layer);
double rv_layer_rayleigh_speed(const rv_layer *layer);

rv_status rv_ground_work_create(const rv_ground *ground, rv_ground_work **out);
void rv_ground_work_destroy(rv_ground_work *work);

/* The radial functions at one (ρ, ω) and receiver depth z ≥ 0. Stresses are per
 * unit point load, in the radial frame (x ⟂ wave, y along the wave, z down):
 * s_ab_j is σ_ab due to a unit load along j (1 = x: SH; 2 = y, 3 = z: P-SV). */
typedef struct {
    rv_complex q11, q22, q23, q32, q33;
    rv_complex s_xz_1, s_xy_1;
    rv_complex s_yz_2, s_zz_2, s_yy_2, s_xx_2;
    rv_complex s_yz_3, s_zz_3, s_yy_3, s_xx_3;
} rv_ground_radial;

/* Which parts to compute (bit mask); fewer is faster. */
enum {
    RV_GROUND_PSV = 1,    /* q22, q23, q32, q33 */
    RV_GROUND_SH = 2,     /* q11 */
    RV_GROUND_STRESS = 4, /* the s_* fields for the parts asked */
    RV_GROUND_ALL = 7
};

/* Evaluates at rho ≥ 0 (rad/m), omega (rad/s, any sign), depth z ≥ 0 (m).
 * RV_ESINGULAR at rho = 0 with omega = 0 (the static load has no transform
 * there). Fields not asked for are left untouched. */
rv_status rv_ground_eval(const rv_ground *ground, rv_ground_work *work, double rho, double omega,
                         double z, unsigned parts, rv_ground_radial *out);

/* The same at a complex ρ², for wavenumber contours deformed off the real
 * axis (β² + γ² with complex γ). The functions depend on ρ only through ρ²
 * (q23, q32 as ρ times an even function; they are returned for ρ = √ρ² on the
 * principal branch), and the vertical wavenumbers keep Re α ≥ 0: the caller
 * keeps the contour inside the strip where that is the analytic continuation
 * (below the nearest branch point or pole). */
rv_status rv_ground_eval_complex(const rv_ground *ground, rv_ground_work *work, rv_complex rho2,
                                 double omega, double z, unsigned parts, rv_ground_radial *out);

/* Vectorised over rho: out[i] for rho[i]. Stops at the first point that fails
 * and returns its status; the points before it are written, the rest not. */
rv_status rv_ground_eval_n(const rv_ground *ground, rv_ground_work *work, size_t n,
                           const double *rho, double omega, double z, unsigned parts,
                           rv_ground_radial *out);

/* The full 3×3 transformed flexibility Q[i][j] (displacement i per unit load j,
 * i, j = x, y, z) at (β, γ) from the radial functions at ρ = √(β²+γ²)
 * (MODEL.md §2). At β = γ = 0 the limit along γ is taken. */
void rv_ground_rotate(const rv_ground_radial *radial, double beta, double gamma,
                      rv_complex q[3][3]);

/* Dispersion functions (MODEL.md §3): a real function of real k for the
 * undamped ground whose sign changes bracket the modes — and the poles
 * rv_ground_dispersion_function reports via *pole_hint (large magnitude).
 * Loss factors are ignored. type: RV_GROUND_PSV or RV_GROUND_SH. The value is
 * scaled by positive factors only, so its sign is that of det K_global. */
rv_status rv_ground_dispersion_function(const rv_ground *ground, rv_ground_work *work,
                                        unsigned type, double k, double omega, double *value);

/* Mode shape at a root (k, ω) of the undamped dispersion function: the
 * displacement at depths z[0..n-1], normalised to unit maximum modulus over
 * those depths. PSV: u[2i] = v, u[2i+1] = w (v imaginary-phase relative to w);
 * SH: u[i] = u_x. */
rv_status rv_ground_mode_shape(const rv_ground *ground, rv_ground_work *work, unsigned type,
                               double k, double omega, size_t n, const double *z, rv_complex *u);

#endif
