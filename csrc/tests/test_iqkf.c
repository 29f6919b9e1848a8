/* rlgd_iqkf / rlgd_iqpipe: validation, zero latency on a synthetic dithered spin-up, independence of
 * the counter's absolute value, block = steps in any split, frequency tracking of an offset dither.
 * The gain is rlgd_test_iq_gain8() (rlgd_test.h: body order 4, no tones, 8 states). */
#include "rlgd_test.h"

#define NTAPS 81
#define NSAMP 16000

/* Agility for the same design: its steady-state prior covariance (P, symmetric) and process noise
 * (rlgdemod's design_iqkf(...).agility["p_quiet"], ["q"]). */
static const double p8[64] = {
    0.09637661488733464, 0.010908241030841231, 0.0007235751895871541, 2.388712839386689e-05, -0.021494189433663043, -0.08970591682528997, -0.0011979510434444503, -0.0037217527241384927,
    0.010908241030841231, 0.001545138789707452, 0.00011794582932147575, 4.433116931675967e-06, -0.002960098073704458, -0.009225236167957708, -0.00015395170294618037, -0.00037791320447551834,
    0.0007235751895871541, 0.00011794582932147575, 1.03125043492323e-05, 4.6076294640373227e-07, -0.0002189731553273923, -0.0005687559900719639, -1.0969040715455553e-05, -2.3074072414125806e-05,
    2.388712839386689e-05, 4.433116931675967e-06, 4.6076294640373227e-07, 2.9252357603618172e-08, -7.869348243696486e-06, -1.740400116318425e-05, -3.8232944034356227e-07, -6.993710465897992e-07,
    -0.021494189433663043, -0.002960098073704458, -0.0002189731553273923, -7.869348243696486e-06, 0.14835540946799364, -0.03322846821476169, 0.00662047531144873, -0.0015329238907601794,
    -0.08970591682528997, -0.009225236167957708, -0.0005687559900719639, -1.740400116318425e-05, -0.03322846821476169, 0.2375549544871018, -0.001118291567973765, 0.01045274187861826,
    -0.0011979510434444503, -0.00015395170294618037, -1.0969040715455553e-05, -3.8232944034356227e-07, 0.00662047531144873, -0.001118291567973765, 0.0023574930167383134, -5.260442052124342e-05,
    -0.0037217527241384927, -0.00037791320447551834, -2.3074072414125806e-05, -6.993710465897992e-07, -0.0015329238907601794, 0.01045274187861826, -5.260442052124342e-05, 0.00252155363254476};
static const double q8[8] = {0.0, 0.0, 0.0, 9e-10, 0.04000000000000001, 0.04000000000000001, 0.0001, 0.0001};
static const double inflate8[8] = {900.0, 900.0, 400.0, 4.0, 0, 0, 0, 0};

static rlgd_iqpipe p, quiet;
static rlgd_count z[NSAMP], z_far[NSAMP];
static double truth[NSAMP], zl[NSAMP], fir[NSAMP], st[NSAMP], ph[2 * NSAMP], om[NSAMP];
static double zl2[NSAMP], fir2[NSAMP], st2[NSAMP], ph2[2 * NSAMP];

/* A shock: at rest, then at 2.5 s the rate ramps to 400 pulses/sample in 20 samples (200 deg/s at
 * 4 kHz and 0.466 arcsec/pulse, a 5 ms rise), holds 40 samples and ramps back; dither 500 pulses. */
