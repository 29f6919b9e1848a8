/* rlgd_guard: validation; a clean record passes untouched (bit for bit); read errors are held and
 * counted, and leave the output as on the clean record; a slip is followed from its second sample
 * on (its first is held); missing
 * samples are bridged; the FIR yardstick of rlgd_demod is protected as well; 2^40 offsets; a slip
 * below the threshold is found by the step detector and followed as if it had not happened.
 * The kalman-iq gain is rlgd_test_iq_gain8() (rlgd_test.h: 8 states), whose innovation std is
 * 0.534 pulses. */
#include "rlgd_test.h"

#define NTAPS 81
#define NSAMP 16000

static rlgd_iqpipe p;
static rlgd_guard g;
static rlgd_demod d;
static rlgd_count z[NSAMP], zbad[NSAMP], zfar[NSAMP], zkept[NSAMP];
static int64_t gaps[NSAMP];
static int kept_index[NSAMP];
static double truth[NSAMP], zl[NSAMP], fir[NSAMP], zl2[NSAMP], fir2[NSAMP];
static double st[NSAMP], st2[NSAMP], zl3[NSAMP];
static unsigned char rej[NSAMP];
static double step_sig[16]; /* the step detector's signature, measured below */
static double zl4[NSAMP], fir4[NSAMP];

static rlgd_guard_config guard_config(void)
{
    rlgd_guard_config c = rlgd_guard_default_config;
    c.sigma = 0.534;
    c.delay = (NTAPS - 1) / 2;
    return c;
}

