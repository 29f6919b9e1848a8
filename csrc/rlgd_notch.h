/* rlgd_notch.h: adaptive notch on the dither frequency (the stripper of "strip first, then filter").
 *
 * A second-order notch made of an allpass, H(z) = (1 + A(z)) / 2, with the allpass as a two-stage
 * lattice (Regalia's parametrisation):
 *     A(z) = (rho + c (1+rho) z^-1 + z^-2) / (1 + c (1+rho) z^-1 + rho z^-2)
 * The notch sits exactly at cos(w0) = -c whatever rho; rho = (1 - tan(pi B/fs)) / (1 + tan(pi B/fs))
 * sets its -3 dB width B. H(1) = 1 exactly: the body angle passes with unit gain.
 *
 * What is removed is the complementary band-pass, d = (1 - A)/2 Z = (1-rho)/2 (1 - z^-2)/D(z) Z,
 * with D the allpass's denominator. So the lattice is driven by the exact two-sample increment
 *     v(k)  = Z(k) - Z(k-2)
 *     f1    = v(k) - rho b1(k-1),   f0 = f1 - c b0(k-1)     (f0 = v / D)
 *     b1(k) = c f0 + b0(k-1),       b0(k) = f0
 *     d(k)  = (1 - rho)/2 f0(k),    s(k) = Z(k) - d(k)   (the notched angle, zero lag)
 * and nothing depends on the counter's absolute value.
 *
 * Frequency tracking (a Gauss-Newton step on c for the notch output's power, on first differences
 * so that a constant rate leaves no bias):
 *     y(k)   = v(k) - (1-rho)/2 (f0(k) - f0(k-2))            the notch output of v
 *     psi(k) = [f0(k-1) - f0(k-3)] - c (1+rho) psi(k-1) - rho psi(k-2)
 *     phi(k) = (1 - rho^2)/2 psi(k)                           dy/dc (frozen c)
 *     ey = y(k) - y(k-1),  ephi = phi(k) - phi(k-1)
 *     Pw  <- Pw + 0.01 (ephi^2 - Pw)                          gradient power, smoothed
 *     c   <- c - mu ey ephi / (Pw + 1e-9),  clamped to dither_hz +- track_hz
 * mu = 0 gives a fixed notch at dither_hz.
 */
#ifndef RLGD_NOTCH_H
#define RLGD_NOTCH_H

#include "rlgd_types.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    double fs_hz;        /* sample rate, Hz (> 0) */
    double dither_hz;    /* initial notch frequency, Hz (0 < dither_hz < fs/2) */
    double bandwidth_hz; /* -3 dB width of the notch, Hz (0 < bandwidth < fs/2) */
    double mu;           /* normalised frequency-tracking step, dimensionless, 0 <= mu < 1 */
    double track_hz;     /* the notch may move this far from dither_hz, Hz (>= 0) */
} rlgd_notch_config;

extern const rlgd_notch_config rlgd_notch_default_config;

typedef struct {
    rlgd_notch_config config;
    rlgd_real mu;             /* config.mu in the build's type (converted once in init) */
    rlgd_real rho;            /* outer lattice coefficient (bandwidth) */
    rlgd_real c;              /* inner lattice coefficient, -cos(w0) (tracked) */
    rlgd_real c0;             /* -cos(2 pi dither_hz / fs) */
    rlgd_real c_lo, c_hi;     /* tracking range of c */
    rlgd_real dz1;            /* Z(k-1) - Z(k-2), pulses */
    rlgd_real f0_1, f0_2, f0_3; /* f0(k-1), f0(k-2), f0(k-3) */
    rlgd_real b1_1;           /* b1(k-1) */
    rlgd_real y1;             /* y(k-1) */
    rlgd_real psi1, psi2;     /* psi(k-1), psi(k-2) */
    rlgd_real phi1;           /* phi(k-1) */
    rlgd_real power;          /* Pw */
    int64_t recoveries;       /* times the state blew up and was re-initialised (rlgd_notch_step) */
} rlgd_notch;

rlgd_status rlgd_notch_init(rlgd_notch *s, const rlgd_notch_config *config);
/* (the checked init, reset, step and process: every object's shape, rlgdemod.h) */
rlgd_status rlgd_notch_init_checked(uint64_t build_key, size_t object_size, rlgd_notch *s,
                                    const rlgd_notch_config *config);
#ifndef RLGD_BUILDING_CORE
#define rlgd_notch_init(s, config) \
    rlgd_notch_init_checked(RLGD_BUILD_KEY, sizeof(rlgd_notch), s, config)
#endif
void rlgd_notch_reset(rlgd_notch *s);

/* One sample: dz = Z(k) - Z(k-1) (0 on the first sample). Returns d(k) = Z(k) - s(k), pulses.
 * A d(k) or tracked frequency that is not finite, or a d(k) beyond RLGD_DITHER_LIMIT (a spike of
 * 2^62 pulses), resets the notch to its initial frequency with this sample's increment as its past,
 * returns 0 for this sample and counts one recovery. */
rlgd_real rlgd_notch_step(rlgd_notch *s, rlgd_real dz);

/* Block form, a loop of rlgd_notch_step: dz (n) in, d (n) out. */
void rlgd_notch_process(rlgd_notch *s, const double *dz, int64_t n, double *d);

/* The notch's current frequency, Hz. */
double rlgd_notch_frequency_hz(const rlgd_notch *s);

#ifdef __cplusplus
}
#endif

#endif /* RLGD_NOTCH_H */
