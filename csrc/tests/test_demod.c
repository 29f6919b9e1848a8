/* rlgd_demod: KALMAN with zero lag is rlgd_pipeline bit for bit; every method: block = steps in any
 * split, the same output for a counter 2^40 higher, the FIR's exact delay, validation. */
#include "rlgd_test.h"

#define NTAPS 81
#define NSAMP 12000

static rlgd_pipeline pl;
static rlgd_iqpipe iq;
static rlgd_demod dm;
static rlgd_count z[NSAMP], z_far[NSAMP];
static double pk[NSAMP], truth[NSAMP];
static double zl[NSAMP], fir[NSAMP], st[NSAMP], g[2 * NSAMP];
static double zl2[NSAMP], fir2[NSAMP], st2[NSAMP], g2[2 * NSAMP];

int main(void)
{
    const double pi = 3.14159265358979323846;
    double h[NTAPS];
    rlgd_demod_config cfg = rlgd_demod_default_config;
    int i, m, zlag;

    rlgd_test_lowpass(h, NTAPS, 100.0 / 4000.0);
    for (i = 0; i < NSAMP; ++i) {
        const double t = i / 4000.0;
        const double dither = 500.0 * sin(2 * pi * 343.0 * t + 1.0);
        truth[i] = 0.8 * i + 300.0 * sin(2 * pi * 1.3 * t);
        z[i] = (rlgd_count)floor(truth[i] + dither + 0.37);
        z_far[i] = z[i] + ((rlgd_count)1 << 40);
        pk[i] = 0.01 * 500.0 * sin(2 * pi * 343.0 * t + 0.7); /* a phase-shifted, scaled pickoff */
    }

    /* validation */
    cfg.method = 9;
    CHECK(rlgd_demod_init(&dm, &cfg, h, NTAPS, &rlgd_test_sos[0][0], 4) == RLGD_ERR_RANGE);
    cfg.method = RLGD_METHOD_NOTCH;
    cfg.pickoff = 1;
    CHECK(rlgd_demod_init(&dm, &cfg, h, NTAPS, &rlgd_test_sos[0][0], 4) == RLGD_ERR_RANGE);
    cfg.pickoff = 0;
    cfg.zero_lag = 1;
    CHECK(rlgd_demod_init(&dm, &cfg, 0, 0, 0, 0) == RLGD_ERR_NULL);
    cfg.method = RLGD_METHOD_LMS;
    cfg.zero_lag = 0;
    cfg.yardstick = 0;
    CHECK(rlgd_demod_init(&dm, &cfg, 0, 0, &rlgd_test_sos[0][0], 4) == RLGD_OK); /* no FIR needed */

    /* KALMAN + zero lag = rlgd_pipeline, bit for bit */
    {
        int same = 1;
        rlgd_kalman_config kc = rlgd_kalman_default_config;
        cfg = rlgd_demod_default_config;
        cfg.method = RLGD_METHOD_KALMAN;
        cfg.zero_lag = 1;
        CHECK(rlgd_pipeline_init(&pl, h, NTAPS, &rlgd_test_sos[0][0], 4, &kc) == RLGD_OK);
        CHECK(rlgd_demod_init(&dm, &cfg, h, NTAPS, &rlgd_test_sos[0][0], 4) == RLGD_OK);
        rlgd_pipeline_process(&pl, z, NSAMP, zl, fir, st, g);
        rlgd_demod_process(&dm, z, 0, NSAMP, zl2, fir2, st2, g2);
        for (i = 0; i < NSAMP; ++i)
            same &= zl[i] == zl2[i] && fir[i] == fir2[i] && st[i] == st2[i] &&
                    g[2 * i] == g2[2 * i] && g[2 * i + 1] == g2[2 * i + 1];
        CHECK(same);
    }

    /* KALMAN_IQ (with the yardstick) = rlgd_iqpipe, bit for bit; and within a few pulses of the
     * truth, the same 2^40 higher, block = steps */
    {
        int same = 1, split = 1;
        double worst_far = 0, sum2 = 0;
        rlgd_demod_output o;
        const rlgd_iqkf_config iqc = rlgd_test_iq_config();
        cfg = rlgd_demod_default_config;
        cfg.method = RLGD_METHOD_KALMAN_IQ;
        CHECK(rlgd_demod_init(&dm, &cfg, h, NTAPS, 0, 0) == RLGD_ERR_RANGE); /* no gain */
        /* the same settings in Hz and seconds */
        cfg.iqkf = rlgd_test_iq_demod_settings();
        cfg.iqkf.num_gains = RLGD_IQ_MAX_STATES + 1;
        CHECK(rlgd_demod_init(&dm, &cfg, h, NTAPS, 0, 0) == RLGD_ERR_RANGE);
        cfg.iqkf.num_gains = 8;
        cfg.fs_hz = 0;
        CHECK(rlgd_demod_init(&dm, &cfg, h, NTAPS, 0, 0) == RLGD_ERR_RANGE);
        cfg.fs_hz = NAN;
        CHECK(rlgd_demod_init(&dm, &cfg, h, NTAPS, 0, 0) == RLGD_ERR_RANGE);
        cfg.fs_hz = 4000.0;
        cfg.dither_hz = 2000.0;
        CHECK(rlgd_demod_init(&dm, &cfg, h, NTAPS, 0, 0) == RLGD_ERR_RANGE);
        cfg.dither_hz = 343.0;
        cfg.iqkf.num_body_tones = 1; /* more vibration modes than tones */
        CHECK(rlgd_demod_init(&dm, &cfg, h, NTAPS, 0, 0) == RLGD_ERR_RANGE);
        cfg.iqkf.num_body_tones = -1;
        CHECK(rlgd_demod_init(&dm, &cfg, h, NTAPS, 0, 0) == RLGD_ERR_RANGE);
        cfg.iqkf.num_body_tones = 0;
        CHECK(rlgd_iqpipe_init(&iq, h, NTAPS, &iqc, rlgd_test_iq_gain8(), 8) == RLGD_OK);
        CHECK(rlgd_demod_init(&dm, &cfg, h, NTAPS, 0, 0) == RLGD_OK);
        rlgd_iqpipe_process(&iq, z, NSAMP, zl, fir, st, g, 0);
        rlgd_demod_process(&dm, z, 0, NSAMP, zl2, fir2, st2, g2);
        for (i = 0; i < NSAMP; ++i)
            same &= zl[i] == zl2[i] && fir[i] == fir2[i] && st[i] == st2[i] &&
                    g[2 * i] == g2[2 * i] && g[2 * i + 1] == g2[2 * i + 1];
        CHECK(same);
        rlgd_demod_reset(&dm);
        rlgd_demod_process(&dm, z, 0, 1234, zl2, 0, 0, 0);
        for (i = 1234; i < NSAMP; ++i) {
            rlgd_demod_step(&dm, z[i], 0, &o);
            zl2[i] = (double)o.origin + (double)o.zero_lag;
        }
        for (i = 0; i < NSAMP; ++i) split &= zl2[i] == zl[i];
        CHECK(split);
        /* without the yardstick: no FIR needed, the same zero-lag angle, NaN for the FIR */
        cfg.yardstick = 0;
        CHECK(rlgd_demod_init(&dm, &cfg, 0, 0, 0, 0) == RLGD_OK);
        rlgd_demod_process(&dm, z_far, 0, NSAMP, zl2, fir2, 0, 0);
        for (i = 0; i < NSAMP; ++i) {
            worst_far = fmax(worst_far, fabs((zl2[i] - 1099511627776.0) - zl[i]));
            if (i >= 4000) sum2 += (zl[i] - truth[i]) * (zl[i] - truth[i]);
        }
        CHECK(isnan(fir2[0]));
        printf("method KALMAN_IQ: rms error vs the truth %.3f, 2^40 offset %.3g\n",
               sqrt(sum2 / (NSAMP - 4000)), worst_far);
        CHECK(worst_far <= 1.0 / 4096);
        CHECK(sqrt(sum2 / (NSAMP - 4000)) < 1.0);
    }

    /* every method, with and without zero lag (and a pickoff for the reference-taking ones) */
    for (m = RLGD_METHOD_FIR; m <= RLGD_METHOD_NOTCH; ++m) {
        for (zlag = 0; zlag <= 2; ++zlag) {
            const int strips = m >= RLGD_METHOD_KALMAN;
            const int pickoff = zlag == 2;
            double worst_far = 0, sum2 = 0;
            int split = 1, n = 0;
            rlgd_demod_output o;
            if (!strips && zlag) continue;
            if (pickoff && m == RLGD_METHOD_NOTCH) continue;
            cfg = rlgd_demod_default_config;
            cfg.method = m;
            cfg.zero_lag = zlag == 1;
            cfg.pickoff = pickoff;
            /* LMS's step is in 1/(reference unit)^2: scale it to the 0.01-scaled pickoff */
            if (pickoff) cfg.lms.mu /= 0.01 * 0.01;
            CHECK(rlgd_demod_init(&dm, &cfg, h, NTAPS, &rlgd_test_sos[0][0], 4) == RLGD_OK);
            rlgd_demod_process(&dm, z, pk, NSAMP, zl, fir, st, g);
            /* block = steps, split anywhere */
            rlgd_demod_reset(&dm);
            rlgd_demod_process(&dm, z, pk, 777, zl2, fir2, st2, g2);
            for (i = 777; i < 2000; ++i) {
                rlgd_demod_step(&dm, z[i], (rlgd_real)pk[i], &o);
                zl2[i] = (double)o.origin + (double)o.zero_lag;
            }
            rlgd_demod_process(&dm, z + 2000, pk + 2000, NSAMP - 2000, zl2 + 2000, 0, 0, 0);
            for (i = 0; i < NSAMP; ++i) split &= zl2[i] == zl[i];
            CHECK(split);
            /* 2^40 higher: the same output, to the last bit of a double at 2^40 */
            rlgd_demod_reset(&dm);
            rlgd_demod_process(&dm, z_far, pk, NSAMP, zl2, fir2, st2, g2);
            for (i = 0; i < NSAMP; ++i) {
                worst_far = fmax(worst_far, fabs((zl2[i] - 1099511627776.0) - zl[i]));
                if (i >= 4000) {
                    const double lag = m == RLGD_METHOD_FIR || (m == RLGD_METHOD_NOTCH && !zlag)
                                           ? 40.0
                                           : (m == RLGD_METHOD_INTEGER_PERIOD ? 4000.0 / 686.0 : 0);
                    const double tl = 0.8 * (i - lag) + 300.0 * sin(2 * pi * 1.3 * (i - lag) / 4000.0);
                    sum2 += (zl[i] - tl) * (zl[i] - tl);
                    ++n;
                }
            }
            printf("method %d zero_lag %d pickoff %d: rms error vs the (delayed) truth %.3f, "
                   "2^40 offset %.3g\n", m, zlag == 1, pickoff, sqrt(sum2 / n), worst_far);
            CHECK(worst_far <= (sizeof(rlgd_real) == 8 ? 1.0 / 4096 : 1.0 / 4096));
            /* integer-period keeps the noise; everything else is within a few pulses */
            CHECK(sqrt(sum2 / n) < 6.0);
        }
    }
    return rlgd_test_report("test_demod");
}