int main(void)
{
    const double pi = 3.14159265358979323846;
    double h[NTAPS];
    int i, n_kept;
    rlgd_iqkf_config cfg = rlgd_test_iq_config();
    rlgd_guard_config gc = guard_config();

    rlgd_test_lowpass(h, NTAPS, 100.0 / 4000.0);
    /* validation */
    CHECK(rlgd_guard_init(0, &gc) == RLGD_ERR_NULL);
    gc.sigma = 0.0;
    CHECK(rlgd_guard_init(&g, &gc) == RLGD_ERR_RANGE);
    gc = guard_config();
    gc.arm_samples = 0;
    CHECK(rlgd_guard_init(&g, &gc) == RLGD_ERR_RANGE);
    gc = guard_config();
    gc.delay = -1;
    CHECK(rlgd_guard_init(&g, &gc) == RLGD_ERR_RANGE);
    gc = guard_config();
    gc.rms_samples = NAN;
    CHECK(rlgd_guard_init(&g, &gc) == RLGD_ERR_RANGE);
    gc = guard_config();
    CHECK(rlgd_guard_init_predictor(&g, &gc, &cfg, rlgd_test_iq_gain8(), 7) == RLGD_ERR_RANGE);
    CHECK(rlgd_guard_init(&g, &gc) == RLGD_OK);
    CHECK(rlgd_iqpipe_init(&p, h, NTAPS, &cfg, rlgd_test_iq_gain8(), 8) == RLGD_OK);

    /* a turn at 0.3 pulses/sample with a 0.5 Hz sine on it, dither 500 pulses at 343 Hz */
    for (i = 0; i < NSAMP; ++i) {
        const double t = i / 4000.0;
        truth[i] = 0.3 * i + 200.0 * sin(2 * pi * 0.5 * t);
        z[i] = (rlgd_count)floor(truth[i] + 500.0 * sin(2 * pi * 343.0 * t + 1.0) + 0.5);
    }

    /* clean: the guard changes nothing, bit for bit, and holds nothing */
    rlgd_iqpipe_process(&p, z, NSAMP, zl, fir, 0, 0, 0);
    rlgd_iqpipe_reset(&p);
    rlgd_guard_iqpipe_process(&g, &p, z, 0, NSAMP, zl2, fir2, 0, 0, 0, rej);
    {
        int same = 1, held = 0;
        for (i = 0; i < NSAMP; ++i) {
            same &= zl2[i] == zl[i] && fir2[i] == fir[i];
            held += rej[i];
        }
        CHECK(same);
        CHECK(held == 0 && g.rejected == 0);
        CHECK(g.armed == 1);
    }

    /* read errors of 150, -4000 and 10000 pulses, and a slip of 60 pulses at 3 s that stays */
    for (i = 0; i < NSAMP; ++i) zbad[i] = z[i] + (i >= 12000 ? 60 : 0);
    zbad[6000] += 150;
    zbad[8001] -= 4000;
    zbad[10002] += 10000;
    rlgd_iqpipe_reset(&p);
    rlgd_guard_reset(&g);
    rlgd_guard_iqpipe_process(&g, &p, zbad, 0, NSAMP, zl2, fir2, 0, 0, 0, rej);
    {
        double worst = 0, worst_fir = 0;
        int held = 0;
        for (i = 0; i < NSAMP; ++i) {
            const double slip = i >= 12000 ? 60.0 : 0.0;
            held += rej[i];
            if (i != 12000) worst = fmax(worst, fabs(zl2[i] - slip - zl[i]));
            if (i < 12000 || i >= 12000 + NTAPS / 2)
                worst_fir = fmax(worst_fir, fabs(fir2[i] - (i >= 12000 + NTAPS / 2 ? 60 : 0) - fir[i]));
        }
        printf("guarded: %d held, %lld read errors, %lld jumps; worst difference from the clean "
               "record's output %.3f pulses (FIR %.3f)\n", held, (long long)g.read_errors,
               (long long)g.jumps, worst, worst_fir);
        CHECK(held == 4 && rej[6000] && rej[8001] && rej[10002] && rej[12000]);
        CHECK(g.read_errors == 3 && g.jumps == 1 && g.released == 0);
        CHECK(g.offset >= 59 && g.offset <= 61); /* whole pulses, from two noisy innovations */
        CHECK(worst < 1.0);     /* every sample, the bad ones included */
        CHECK(worst_fir < 0.5); /* the FIR never saw them either */
        /* the slip's first sample: held (the prediction), then followed */
        CHECK_NEAR(zl2[12000], zl[12000], 1.0);
    }

    /* the same 2^40 pulses higher: the same output, 2^40 higher */
    for (i = 0; i < NSAMP; ++i) zfar[i] = zbad[i] + ((rlgd_count)1 << 40);
    rlgd_iqpipe_reset(&p);
    rlgd_guard_reset(&g);
    rlgd_guard_iqpipe_process(&g, &p, zfar, 0, NSAMP, zl, fir, 0, 0, 0, rej);
    {
        double worst = 0;
        const double off = (double)((rlgd_count)1 << 40);
        for (i = 0; i < NSAMP; ++i) worst = fmax(worst, fabs(zl[i] - off - zl2[i]));
        printf("offset by 2^40: worst difference %.3g\n", worst);
        CHECK(worst <= 1.0 / 4096);
        CHECK(g.read_errors == 3 && g.jumps == 1);
    }

    /* a re-sync of 2^30 + 7 pulses at 3 s, from 2^40: followed to the pulse in both builds (the
     * held innovation's whole pulses stay an int64: a float holds 2^30 + 7 only to 64 pulses) */
    {
        const rlgd_count resync = ((rlgd_count)1 << 30) + 7;
        const double off = (double)((rlgd_count)1 << 40);
        double worst = 0;
        rlgd_iqpipe_reset(&p);
        rlgd_iqpipe_process(&p, z, NSAMP, zl3, 0, 0, 0, 0); /* clean, unguarded */
        for (i = 0; i < NSAMP; ++i)
            zfar[i] = z[i] + ((rlgd_count)1 << 40) + (i >= 12000 ? resync : 0);
        rlgd_iqpipe_reset(&p);
        rlgd_guard_reset(&g);
        rlgd_guard_iqpipe_process(&g, &p, zfar, 0, NSAMP, zl, 0, 0, 0, 0, rej);
        for (i = 0; i < NSAMP; ++i)
            if (i != 12000) /* held: the prediction */
                worst = fmax(worst, fabs(zl[i] - off - (i >= 12000 ? (double)resync : 0.0) -
                                         zl3[i]));
        printf("a re-sync of 2^30 + 7 from 2^40: offset 2^30 %+lld, worst difference from the "
               "clean output %.3f pulses\n", (long long)(g.offset - ((rlgd_count)1 << 30)),
               worst);
        CHECK(g.jumps == 1 && g.read_errors == 0 && g.released == 0 && g.rejected == 1);
        CHECK(g.offset >= resync - 1 && g.offset <= resync + 1);
        CHECK(worst < 1.0);
    }

    /* provisional samples (|innovation| within RLGD_GUARD_MOTION_PULSES): a read error of 20
     * pulses is held and counted, its own sample's output is the method's stepped with it (as
     * without the guard), and nothing after it moved; an abrupt turn at 30 pulses/sample from
     * sample 7000 on (a shock's onset, which stays) is released, and the method continues from the
     * copy fed its count: every output as without the guard, bit for bit */
    rlgd_iqpipe_reset(&p);
    rlgd_iqpipe_process(&p, z, NSAMP, zl, 0, 0, 0, 0);
    for (i = 0; i < NSAMP; ++i) zbad[i] = z[i];
    zbad[6000] += 20;
    rlgd_iqpipe_reset(&p);
    rlgd_iqpipe_process(&p, zbad, NSAMP, fir, 0, 0, 0, 0); /* unguarded, on the bad counts */
    rlgd_iqpipe_reset(&p);
    rlgd_guard_reset(&g);
    rlgd_guard_iqpipe_process(&g, &p, zbad, 0, NSAMP, zl2, 0, 0, 0, 0, rej);
    {
        double worst = 0;
        int held = 0;
        for (i = 0; i < NSAMP; ++i) {
            held += rej[i];
            if (i != 6000) worst = fmax(worst, fabs(zl2[i] - zl[i]));
        }
        printf("a read error of 20 pulses: %d held, %lld read errors; its sample %.2f pulses from "
               "the clean output, the others at most %.3f\n", held, (long long)g.read_errors,
               fabs(zl2[6000] - zl[6000]), worst);
        CHECK(held == 1 && rej[6000] && g.read_errors == 1 && g.released == 0);
        CHECK(zl2[6000] == fir[6000]);                 /* the method stepped with the count */
        CHECK(fabs(zl2[6000] - zl[6000]) > 2.0);      /* ... which is not the prediction */
        CHECK(worst < 1.0);                            /* and it left no trace */
    }
    for (i = 0; i < NSAMP; ++i) zbad[i] = z[i] + (i >= 7000 ? 30 * (rlgd_count)(i - 6999) : 0);
    rlgd_iqpipe_reset(&p);
    rlgd_iqpipe_process(&p, zbad, NSAMP, zl, fir, 0, 0, 0);
    rlgd_iqpipe_reset(&p);
    rlgd_guard_reset(&g);
    rlgd_guard_iqpipe_process(&g, &p, zbad, 0, NSAMP, zl2, fir2, 0, 0, 0, rej);
    {
        int same = 1;
        for (i = 0; i < NSAMP; ++i) same &= zl2[i] == zl[i] && fir2[i] == fir[i];
        printf("an abrupt turn: %lld held, %lld released; outputs as unguarded: %d\n",
               (long long)g.rejected, (long long)g.released, same);
        CHECK(rej[7000] && g.rejected == 1 && g.released == 1 && g.read_errors == 0);
        CHECK(same);
    }

    /* missing samples: gaps of 20, 7 and 1 samples, bridged; outputs at the kept samples */
    rlgd_iqpipe_reset(&p);
    rlgd_iqpipe_process(&p, z, NSAMP, zl, 0, 0, 0, 0);
    n_kept = 0;
    for (i = 0; i < NSAMP; ++i) {
        if ((i >= 6000 && i < 6020) || (i >= 9000 && i < 9007) || i == 11000) continue;
        gaps[n_kept] = (i == 6020) ? 20 : (i == 9007) ? 7 : (i == 11001) ? 1 : 0;
        zkept[n_kept] = z[i];
        kept_index[n_kept++] = i;
    }
    rlgd_iqpipe_reset(&p);
    rlgd_guard_reset(&g);
    rlgd_guard_iqpipe_process(&g, &p, zkept, gaps, n_kept, zl2, 0, 0, 0, 0, rej);
    {
        double worst = 0, worst_late = 0;
        int held = 0;
        for (i = 0; i < n_kept; ++i) {
            const int k = kept_index[i];
            const double e = fabs(zl2[i] - truth[k]);
            held += rej[i];
            if (k > 4000) worst = fmax(worst, e);
            if (k > 4000 && !(k >= 6020 && k < 6060) && !(k >= 9007 && k < 9047))
                worst_late = fmax(worst_late, e);
        }
        printf("gaps bridged: error after 1 s max %.3f pulses, from 10 ms after each gap %.3f\n",
               worst, worst_late);
        CHECK(held == 0 && g.bridged == 28);
        CHECK(worst < 3.0);
        CHECK(worst_late < 1.5);
    }

    /* the FIR method (rlgd_demod) behind a guard with its own kalman-iq predictor: a read error of
     * 5000 pulses no longer poisons its 81 taps */
    {
        rlgd_demod_config dc = rlgd_demod_default_config;
        double worst = 0;
        dc.method = RLGD_METHOD_FIR;
        CHECK(rlgd_demod_init(&d, &dc, h, NTAPS, 0, 0) == RLGD_OK);
        rlgd_demod_process(&d, z, 0, NSAMP, zl, fir, 0, 0);
        for (i = 0; i < NSAMP; ++i) zbad[i] = z[i];
        zbad[7000] += 5000;
        rlgd_demod_reset(&d);
        CHECK(rlgd_guard_init_predictor(&g, &gc, &cfg, rlgd_test_iq_gain8(), 8) == RLGD_OK);
        rlgd_guard_demod_process(&g, &d, zbad, 0, 0, NSAMP, zl2, fir2, 0, 0, rej);
        for (i = 0; i < NSAMP; ++i) worst = fmax(worst, fabs(fir2[i] - fir[i]));
        printf("FIR behind the guard: worst difference from the clean record %.3f pulses\n", worst);
        CHECK(rej[7000] == 1 && g.read_errors == 1 && g.rejected == 1);
        CHECK(worst < 0.2);
    }

    /* the step detector: a slip of 3 pulses at sample 12000, below the threshold (7 x 0.534) */
    {
        enum { W = 16, AT = 12000, SLIP = 3 };
        double sig[W], worst_after = 0, worst_before = 0;
        const double s_over_r = 0.534 * 0.534 * 12.0;
        int same = 1, marked = 1, chunks_same = 1, j;
        const int64_t cuts[4] = {0, AT + 5, AT + 11, NSAMP};
        for (i = 0; i < NSAMP; ++i) zbad[i] = z[i] + (i >= AT ? SLIP : 0);
        /* the signature, measured: the unguarded filter's innovations on the slipped counts less
         * those on the clean ones, per pulse (e = S / r (stripped - zero_lag)) */
        rlgd_iqpipe_reset(&p);
        rlgd_iqpipe_process(&p, z, NSAMP, zl, 0, st, 0, 0);
        rlgd_iqpipe_reset(&p);
        rlgd_iqpipe_process(&p, zbad, NSAMP, zl3, 0, st2, 0, 0); /* unguarded, slipped */
        for (j = 0; j < W; ++j)
            sig[j] = s_over_r * ((st2[AT + j] - zl3[AT + j]) - (st[AT + j] - zl[AT + j])) / SLIP;
        printf("step signature: %.3f %.3f %.3f %.3f %.3f ...\n", sig[0], sig[1], sig[2], sig[3],
               sig[4]);
        CHECK_NEAR(sig[0], 1.0, 1e-3); /* 0.534: the std to 3 digits */
        sig[0] = 1.0;
        for (j = 0; j < W; ++j) step_sig[j] = sig[j];
        /* validation */
        CHECK(rlgd_guard_init(&g, &gc) == RLGD_OK);
        CHECK(rlgd_guard_set_step(0, sig, W, 0) == RLGD_ERR_NULL);
        CHECK(rlgd_guard_set_step(&g, 0, W, 0) == RLGD_ERR_NULL);
        CHECK(rlgd_guard_set_step(&g, sig, 1, 0) == RLGD_ERR_RANGE);
        CHECK(rlgd_guard_set_step(&g, sig, RLGD_GUARD_MAX_STEP_WINDOW + 1, 0) == RLGD_ERR_RANGE);
        CHECK(rlgd_guard_set_step(&g, sig, W, 2) == RLGD_ERR_RANGE);
        sig[0] = 0.5;
        CHECK(rlgd_guard_set_step(&g, sig, W, 0) == RLGD_ERR_RANGE);
        sig[0] = 1.0;
        CHECK(rlgd_guard_set_step(&g, sig, W, 1) == RLGD_OK);
        /* the nuisance: validated, refused where it cannot be told from the step, cleared by
         * set_step; a made-up direction here (a sinusoid from the sample after the onset), which
         * the plain test, tried first, never needs on these counts */
        {
            double nu[2 * W];
            for (j = 0; j < W; ++j) {
                nu[j] = sig[j];                         /* the step itself: not identifiable */
                nu[W + j] = j == 0 ? 0.0 : sin(0.54 * j); /* ~ the dither's phase advance */
            }
            CHECK(rlgd_guard_set_step_nuisance(0, nu, 1) == RLGD_ERR_NULL);
            CHECK(rlgd_guard_set_step_nuisance(&g, 0, 1) == RLGD_ERR_NULL);
            CHECK(rlgd_guard_set_step_nuisance(&g, nu, RLGD_GUARD_MAX_STEP_NUISANCE + 1) ==
                  RLGD_ERR_RANGE);
            CHECK(rlgd_guard_set_step_nuisance(&g, nu, -1) == RLGD_ERR_RANGE);
            CHECK(rlgd_guard_set_step_nuisance(&g, nu + W, 1) == RLGD_OK && g.step_nuis == 1);
            CHECK(rlgd_guard_set_step_nuisance(&g, nu, 1) == RLGD_ERR_RANGE); /* collinear */
            CHECK(g.step_nuis == 0); /* and the error left it off */
            CHECK(rlgd_guard_set_step_nuisance(&g, nu + W, 1) == RLGD_OK && g.step_nuis == 1);
            CHECK(rlgd_guard_set_step(&g, sig, W, 1) == RLGD_OK && g.step_nuis == 0);
            CHECK(rlgd_guard_set_step_nuisance(&g, nu + W, 1) == RLGD_OK);
            CHECK(rlgd_guard_set_step_nuisance(&g, 0, 0) == RLGD_OK && g.step_nuis == 0);
            CHECK(rlgd_guard_set_step_nuisance(&g, nu + W, 1) == RLGD_OK);
        }
        /* clean counts: nothing found, bit for bit as unguarded */
        rlgd_iqpipe_reset(&p);
        rlgd_guard_reset(&g);
        rlgd_guard_iqpipe_process(&g, &p, z, 0, NSAMP, zl2, 0, 0, 0, 0, rej);
        for (i = 0; i < NSAMP; ++i) same &= zl2[i] == zl[i] && rej[i] == 0;
        CHECK(same && g.jumps == 0 && g.rejected == 0);
        /* slipped: not held, found by the end of its window, and from there the output is the
         * clean record's + the slip (the method was stepped again as if it had not slipped);
         * before it, the method's with the counts as read (sample k's output from samples <= k) */
        rlgd_iqpipe_reset(&p);
        rlgd_guard_reset(&g);
        rlgd_guard_iqpipe_process(&g, &p, zbad, 0, NSAMP, zl2, 0, 0, 0, 0, rej);
        for (i = AT; i < NSAMP; ++i) {
            if (i >= AT + W - 1) worst_after = fmax(worst_after, fabs(zl2[i] - SLIP - zl[i]));
            else worst_before = fmax(worst_before, fabs(zl2[i] - zl3[i]));
            marked &= rej[i] == (i < AT + W - 1 ? 2 : 0);
        }
        printf("a slip of %d pulses: %lld jumps (offset %lld), %lld held; from the window's end "
               "%.2g from the clean output + the slip, before it %.2g from the unguarded one\n",
               SLIP, (long long)g.jumps, (long long)g.offset, (long long)g.rejected, worst_after,
               worst_before);
        CHECK(g.jumps == 1 && g.offset == SLIP && g.rejected == 0 && g.read_errors == 0);
        CHECK(worst_after < 1e-6 && worst_before == 0.0);
        CHECK(marked);
        /* in chunks cut inside the window: the same */
        CHECK(rlgd_guard_set_step(&g, sig, W, 0) == RLGD_OK);
        rlgd_iqpipe_reset(&p);
        rlgd_guard_reset(&g);
        for (j = 0; j < 3; ++j)
            rlgd_guard_iqpipe_process(&g, &p, zbad + cuts[j], 0, cuts[j + 1] - cuts[j],
                                      zl3 + cuts[j], 0, 0, 0, 0, rej + cuts[j]);
        for (i = 0; i < NSAMP; ++i) chunks_same &= zl3[i] == zl2[i] && rej[i] == 0;
        CHECK(chunks_same && g.jumps == 1);
        /* off again: the slip goes into the estimator */
        CHECK(rlgd_guard_set_step(&g, 0, 0, 0) == RLGD_OK);
        rlgd_iqpipe_reset(&p);
        rlgd_guard_reset(&g);
        rlgd_guard_iqpipe_process(&g, &p, zbad, 0, NSAMP, zl2, 0, 0, 0, 0, rej);
        CHECK(g.jumps == 0);
    }
    /* the per-sample form (rlgd_guard_demod_step, the sample interrupt's) is the block form, sample
     * for sample, on read errors (150 and -4000 pulses: held; 30: provisional), a slip of 60 that
     * stays, one of 3 below the threshold (the step detector) and 7 missing samples; and rlgd_demod's
     * KALMAN_IQ behind a guard without a predictor of its own screens with the estimator's own
     * prediction, as rlgd_guard_iqpipe_process: the same outputs, bit for bit */
    {
        static rlgd_count zk[NSAMP];
        static int64_t gk[NSAMP];
        static unsigned char rej2[NSAMP];
        static const int methods[4] = {RLGD_METHOD_KALMAN_IQ, RLGD_METHOD_FIR,
                                       RLGD_METHOD_INTEGER_PERIOD, RLGD_METHOD_NOTCH};
        int n = 0, mi;
        for (i = 0; i < NSAMP; ++i) {
            rlgd_count v = z[i] + (i >= 12000 ? 60 : 0) + (i >= 14000 ? 3 : 0);
            if (i >= 9000 && i < 9007) continue; /* missing */
            if (i == 6000) v += 150;
            if (i == 8001) v -= 4000;
            if (i == 10002) v += 30;
            gk[n] = i == 9007 ? 7 : 0;
            zk[n++] = v;
        }
        for (mi = 0; mi < 4; ++mi) {
            rlgd_demod_config dc = rlgd_demod_default_config;
            rlgd_demod_output o;
            double worst = 0;
            int flags_same = 1, iq = methods[mi] == RLGD_METHOD_KALMAN_IQ;
            int64_t held = 0;
            dc.method = methods[mi];
            dc.yardstick = 1;
            if (iq) {
                dc.iqkf = rlgd_test_iq_demod_settings();
                CHECK(rlgd_guard_init(&g, &gc) == RLGD_OK);
                CHECK(rlgd_guard_set_step(&g, step_sig, 16, 0) == RLGD_OK);
            } else {
                CHECK(rlgd_guard_init_predictor(&g, &gc, &cfg, rlgd_test_iq_gain8(), 8) ==
                      RLGD_OK);
            }
            CHECK(rlgd_demod_init(&d, &dc, h, NTAPS, 0, 0) == RLGD_OK);
            rlgd_guard_demod_process(&g, &d, zk, 0, gk, n, zl2, fir2, 0, 0, rej);
            if (iq) {
                int same = 1;
                CHECK(g.jumps == 2 && g.read_errors == 3 && g.bridged == 7);
                rlgd_iqpipe_reset(&p);
                rlgd_guard_reset(&g);
                rlgd_guard_iqpipe_process(&g, &p, zk, gk, n, zl3, fir4, 0, 0, 0, rej2);
                for (i = 0; i < n; ++i)
                    same &= zl3[i] == zl2[i] && fir4[i] == fir2[i] && rej2[i] == rej[i];
                CHECK(same);
            }
            rlgd_demod_reset(&d);
            rlgd_guard_reset(&g);
            for (i = 0; i < n; ++i) {
                const int fl = rlgd_guard_demod_step(&g, &d, zk[i], 0, gk[i], &o);
                zl4[i] = (double)o.origin + (double)o.zero_lag;
                fir4[i] = (double)o.origin + (double)o.fir;
                worst = fmax(worst, fmax(fabs(zl4[i] - zl2[i]), fabs(fir4[i] - fir2[i])));
                flags_same &= ((fl & RLGD_GUARD_HELD) != 0) == (rej[i] != 0);
                held += (fl & RLGD_GUARD_HELD) != 0;
            }
            printf("method %d behind the guard, one sample at a time: %lld held, %lld read errors, "
                   "%lld jumps; max |per sample - block| %.2g pulses\n", methods[mi],
                   (long long)held, (long long)g.read_errors, (long long)g.jumps, worst);
            CHECK(flags_same && g.read_errors >= 2 && g.jumps >= 1 && g.bridged == 7);
            CHECK(worst <= (sizeof(rlgd_real) == 8 ? 1e-6 : 1e-3));
        }
    }
    return rlgd_test_report("test_guard");
}