static void test_agility(const double *h)
{
    const double pi = 3.14159265358979323846, r = 1.0 / 12.0;
    rlgd_iqkf_config cfg = rlgd_test_iq_config();
    double rate = 0, angle = 0, worst = 0, worst_quiet = 0, after = 0, sum2 = 0, asym[64];
    int i, n = 0;
    for (i = 0; i < NSAMP; ++i) {
        const int k = i - 10000;
        const double target = k < 0 ? 0 : k < 20 ? 20.0 * (k + 1) : k < 60 ? 400.0
                              : k < 80 ? 400.0 - 20.0 * (k - 59) : 0.0;
        angle += 0.5 * (rate + target);
        rate = target;
        truth[i] = angle;
        z[i] = (rlgd_count)floor(angle + 500.0 * sin(2 * pi * 343.0 * i / 4000.0 + 1.0) + 0.5);
    }
    CHECK(rlgd_iqpipe_init(&quiet, h, NTAPS, &cfg, rlgd_test_iq_gain8(), 8) == RLGD_OK);
    CHECK(rlgd_iqpipe_init(&p, h, NTAPS, &cfg, rlgd_test_iq_gain8(), 8) == RLGD_OK);
    /* validation */
    CHECK(rlgd_iqpipe_set_agility(0, 1, p8, 64, q8, inflate8, 0, 8, r, 5.0, 1e-4, 16384, 206, 16,
                                  30.0, 35, 15.0) == RLGD_ERR_NULL);
    CHECK(rlgd_iqpipe_set_agility(&p, 1, 0, 64, q8, inflate8, 0, 8, r, 5.0, 1e-4, 16384, 206, 16,
                                  30.0, 35, 15.0) == RLGD_ERR_NULL);
    CHECK(rlgd_iqpipe_set_agility(&p, 1, p8, 64, q8, inflate8, 0, 7, r, 5.0, 1e-4, 16384, 206, 16,
                                  30.0, 35, 15.0) == RLGD_ERR_RANGE);
    CHECK(rlgd_iqpipe_set_agility(&p, 1, p8, 64, q8, inflate8, 0, 8, r, 0.0, 1e-4, 16384, 206, 16,
                                  30.0, 35, 15.0) == RLGD_ERR_RANGE);
    CHECK(rlgd_iqpipe_set_agility(&p, 1, p8, 64, q8, inflate8, 0, 8, r, NAN, 1e-4, 16384, 206, 16,
                                  30.0, 35, 15.0) == RLGD_ERR_RANGE);
    CHECK(rlgd_iqpipe_set_agility(&p, 1, p8, 64, q8, inflate8, 0, 8, r, 5.0, 1e-4, 16384, -1, 16,
                                  30.0, 35, 15.0) == RLGD_ERR_RANGE);
    CHECK(rlgd_iqpipe_set_agility(&p, 1, p8, 64, q8, inflate8, 0, 8, r, 5.0, 1e-4, 16384, 206, 0,
                                  30.0, 35, 15.0) == RLGD_ERR_RANGE);
    CHECK(rlgd_iqpipe_set_agility(&p, 1, p8, 64, q8, inflate8, 0, 8, r, 5.0, 1e-4, 16384, 206, 16,
                                  30.0, 0, 15.0) == RLGD_ERR_RANGE);
    CHECK(rlgd_iqpipe_set_agility(&p, 1, p8, 64, q8, inflate8, 0, 8, r, 5.0, 1e-4, 16384, 206, 16,
                                  30.0, RLGD_IQ_MAX_WINDOW + 1, 15.0) == RLGD_ERR_RANGE);
    CHECK(rlgd_iqpipe_set_agility(&p, 1, p8, 64, q8, inflate8, 0, 8, r, 5.0, 1e-4, 16384, 206, 16,
                                  30.0, 35, 0.0) == RLGD_ERR_RANGE);
    {
        double bad[8] = {0, 0, 0, -1.0, 0, 0, 0, 0}; /* a negative variance */
        CHECK(rlgd_iqpipe_set_agility(&p, 1, p8, 64, q8, inflate8, bad, 8, r, 5.0, 1e-4, 16384, 206,
                                      16, 30.0, 35, 15.0) == RLGD_ERR_RANGE);
    }
    for (i = 0; i < 64; ++i) asym[i] = p8[i];
    asym[1] += 1e-3; /* not a covariance */
    CHECK(rlgd_iqpipe_set_agility(&p, 1, asym, 64, q8, inflate8, 0, 8, r, 5.0, 1e-4, 16384, 206, 16,
                                  30.0, 35, 15.0) == RLGD_ERR_RANGE);
    CHECK(rlgd_iqpipe_set_agility(&p, 1, p8, 64, q8, inflate8, 0, 8, r, 5.0, 1e-4, 16384, 206, 16,
                                  30.0, 35, 15.0) == RLGD_OK);
    /* the rewind at a trigger (the sample before re-done when beyond 2 sigma) */
    CHECK(rlgd_iqpipe_set_agility_onset(0, 2.0, 0.0) == RLGD_ERR_NULL);
    CHECK(rlgd_iqpipe_set_agility_onset(&p, -1.0, 0.0) == RLGD_ERR_RANGE);
    CHECK(rlgd_iqpipe_set_agility_onset(&p, NAN, 0.0) == RLGD_ERR_RANGE);
    CHECK(rlgd_iqpipe_set_agility_onset(&p, INFINITY, 0.0) == RLGD_ERR_RANGE);
    CHECK(rlgd_iqpipe_set_agility_onset(&p, 2.0, -1.0) == RLGD_ERR_RANGE);
    CHECK(rlgd_iqpipe_set_agility_onset(&p, 2.0, NAN) == RLGD_ERR_RANGE);
    CHECK(rlgd_iqpipe_set_agility_onset(&quiet, 2.0, 6.0) == RLGD_ERR_RANGE); /* no agility */
    CHECK(rlgd_iqpipe_set_agility_onset(&quiet, 2.0, 0.0) == RLGD_OK);
    CHECK(rlgd_iqpipe_set_agility_onset(&quiet, 0.0, 0.0) == RLGD_OK);
    CHECK(rlgd_iqpipe_set_agility_onset(&p, 2.0, 6.0) == RLGD_OK);
    /* the episode's dither model (the process noise for len samples after a trigger) */
    {
        double qe[8], neg[8];
        for (i = 0; i < 8; ++i) qe[i] = neg[i] = q8[i];
        neg[5] = -1e-6;
        CHECK(rlgd_iqpipe_set_agility_dither(0, qe, 8, 105) == RLGD_ERR_NULL);
        CHECK(rlgd_iqpipe_set_agility_dither(&p, 0, 8, 105) == RLGD_ERR_NULL);
        CHECK(rlgd_iqpipe_set_agility_dither(&p, qe, 7, 105) == RLGD_ERR_RANGE);
        CHECK(rlgd_iqpipe_set_agility_dither(&p, qe, 8, -1) == RLGD_ERR_RANGE);
        CHECK(rlgd_iqpipe_set_agility_dither(&p, neg, 8, 105) == RLGD_ERR_RANGE);
        CHECK(rlgd_iqpipe_set_agility_dither(&quiet, qe, 8, 105) == RLGD_ERR_RANGE); /* no agility */
        CHECK(rlgd_iqpipe_set_agility_dither(&quiet, 0, 8, 0) == RLGD_OK);           /* off */
        /* q itself for the episode: the same filter as without it (the figures below as before) */
        CHECK(rlgd_iqpipe_set_agility_dither(&p, qe, 8, 105) == RLGD_OK);
    }
    /* the manoeuvre noise held past its window while the body is on an edge */
    CHECK(rlgd_iqpipe_set_agility_hold(0, 1.0) == RLGD_ERR_NULL);
    CHECK(rlgd_iqpipe_set_agility_hold(&p, -1.0) == RLGD_ERR_RANGE);
    CHECK(rlgd_iqpipe_set_agility_hold(&p, NAN) == RLGD_ERR_RANGE);
    CHECK(rlgd_iqpipe_set_agility_hold(&p, INFINITY) == RLGD_ERR_RANGE);
    CHECK(rlgd_iqpipe_set_agility_hold(&quiet, 1.0) == RLGD_ERR_RANGE); /* no agility */
    CHECK(rlgd_iqpipe_set_agility_hold(&quiet, 0.0) == RLGD_OK);        /* off */
    CHECK(rlgd_iqpipe_set_agility_hold(&p, 0.0) == RLGD_OK); /* no manoeuvre noise here: off */
    /* the refit: off (0) or a ratio of at least 1 */
    CHECK(rlgd_iqpipe_set_agility_refit(0, 1.0, 4) == RLGD_ERR_NULL);
    CHECK(rlgd_iqpipe_set_agility_refit(&p, 0.5, 4) == RLGD_ERR_RANGE);
    CHECK(rlgd_iqpipe_set_agility_refit(&p, -1.0, 4) == RLGD_ERR_RANGE);
    CHECK(rlgd_iqpipe_set_agility_refit(&p, NAN, 4) == RLGD_ERR_RANGE);
    CHECK(rlgd_iqpipe_set_agility_refit(&p, INFINITY, 4) == RLGD_ERR_RANGE);
    CHECK(rlgd_iqpipe_set_agility_refit(&quiet, 1.0, 4) == RLGD_ERR_RANGE); /* no agility */
    CHECK(rlgd_iqpipe_set_agility_refit(&quiet, 0.0, 4) == RLGD_OK);        /* off */
    CHECK(rlgd_iqpipe_set_agility_refit(&p, 1.0, 0) == RLGD_ERR_RANGE); /* after no trigger */
    CHECK(rlgd_iqpipe_set_agility_refit(&p, 0.0, 4) == RLGD_OK); /* the figures below as before */
    /* the quiet part's spike: off (0) or a positive number of sigma, with agility */
    CHECK(rlgd_iqpipe_set_agility_quiet_spike(0, 5.0) == RLGD_ERR_NULL);
    CHECK(rlgd_iqpipe_set_agility_quiet_spike(&p, -1.0) == RLGD_ERR_RANGE);
    CHECK(rlgd_iqpipe_set_agility_quiet_spike(&p, NAN) == RLGD_ERR_RANGE);
    CHECK(rlgd_iqpipe_set_agility_quiet_spike(&p, INFINITY) == RLGD_ERR_RANGE);
    CHECK(rlgd_iqpipe_set_agility_quiet_spike(&quiet, 5.0) == RLGD_ERR_RANGE); /* no agility */
    CHECK(rlgd_iqpipe_set_agility_quiet_spike(&quiet, 0.0) == RLGD_OK);        /* off */
    CHECK(rlgd_iqpipe_set_agility_quiet_spike(&p, 5.0) == RLGD_OK && p.kf.quiet_spike2 == 25.0);
    CHECK(rlgd_iqpipe_set_agility_quiet_spike(&p, 0.0) == RLGD_OK); /* the figures below as before */

    rlgd_iqpipe_process(&quiet, z, NSAMP, zl2, 0, 0, 0, 0);
    rlgd_iqpipe_process(&p, z, NSAMP, zl, 0, 0, 0, 0);
    for (i = 4000; i < NSAMP; ++i) {
        const double e = zl[i] - truth[i];
        sum2 += e * e;
        ++n;
        worst = fmax(worst, fabs(e));
        worst_quiet = fmax(worst_quiet, fabs(zl2[i] - truth[i]));
        if (i >= 10080 + 80) after = fmax(after, fabs(e)); /* 20 ms after the rate settles */
    }
    printf("shock: agile rms %.3f max %.2f, within %.2f 20 ms after; fixed gain alone max %.1f; "
           "%lld episode(s), %lld samples agile\n", sqrt(sum2 / n), worst, after, worst_quiet,
           (long long)rlgd_iqpipe_agile_events(&p), (long long)rlgd_iqpipe_agile_samples(&p));
    /* (this design's dither model is the untuned, looser one, and the rate jumps with no edge: the
     * issue's targets are checked on the simulator's shocks in tests/methods/test_agility.py) */
    CHECK(sqrt(sum2 / n) < 0.5);
    CHECK(worst < 12.0);
    CHECK(after < 1.0);
    CHECK(worst_quiet > 50.0); /* the fixed gain alone cannot follow it */
    CHECK(rlgd_iqpipe_agile_events(&p) >= 1 && rlgd_iqpipe_agile_events(&p) <= 3);
    CHECK(rlgd_iqpipe_agile_aborts(&p) == 0);
    /* reset: counters back to 0, the same output again; agility off: the fixed-gain output */
    rlgd_iqpipe_reset(&p);
    CHECK(rlgd_iqpipe_agile_events(&p) == 0 && rlgd_iqpipe_agile_samples(&p) == 0);
    rlgd_iqpipe_process(&p, z, NSAMP, st2, 0, 0, 0, 0);
    {
        int same = 1;
        for (i = 0; i < NSAMP; ++i) same &= (st2[i] == zl[i]);
        CHECK(same);
    }
    CHECK(rlgd_iqpipe_set_agility(&p, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0) == RLGD_OK);
    rlgd_iqpipe_reset(&p);
    rlgd_iqpipe_process(&p, z, NSAMP, st2, 0, 0, 0, 0);
    {
        int same = 1;
        for (i = 0; i < NSAMP; ++i) same &= (st2[i] == zl2[i]);
        CHECK(same);
    }
}

