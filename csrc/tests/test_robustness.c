/* Faults the review of issue 16 found, kept fixed, in both builds:
 *   - init refuses settings whose first steps overflow the build's type (LMS mu, RLS p0 and lambda,
 *     FIR taps, band-pass coefficients, Kalman variances, IQ gains);
 *   - one bad sample (a 2^20 jump, a 2^62 spike) does not leave an adaptive stripper at NaN for
 *     good: the stripper whose state blew up is re-initialised, the event counted, the output stays
 *     finite and the stripping works again afterwards;
 *   - the moving average's window sum does not wrap at absurd rates. */
#include "rlgd_test.h"

#define NTAPS 81
#define NSAMP 16000
#define JUMP_AT 4000

static rlgd_demod dm;
static rlgd_count z[NSAMP];
static double truth[NSAMP];
static double zl[NSAMP], st[NSAMP], g[2 * NSAMP];

static int all_finite(const double *x, int n)
{
    int i;
    for (i = 0; i < n; ++i)
        if (!isfinite(x[i])) return 0;
    return 1;
}

/* A ramp with a 500-pulse dither at 343 Hz and, from JUMP_AT on, a step of `jump` pulses (`spike`:
 * only at that one sample). */
static void make_record(double jump, int spike)
{
    const double pi = 3.14159265358979323846;
    int i;
    for (i = 0; i < NSAMP; ++i) {
        const double t = i / 4000.0;
        const double step = (i == JUMP_AT || (!spike && i > JUMP_AT)) ? jump : 0.0;
        truth[i] = 0.8 * i + step;
        z[i] = (rlgd_count)floor(0.8 * i + 500.0 * sin(2 * pi * 343.0 * t + 1.0) + 0.37) +
               (rlgd_count)step;
    }
}

/* Worst |stripped - truth| over the last quarter of the record, pulses. */
static double late_error(const double *out)
{
    double worst = 0;
    int i;
    for (i = 3 * NSAMP / 4; i < NSAMP; ++i) worst = fmax(worst, fabs(out[i] - truth[i]));
    return worst;
}

static void check_refusals(void)
{
    const double big = sizeof(rlgd_real) == 4 ? 1e39 : 1.7e308;
    double h[NTAPS];
    double sos[4][6];
    int i, j;
    {
        rlgd_lms s;
        rlgd_lms_config c = rlgd_lms_default_config;
        c.mu = sizeof(rlgd_real) == 4 ? 1e39 : 1e300;
        CHECK(rlgd_lms_init(&s, &c) == RLGD_ERR_RANGE);
        c.mu = 1.0; /* large, but its first steps are finite: accepted (it may be unstable) */
        CHECK(rlgd_lms_init(&s, &c) == RLGD_OK);
    }
    {
        rlgd_rls s;
        rlgd_rls_config c = rlgd_rls_default_config;
        c.p0 = sizeof(rlgd_real) == 4 ? 1e39 : 1e300;
        CHECK(rlgd_rls_init(&s, &c) == RLGD_ERR_RANGE);
        c = rlgd_rls_default_config;
        c.lambda = 1e-46; /* 0 in float; in double finite, and so is P / lambda */
        CHECK(rlgd_rls_init(&s, &c) == (sizeof(rlgd_real) == 4 ? RLGD_ERR_RANGE : RLGD_OK));
        c.lambda = 1e-300;
        CHECK(rlgd_rls_init(&s, &c) == RLGD_ERR_RANGE);
        c.lambda = 0.5;
        CHECK(rlgd_rls_init(&s, &c) == RLGD_OK);
    }
    {
        rlgd_fir f;
        rlgd_test_lowpass(h, NTAPS, 100.0 / 4000.0);
        CHECK(rlgd_fir_init(&f, h, NTAPS) == RLGD_OK);
        h[3] = big;
        CHECK(rlgd_fir_init(&f, h, NTAPS) == RLGD_ERR_RANGE);
    }
    {
        rlgd_bandpass bp;
        for (i = 0; i < 4; ++i)
            for (j = 0; j < 6; ++j) sos[i][j] = rlgd_test_sos[i][j];
        CHECK(rlgd_bandpass_init(&bp, &sos[0][0], 4) == RLGD_OK);
        for (j = 0; j < 3; ++j) sos[1][j] *= big / 4; /* still a zero at z = 1 in section 0 */
        CHECK(rlgd_bandpass_init(&bp, &sos[0][0], 4) == RLGD_ERR_RANGE);
    }
    {
        rlgd_kalman kf;
        rlgd_kalman_config c = rlgd_kalman_default_config;
        c.p3 = sizeof(rlgd_real) == 4 ? 1e38 : 1e308; /* 4 P22 overflows at the first predict */
        CHECK(rlgd_kalman_init(&kf, &c) == RLGD_ERR_RANGE);
        c = rlgd_kalman_default_config;
        c.p4 = sizeof(rlgd_real) == 4 ? 1e38 : 1e308;
        CHECK(rlgd_kalman_init(&kf, &c) == RLGD_ERR_RANGE);
        c = rlgd_kalman_default_config;
        c.p3 = 1e30; /* representable and its first steps are finite in either build */
        CHECK(rlgd_kalman_init(&kf, &c) == RLGD_OK);
        rlgd_kalman_step(&kf, 0, 0, 0);
        CHECK(isfinite(kf.P[7]) && isfinite(kf.x[2]));
    }
    {
        rlgd_iqkf kf;
        rlgd_iqkf_config c = rlgd_test_iq_config();
        double gain[RLGD_IQ_MAX_STATES] = {0};
        gain[0] = 0.5;
        CHECK(rlgd_iqkf_init(&kf, &c, gain, rlgd_iqkf_num_states(&c)) == RLGD_OK);
        gain[1] = big;
        CHECK(rlgd_iqkf_init(&kf, &c, gain, rlgd_iqkf_num_states(&c)) == RLGD_ERR_RANGE);
    }
}

