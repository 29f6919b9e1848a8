/* rlgd_test.h: a minimal check harness for the C tests (no framework to install). */
#ifndef RLGD_TEST_H
#define RLGD_TEST_H

#include <math.h>
#include <stdio.h>

#include "rlgdemod.h"

static int rlgd_test_failed = 0;
static int rlgd_test_passed = 0;

#define CHECK(cond)                                                                   \
    do {                                                                              \
        if (cond) {                                                                   \
            ++rlgd_test_passed;                                                       \
        } else {                                                                      \
            ++rlgd_test_failed;                                                       \
            printf("FAIL %s:%d: %s\n", __FILE__, __LINE__, #cond);                    \
        }                                                                             \
    } while (0)

#define CHECK_NEAR(a, b, tol)                                                         \
    do {                                                                              \
        const double a_ = (double)(a), b_ = (double)(b);                              \
        if (fabs(a_ - b_) <= (tol)) {                                                 \
            ++rlgd_test_passed;                                                       \
        } else {                                                                      \
            ++rlgd_test_failed;                                                       \
            printf("FAIL %s:%d: %s = %.12g, %s = %.12g, tolerance %g\n", __FILE__,    \
                   __LINE__, #a, a_, #b, b_, (double)(tol));                          \
        }                                                                             \
    } while (0)

static int rlgd_test_report(const char *name)
{
    printf("%s (%s): %d passed, %d failed\n", name,
           sizeof(rlgd_real) == 4 ? "float" : "double", rlgd_test_passed, rlgd_test_failed);
    return rlgd_test_failed ? 1 : 0;
}

/* Tolerances per build: a float carries about 7 digits. */
#ifdef RLGD_USE_FLOAT
#define TOL_PULSES 2e-2
#else
#define TOL_PULSES 1e-8
#endif

/* A deterministic pseudo-random sequence (no rand(): reproducible everywhere). */
static unsigned long long rlgd_test_lcg = 88172645463325252ULL;
static inline double rlgd_test_uniform(void)
{
    rlgd_test_lcg = rlgd_test_lcg * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(rlgd_test_lcg >> 11) / 9007199254740992.0;
}

/* A symmetric low-pass (Hamming-windowed sinc) with unit DC gain: any linear-phase taps will do. */
static inline void rlgd_test_lowpass(double *h, int n, double cutoff_ratio)
{
    const double pi = 3.14159265358979323846;
    double sum = 0;
    int i;
    for (i = 0; i < n; ++i) {
        const double m = i - (n - 1) / 2.0;
        const double sinc = m == 0 ? 2 * cutoff_ratio : sin(2 * pi * cutoff_ratio * m) / (pi * m);
        h[i] = sinc * (0.54 - 0.46 * cos(2 * pi * i / (n - 1)));
        sum += h[i];
    }
    for (i = 0; i < n; ++i) h[i] /= sum;
}

/* A 4th-order Butterworth band-pass around 343 Hz at 4 kHz (scipy.signal.butter(4, [338, 348],
 * "bandpass", fs=4000, output="sos")): the default dither reference. */
static const double rlgd_test_sos[4][6] = {
    {3.728051643262291e-09, 7.456103286524582e-09, 3.728051643262291e-09, 1.0, -1.7012139171160323, 0.9855201802536642},
    {1.0, 2.0, 1.0, 1.0, -1.7074618044427625, 0.9856640523757234},
    {1.0, -2.0, 1.0, 1.0, -1.7040002676706623, 0.9939344981836797},
    {1.0, -2.0, 1.0, 1.0, -1.7189723872188347, 0.9940795619759806},
};

/* The resonator-IQ estimator at 343 Hz, 4 kHz: body to jerk, no tones, the tracker on. The gain
 * vector comes with it from rlgdemod.iqkf in the tests that need one. */
static inline rlgd_iqkf_config rlgd_test_iq_config(void)
{
    const double pi = 3.14159265358979323846;
    rlgd_iqkf_config c;
    int i;
    c.omega = 2 * pi * 343.0 / 4000.0;
    c.body_order = 4;
    c.num_tones = 0;
    for (i = 0; i < RLGD_IQ_MAX_TONES; ++i) c.tone_mult[i] = c.tone_omega[i] = 0;
    c.track_gain = 0.05;
    c.track_block = 32;
    c.track_limit = 2 * pi * 20.0 / 4000.0;
    c.num_body_tones = 0;
    return c;
}

/* rlgdemod.methods.kalman_iq.design_iqkf(4000, 343, iq_max_harmonic=1, iq_q_body=3e-5): the
 * steady-state gain of rlgd_test_iq_config's model (body order 4, no tones: 8 states), whose
 * innovation std is 0.534 pulses. */
static inline const double *rlgd_test_iq_gain8(void)
{
    static const double gain8[8] = {
        0.26267440381639096, 0.0278806902963503, 0.0017700553595946784, 5.618756104543081e-05,
        0.4450068909767605, -0.4312322431237034, 0.019021263275709303, -0.01843248317217508};
    return gain8;
}

/* rlgd_test_iq_config's model and rlgd_test_iq_gain8 as rlgd_demod's KALMAN_IQ settings, in Hz
 * and seconds (343 Hz at 4 kHz, tracking every 32 samples within 20 Hz, gain 0.05). */
static inline rlgd_demod_iqkf_settings rlgd_test_iq_demod_settings(void)
{
    const rlgd_iqkf_config iqc = rlgd_test_iq_config();
    rlgd_demod_iqkf_settings c = rlgd_demod_default_config.iqkf;
    int i;
    c.body_order = iqc.body_order;
    c.num_tones = 0;
    c.track_gain = iqc.track_gain;
    c.track_interval_s = 32 / 4000.0;
    c.track_limit_hz = 20.0;
    for (i = 0; i < 8; ++i) c.gain[i] = rlgd_test_iq_gain8()[i];
    c.num_gains = 8;
    return c;
}

/* The spin-up record of the zero-lag tests: 2 s static, then a 0.25 s spin-up to 2 pulses/sample
 * (~13 deg/s at 0.466"), dither 500 pulses at 343 Hz, 4 kHz; counts floor(angle + offset), the
 * same counts 2^40 higher in z_far, the body angle in truth. */
static inline void rlgd_test_spin_up(rlgd_count *z, rlgd_count *z_far, double *truth, int n,
                                     double offset)
{
    const double pi = 3.14159265358979323846, ramp = 1000.0; /* samples of spin-up */
    int i;
    for (i = 0; i < n; ++i) {
        const double t = i / 4000.0;
        const double body = t < 2.0 ? 0.0
                            : (i - 8000 < ramp) ? (i - 8000.0) * (i - 8000.0) / ramp
                                                : 2.0 * (i - 8000 - ramp) + ramp;
        truth[i] = body;
        z[i] = (rlgd_count)floor(body + 500.0 * sin(2 * pi * 343.0 * t + 1.0) + offset);
        z_far[i] = z[i] + ((rlgd_count)1 << 40);
    }
}

/* hand-checked values: exact but for rounding, relative to the build's type */
#define TOL_REL (sizeof(rlgd_real) == 8 ? 1e-12 : 1e-6)

/* The zero-lag output's error against the truth from sample `from` to n (RMS and max, pulses) and
 * the FIR's max beside it (it lags: the zero-lag output must not), printed and returned. */
static inline void rlgd_test_error_after(const double *zero_lag, const double *fir,
                                         const double *truth, int from, int n, double *rms,
                                         double *worst, double *fir_worst)
{
    double sum2 = 0;
    int i;
    *worst = *fir_worst = 0;
    for (i = from; i < n; ++i) {
        const double e = zero_lag[i] - truth[i];
        sum2 += e * e;
        *worst = fmax(*worst, fabs(e));
        *fir_worst = fmax(*fir_worst, fabs(fir[i] - truth[i]));
    }
    *rms = sqrt(sum2 / (n - from));
    printf("zero-lag error after sample %d: rms %.3f, max %.3f pulses; FIR alone max %.1f\n", from,
           *rms, *worst, *fir_worst);
}

/* A stripper's step on its own state (the LMS and RLS tests wrap theirs in one of these). */
typedef rlgd_real (*rlgd_test_step)(void *state, rlgd_real a, rlgd_real dz);

/* The record the LMS and RLS strippers are both held to: a counter at 2^40 turning at 3
 * pulses/sample, dither 400 sin(), a pickoff of 0.5 x the dither. Runs `step` over its n samples
 * from the state as it is, then checks that the gains `w` went to (2, 0) and the stripped angle to
 * the truth (within the rounding) over the second half. */
static inline void rlgd_test_strip_pickoff(const char *name, rlgd_test_step step, void *state,
                                           const rlgd_real *w, int n)
{
    const double pi = 3.14159265358979323846;
    const rlgd_count origin = (rlgd_count)1 << 40;
    rlgd_count prev = origin;
    double worst = 0;
    int i;
    for (i = 0; i < n; ++i) {
        const double dither = 400.0 * sin(2 * pi * 343.0 * i / 4000.0 + 0.3);
        const rlgd_count z = origin + (rlgd_count)floor(3.0 * i + dither + 0.5);
        const rlgd_real dz = i ? (rlgd_real)(z - prev) : 0;
        const double d = (double)step(state, (rlgd_real)(0.5 * dither), dz);
        if (i >= n / 2) worst = fmax(worst, fabs((double)(z - origin) - d - 3.0 * i));
        prev = z;
    }
    printf("%s: gains %.6f %.6f, worst stripped error %.3f pulses\n", name, (double)w[0],
           (double)w[1], worst);
    CHECK_NEAR(w[0], 2.0, 2e-3);
    CHECK_NEAR(w[1], 0.0, 2e-3);
    CHECK(worst < 1.5); /* quantisation: the dither is stripped, the rounding stays */
}

#endif /* RLGD_TEST_H */