/* rlgd_iqkf_process_counts = a loop of rlgd_iqkf_step, bit for bit, for every body order and
 * 0 to 5 tones, the last 0 to 2 of them the body's (the specialised configurations and the
 * run-time ones), through the tracker's updates, a recovery (a count 2^40 out) and any split
 * into blocks. */
static void test_process_counts(void)
{
    static rlgd_iqkf a, b;
    static double zb[NSAMP], sb[NSAMP], pb[2 * NSAMP];
    const double pi = 3.14159265358979323846;
    int nb, nt, nbt, i, h, tracked = 0, configs = 0;
    for (i = 0; i < NSAMP; ++i)
        z[i] = (rlgd_count)floor(300.0 * sin(2 * pi * 344.5 * i / 4000.0) +
                                 20.0 * sin(2 * pi * 1033.5 * i / 4000.0) + 0.3 * i + 0.5);
    z[9000] += (rlgd_count)1 << 40;
    for (nb = 2; nb <= 4; ++nb) {
        for (nt = 0; nt <= 5 && nt <= RLGD_IQ_MAX_TONES; ++nt)
        for (nbt = 0; nbt <= 2 && nbt <= nt; ++nbt) {
            rlgd_iqkf_config cfg = rlgd_test_iq_config();
            double gain[RLGD_IQ_MAX_STATES];
            rlgd_count last = 0;
            int started = 0, same = 1;
            const int n = nb + 4 + 2 * nt;
            cfg.body_order = nb;
            cfg.num_tones = nt;
            cfg.track_block = 7;
            for (h = 0; h < nt; ++h) cfg.tone_mult[h] = 3.0 + 2.0 * h;
            if (nt > 1) { /* a tone of fixed frequency */
                cfg.tone_mult[1] = 0;
                cfg.tone_omega[1] = 2 * pi * 1033.0 / 4000.0;
            }
            cfg.num_body_tones = nbt;
            for (h = nt - nbt; h < nt; ++h) { /* body tones: fixed, below the dither */
                cfg.tone_mult[h] = 0;
                cfg.tone_omega[h] = 2 * pi * (90.0 + 40.0 * h) / 4000.0;
            }
            for (i = 0; i < n; ++i) /* the 8-state design's, stretched: stable or not alike */
                gain[i] = i < nb ? rlgd_test_iq_gain8()[i] : 0.5 * rlgd_test_iq_gain8()[4 + i % 4];
            CHECK(rlgd_iqkf_init(&a, &cfg, gain, n) == RLGD_OK);
            CHECK(rlgd_iqkf_init(&b, &cfg, gain, n) == RLGD_OK);
            rlgd_iqkf_process_counts(&b, z, 1, &last, &started, zb, sb, pb);
            rlgd_iqkf_process_counts(&b, z + 1, 4999, &last, &started, zb + 1, sb + 1, pb + 2);
            rlgd_iqkf_process_counts(&b, z + 5000, NSAMP - 5000, &last, &started, zb + 5000, 0,
                                     pb + 10000);
            for (i = 0; i < NSAMP; ++i) {
                const double dz = i ? (double)rlgd_count_diff(z[i], z[i - 1]) : 0.0;
                const double zl_ = (double)z[i] + (double)rlgd_iqkf_step(&a, (rlgd_real)dz);
                same &= zl_ == zb[i] && pb[2 * i] == (double)a.x[nb] &&
                        pb[2 * i + 1] == (double)a.x[nb + 1] &&
                        (i >= 5000 || sb[i] == (double)z[i] - (double)rlgd_iqkf_dither(&a));
            }
            CHECK(same);
            CHECK(a.recoveries >= 1 && b.recoveries == a.recoveries);
            CHECK(a.omega == b.omega && a.count == b.count);
            tracked += a.omega != (rlgd_real)cfg.omega;
            ++configs;
        }
    }
    CHECK(tracked > configs / 2); /* the tracker moved (most runs end unlocked after a recovery) */
}

