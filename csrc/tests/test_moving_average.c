/* rlgd_moving_average: validation, a whole and a fractional period nulling a sinusoid, the exact
 * half-period lag on a ramp, and a counter near the top of the int64 range. */
#include "rlgd_test.h"

int main(void)
{
    const double pi = 3.14159265358979323846;
    static rlgd_moving_average m;
    rlgd_moving_average_config cfg;
    int i, p;

    cfg.period_samples = 1.5;
    CHECK(rlgd_moving_average_init(&m, &cfg) == RLGD_ERR_RANGE);
    cfg.period_samples = RLGD_MA_MAX_PERIOD + 1;
    CHECK(rlgd_moving_average_init(&m, &cfg) == RLGD_ERR_CAPACITY);

    /* A ramp r k: the window's average is exactly r (k - L/2), whole or fractional L. */
    for (p = 0; p < 3; ++p) {
        const double periods[3] = {12.0, 4000.0 / 343.0, 7.25};
        const double rate = 3.0;
        double worst = 0;
        cfg.period_samples = periods[p];
        CHECK(rlgd_moving_average_init(&m, &cfg) == RLGD_OK);
        for (i = 0; i < 200; ++i) {
            const rlgd_count z = (rlgd_count)(rate * i);
            const double y = (double)rlgd_moving_average_step(&m, z);
            if (i > 20) worst = fmax(worst, fabs(y + rate * periods[p] / 2));
        }
        CHECK(worst < 1e-9 * (sizeof(rlgd_real) == 8 ? 1 : 1e5));
    }

    /* A sinusoid of exactly one period L: nulled exactly for whole L, to -70 dB for fractional L. */
    for (p = 0; p < 2; ++p) {
        const double l = p == 0 ? 12.0 : 4000.0 / 343.0;
        /* counts scaled so that rounding stays far below the residual being measured, within the
         * exact range of the build's type */
        const double scale = sizeof(rlgd_real) == 8 ? 1048576.0 : 256.0;
        double worst = 0;
        cfg.period_samples = l;
        CHECK(rlgd_moving_average_init(&m, &cfg) == RLGD_OK);
        for (i = 0; i < 4000; ++i) {
            const double x = 500.0 * sin(2 * pi * i / l + 0.4);
            const rlgd_count z = (rlgd_count)floor(x * scale + 0.5);
            const double y = (double)rlgd_moving_average_step(&m, z) + (double)z;
            if (i > 100) worst = fmax(worst, fabs(y) / scale);
        }
        printf("period %.4f: worst residual of a 500-pulse sinusoid %.3g pulses\n", l, worst);
        CHECK(worst < (p == 0 ? 2.0 / scale : 0.2));
    }

    /* Near the top of the int64 range the same ramp gives the same answer (modular sums). */
    {
        const rlgd_count top = INT64_MAX - 100000;
        double a[300], worst = 0;
        cfg.period_samples = 4000.0 / 343.0;
        rlgd_moving_average_init(&m, &cfg);
        for (i = 0; i < 300; ++i) a[i] = (double)rlgd_moving_average_step(&m, (rlgd_count)(7 * i));
        rlgd_moving_average_reset(&m);
        for (i = 0; i < 300; ++i)
            worst = fmax(worst, fabs((double)rlgd_moving_average_step(&m, top + 7 * i) - a[i]));
        CHECK(worst == 0);
    }
    return rlgd_test_report("test_moving_average");
}