/* A 2^20 jump (and a 2^40 spike) through every stripper with the band-pass reference, zero lag and
 * stripping alone: finite output, a recovery counted where the state blew up, and the stripping
 * back to its accuracy in the last quarter. */
static void check_recovery(void)
{
    double h[NTAPS];
    int m, zlag, kind;
    rlgd_test_lowpass(h, NTAPS, 100.0 / 4000.0);
    for (kind = 0; kind < 3; ++kind) {
        const double jump = kind == 0 ? 1048576.0 : kind == 1 ? 1099511627776.0 : 4.6e18;
        make_record(jump, kind != 0);
        for (m = RLGD_METHOD_KALMAN; m <= RLGD_METHOD_NOTCH; ++m) {
            for (zlag = 0; zlag < 2; ++zlag) {
                rlgd_demod_config cfg = rlgd_demod_default_config;
                double err;
                int fin;
                cfg.method = m;
                cfg.zero_lag = zlag;
                CHECK(rlgd_demod_init(&dm, &cfg, h, NTAPS, &rlgd_test_sos[0][0], 4) == RLGD_OK);
                rlgd_demod_process(&dm, z, 0, NSAMP, zl, 0, st, g);
                fin = all_finite(zl, NSAMP) && all_finite(st, NSAMP) && all_finite(g, 2 * NSAMP);
                err = late_error(st);
                printf("method %d zero_lag %d jump %.3g%s: finite %d, recoveries %lld, late "
                       "stripping error %.3g pulses\n",
                       m, zlag, jump, kind ? " (one sample)" : "", fin,
                       (long long)rlgd_demod_recoveries(&dm), err);
                CHECK(fin);
                /* a float holds counts 2^40 apart only to ~2^16: judge the stripping on the jump
                 * that a float can carry exactly; after a 2^62 spike the band-pass reference itself
                 * rings above the dither for longer than the record (its poles at radius 0.997):
                 * only finiteness can be asked of the stripper then */
                if (kind == 0 || (kind == 1 && sizeof(rlgd_real) == 8)) CHECK(err < 3.0);
            }
        }
    }
    /* The parts alone, as a firmware would call them: LMS after a 2^20 jump in its increment. */
    {
        rlgd_lms s;
        rlgd_lms_config c = rlgd_lms_default_config;
        rlgd_bandpass bp;
        int i, fin = 1;
        make_record(1048576.0, 0);
        CHECK(rlgd_lms_init(&s, &c) == RLGD_OK);
        CHECK(rlgd_bandpass_init(&bp, &rlgd_test_sos[0][0], 4) == RLGD_OK);
        for (i = 0; i < NSAMP; ++i) {
            const rlgd_real dz = i ? (rlgd_real)(z[i] - z[i - 1]) : 0;
            const rlgd_real a = rlgd_bandpass_step_increment(&bp, dz);
            const rlgd_real d = rlgd_lms_step(&s, a, dz);
            fin &= isfinite(d) && isfinite(s.w[0]) && isfinite(s.w[1]);
        }
        printf("lms alone after a 2^20 jump: finite %d, recoveries %lld, gains %.4f %.4f\n", fin,
               (long long)s.recoveries, (double)s.w[0], (double)s.w[1]);
        CHECK(fin);
        CHECK(s.recoveries >= 1);
    }
    /* The notch alone: spikes of +-2^62 pulses (float: v^2 overflows) leave it finite and tracking. */
    {
        rlgd_notch s;
        rlgd_notch_config c = rlgd_notch_default_config;
        int i, fin = 1;
        CHECK(rlgd_notch_init(&s, &c) == RLGD_OK);
        for (i = 0; i < 8000; ++i) {
            const rlgd_real dz = i == 3000 ? (rlgd_real)4.6e18 : i == 3001 ? (rlgd_real)-4.6e18 : 0;
            fin &= isfinite(rlgd_notch_step(&s, dz));
        }
        fin &= isfinite(s.c) && isfinite(s.power);
        printf("notch alone after +-2^62 spikes: finite %d, recoveries %lld, %.3f Hz\n", fin,
               (long long)s.recoveries, rlgd_notch_frequency_hz(&s));
        CHECK(fin);
        CHECK(fabs(rlgd_notch_frequency_hz(&s) - 343.0) <= 20.0 + 1e-6);
    }
}

/* The moving average at 2^58 pulses/sample: the window's sum of differences is 55 * 2^58 > 2^63,
 * yet the output is the exact half-period lag of the ramp. */
static void check_moving_average_rate(void)
{
    static rlgd_moving_average m;
    rlgd_moving_average_config cfg;
    const double rate = 288230376151711744.0; /* 2^58 */
    double worst = 0;
    int i;
    cfg.period_samples = 4000.0 / 343.0;
    CHECK(rlgd_moving_average_init(&m, &cfg) == RLGD_OK);
    for (i = 0; i < 200; ++i) {
        const rlgd_count zc = (rlgd_count)((uint64_t)i * ((uint64_t)1 << 58)); /* wraps mod 2^64 */
        const double y = (double)rlgd_moving_average_step(&m, zc);
        if (i > 20) worst = fmax(worst, fabs(y + rate * cfg.period_samples / 2) / rate);
    }
    printf("moving average at 2^58 pulses/sample: worst error %.3g periods' worth of rate\n", worst);
    CHECK(worst < 1e-5);
}

int main(void)
{
    check_refusals();
    check_recovery();
    check_moving_average_rate();
    return rlgd_test_report("test_robustness");
}