int main(void)
{
    const double pi = 3.14159265358979323846;
    double h[NTAPS], bad[8];
    int i;
    rlgd_iqkf_config cfg = rlgd_test_iq_config();

    rlgd_test_lowpass(h, NTAPS, 100.0 / 4000.0);
    test_process_counts();
    /* validation */
    CHECK(rlgd_iqpipe_init(0, h, NTAPS, &cfg, rlgd_test_iq_gain8(), 8) == RLGD_ERR_NULL);
    CHECK(rlgd_iqpipe_init(&p, h, NTAPS, &cfg, rlgd_test_iq_gain8(), 7) == RLGD_ERR_RANGE);
    cfg.omega = pi;
    CHECK(rlgd_iqpipe_init(&p, h, NTAPS, &cfg, rlgd_test_iq_gain8(), 8) == RLGD_ERR_RANGE);
    cfg = rlgd_test_iq_config();
    cfg.body_order = 5;
    CHECK(rlgd_iqpipe_init(&p, h, NTAPS, &cfg, rlgd_test_iq_gain8(), 9) == RLGD_ERR_RANGE);
    cfg = rlgd_test_iq_config();
    cfg.num_tones = RLGD_IQ_MAX_TONES + 1;
    CHECK(rlgd_iqpipe_init(&p, h, NTAPS, &cfg, rlgd_test_iq_gain8(), 8) == RLGD_ERR_CAPACITY);
    cfg = rlgd_test_iq_config();
    cfg.num_tones = -1;   /* a negative count is out of range, not over capacity */
    CHECK(rlgd_iqpipe_init(&p, h, NTAPS, &cfg, rlgd_test_iq_gain8(), 8) == RLGD_ERR_RANGE);
    cfg = rlgd_test_iq_config();
    cfg.num_tones = 1; /* a fixed tone needs a frequency in (0, pi) */
    CHECK(rlgd_iqpipe_init(&p, h, NTAPS, &cfg, rlgd_test_iq_gain8(), 10) == RLGD_ERR_RANGE);
    {   /* body tones (vibration modes): at most num_tones, not negative, fixed tones only */
        double g10[10];
        for (i = 0; i < 10; ++i) g10[i] = i < 8 ? rlgd_test_iq_gain8()[i] : 0.01;
        cfg = rlgd_test_iq_config();
        cfg.num_tones = 1;
        cfg.tone_omega[0] = 2 * pi * 150.0 / 4000.0;
        cfg.num_body_tones = 2;
        CHECK(rlgd_iqpipe_init(&p, h, NTAPS, &cfg, g10, 10) == RLGD_ERR_RANGE);
        cfg.num_body_tones = -1;
        CHECK(rlgd_iqpipe_init(&p, h, NTAPS, &cfg, g10, 10) == RLGD_ERR_RANGE);
        cfg.num_body_tones = 1;
        cfg.tone_mult[0] = 3.0; /* a harmonic of the dither is no body vibration */
        CHECK(rlgd_iqpipe_init(&p, h, NTAPS, &cfg, g10, 10) == RLGD_ERR_RANGE);
        cfg.tone_mult[0] = 0.0;
        CHECK(rlgd_iqpipe_init(&p, h, NTAPS, &cfg, g10, 10) == RLGD_OK);
        /* its in-phase part is angle: in the output, not in the dither estimate */
        p.kf.x[8] = 2.5;
        CHECK(rlgd_iqkf_dither(&p.kf) == p.kf.x[4]);
    }
    cfg = rlgd_test_iq_config();
    for (i = 0; i < 8; ++i) bad[i] = rlgd_test_iq_gain8()[i];
    bad[3] = NAN;
    CHECK(rlgd_iqpipe_init(&p, h, NTAPS, &cfg, bad, 8) == RLGD_ERR_RANGE);
    CHECK(rlgd_iqpipe_init(&p, h, NTAPS, &cfg, rlgd_test_iq_gain8(), 8) == RLGD_OK);
    CHECK(rlgd_iqkf_num_states(&cfg) == 8);

    rlgd_test_spin_up(z, z_far, truth, NSAMP, 0.5); /* rlgd_test.h */
    rlgd_iqpipe_process(&p, z, NSAMP, zl, fir, st, ph, om);
    {
        double rms, worst, fir_worst;
        rlgd_test_error_after(zl, fir, truth, 4000, NSAMP, &rms, &worst, &fir_worst);
        CHECK(rms < 0.3);
        CHECK(worst < 1.5);
        CHECK(fir_worst > 70.0);
        /* the dither estimate and the phasor: amplitude 500 */
        CHECK_NEAR(hypot(ph[2 * (NSAMP - 1)], ph[2 * (NSAMP - 1) + 1]), 500.0, 2.0);
        CHECK_NEAR(st[NSAMP - 1], truth[NSAMP - 1], 2.0);
    }

    /* 2^40 pulses higher: the same output, 2^40 higher, to the last bit of a double (2^-12). */
    rlgd_iqpipe_reset(&p);
    rlgd_iqpipe_process(&p, z_far, NSAMP, zl2, fir2, st2, ph2, 0);
    {
        double worst = 0;
        const double off = (double)((rlgd_count)1 << 40);
        int same = 1;
        for (i = 0; i < NSAMP; ++i) {
            worst = fmax(worst, fabs((zl2[i] - off) - zl[i]));
            worst = fmax(worst, fabs((fir2[i] - off) - fir[i]));
            same &= (ph2[2 * i] == ph[2 * i]);
        }
        printf("offset by 2^40: worst difference %.3g\n", worst);
        CHECK(worst <= 1.0 / 4096);
        CHECK(same);
    }

    /* Block = loop of steps, any split. */
    {
        int ok = 1;
        rlgd_iqpipe_output o;
        rlgd_iqpipe_reset(&p);
        rlgd_iqpipe_process(&p, z, 1, zl2, fir2, st2, ph2, 0);
        rlgd_iqpipe_process(&p, z + 1, 4999, zl2 + 1, 0, st2 + 1, 0, 0);
        for (i = 5000; i < 6000; ++i) {
            rlgd_iqpipe_step(&p, z[i], &o);
            zl2[i] = (double)o.origin + (double)o.zero_lag;
        }
        rlgd_iqpipe_process(&p, z + 6000, NSAMP - 6000, zl2 + 6000, 0, 0, 0, 0);
        for (i = 0; i < NSAMP; ++i) ok &= (zl2[i] == zl[i]);
        CHECK(ok);
    }

    /* The FIR off (rlgd_iqpipe_set_fir): the estimator's outputs the same bit for bit, the FIR's
     * 0 (relative to the count); on again, the FIR from a fresh history, as after a reset. */
    {
        int same = 1, zero = 1, again = 1;
        CHECK(rlgd_iqpipe_set_fir(0, 0) == RLGD_ERR_NULL);
        CHECK(rlgd_iqpipe_set_fir(&p, 2) == RLGD_ERR_RANGE);
        CHECK(rlgd_iqpipe_set_fir(&p, -1) == RLGD_ERR_RANGE);
        CHECK(rlgd_iqpipe_set_fir(&p, 0) == RLGD_OK);
        rlgd_iqpipe_reset(&p); /* the setting is kept across a reset */
        rlgd_iqpipe_process(&p, z, NSAMP, zl2, fir2, st2, ph2, 0);
        for (i = 0; i < NSAMP; ++i) {
            same &= zl2[i] == zl[i] && st2[i] == st[i] && ph2[2 * i] == ph[2 * i] &&
                    ph2[2 * i + 1] == ph[2 * i + 1];
            zero &= fir2[i] == (double)z[i];
        }
        CHECK(same);
        CHECK(zero);
        CHECK(rlgd_iqpipe_set_fir(&p, 1) == RLGD_OK);
        rlgd_iqpipe_reset(&p);
        rlgd_iqpipe_process(&p, z, NSAMP, zl2, fir2, 0, 0, 0);
        for (i = 0; i < NSAMP; ++i) again &= fir2[i] == fir[i] && zl2[i] == zl[i];
        CHECK(again);
    }

    /* A dither 1.5 Hz above the design frequency: the tracker locks to it. */
    for (i = 0; i < NSAMP; ++i)
        z[i] = (rlgd_count)floor(300.0 * sin(2 * pi * 344.5 * i / 4000.0) + 0.3 * i + 0.5);
    rlgd_iqpipe_reset(&p);
    rlgd_iqpipe_process(&p, z, NSAMP, zl, 0, 0, 0, om);
    printf("tracked frequency %.4f Hz (dither 344.5 Hz)\n", om[NSAMP - 1] * 4000.0 / (2 * pi));
    CHECK_NEAR(om[NSAMP - 1] * 4000.0 / (2 * pi), 344.5, 0.05);
    {
        double worst = 0;
        for (i = 8000; i < NSAMP; ++i) worst = fmax(worst, fabs(zl[i] - 0.3 * i));
        CHECK(worst < 1.5);
    }
    /* A dither drifting 343 -> 346 Hz over the 4 s (0.75 Hz/s): the tracker learns the drift and
     * follows it with no lag: 346.005 Hz at the end, where without the learned drift it lagged at
     * 345.883 (the phase lag that costs the stiff dither model: test_kalman_iq.py). */
    for (i = 0; i < NSAMP; ++i) {
        const double t = i / 4000.0;
        z[i] = (rlgd_count)floor(300.0 * sin(2 * pi * (343.0 * t + 0.5 * 0.75 * t * t)) + 0.3 * i +
                                 0.5);
    }
    rlgd_iqpipe_reset(&p);
    rlgd_iqpipe_process(&p, z, NSAMP, zl, 0, 0, 0, om);
    printf("drifting dither: tracked %.4f Hz at the end (346 Hz)\n",
           om[NSAMP - 1] * 4000.0 / (2 * pi));
    CHECK_NEAR(om[NSAMP - 1] * 4000.0 / (2 * pi), 346.0, 0.01);
    test_agility(h);
    return rlgd_test_report("test_iqkf");
}
