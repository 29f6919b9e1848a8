/* rlgd_notch: validation, unit gain at DC (a ramp passes with the notch's tiny DC delay), the notch
 * frequency, tracking a dither 5 Hz off, independence of the counter's absolute value. */
#include <float.h>

#include "rlgd_test.h"

#define NSAMP 16000

int main(void)
{
    const double pi = 3.14159265358979323846;
    static rlgd_notch s;
    rlgd_notch_config cfg = rlgd_notch_default_config;
    int i;

    cfg.dither_hz = 2500.0;
    CHECK(rlgd_notch_init(&s, &cfg) == RLGD_ERR_RANGE);
    cfg = rlgd_notch_default_config;
    cfg.mu = 1.0;
    CHECK(rlgd_notch_init(&s, &cfg) == RLGD_ERR_RANGE);
    cfg = rlgd_notch_default_config;
    CHECK(rlgd_notch_init(&s, &cfg) == RLGD_OK);
    CHECK_NEAR(rlgd_notch_frequency_hz(&s), 343.0, 1e-3);

    /* A constant rate: d(k) settles to rate x (the notch's group delay at DC), a constant. */
    {
        double d = 0, d_prev = 0;
        for (i = 0; i < 4000; ++i) {
            d_prev = d;
            d = (double)rlgd_notch_step(&s, 5.0f);
        }
        printf("notch: d on a 5 pulses/sample ramp %.6f pulses\n", d);
        CHECK(fabs(d - d_prev) < 1e-4);
        CHECK(fabs(d) < 5.0 * 0.1);
    }

    /* A 500-pulse dither at 348 Hz, the notch starting at 343 Hz: it moves there and strips it. */
    {
        static rlgd_count z[NSAMP];
        double worst = 0;
        for (i = 0; i < NSAMP; ++i)
            z[i] = ((rlgd_count)1 << 40) +
                   (rlgd_count)floor(500.0 * sin(2 * pi * 348.0 * i / 4000.0) + 0.5 + 0.25 * i);
        rlgd_notch_reset(&s);
        for (i = 0; i < NSAMP; ++i) {
            const rlgd_real dz = i ? (rlgd_real)(z[i] - z[i - 1]) : 0;
            const double d = (double)rlgd_notch_step(&s, dz);
            if (i > NSAMP / 2) {
                const double err = (double)(z[i] - ((rlgd_count)1 << 40)) - d - 0.25 * i;
                worst = fmax(worst, fabs(err));
            }
        }
        printf("notch: frequency %.3f Hz, worst stripped error %.3f pulses\n",
               rlgd_notch_frequency_hz(&s), worst);
        CHECK_NEAR(rlgd_notch_frequency_hz(&s), 348.0, 0.05);
        CHECK(worst < 3.0);
    }
    /* found by libFuzzer (CI, 18 December): fs = DBL_MAX with a dither of 7.9e307 Hz, valid
     * (below fs / 2), made 2 pi f overflow before the division by fs and the notch's frequency
     * NaN; the fractions of fs are taken first now */
    {
        rlgd_notch_config big = rlgd_notch_default_config;
        big.fs_hz = DBL_MAX;
        big.dither_hz = 7.8654139365472716e+307;
        big.bandwidth_hz = 0.02;
        big.mu = 0.0;
        big.track_hz = 0.02;
        CHECK(rlgd_notch_init(&s, &big) == RLGD_OK);
        (void)rlgd_notch_step(&s, 273);
        CHECK(isfinite((double)s.c) && isfinite(rlgd_notch_frequency_hz(&s)));
        CHECK(fabs(rlgd_notch_frequency_hz(&s) / big.dither_hz - 1.0) < 1e-6);
    }
    return rlgd_test_report("test_notch");
}
