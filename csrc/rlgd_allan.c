#include "rlgd_allan.h"

/* Four partial sums per block: independent chains the compiler may keep in one vector register
 * (this file is built with the straight-line vectoriser on), a fixed order either way. */
static double block_sum(const double *x0, const double *x1, const double *x2, size_t n)
{
    double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
    size_t k = 0;
    for (; k + 4 <= n; k += 4) {
        double d0 = (x2[k] - x1[k]) - (x1[k] - x0[k]);
        double d1 = (x2[k + 1] - x1[k + 1]) - (x1[k + 1] - x0[k + 1]);
        double d2 = (x2[k + 2] - x1[k + 2]) - (x1[k + 2] - x0[k + 2]);
        double d3 = (x2[k + 3] - x1[k + 3]) - (x1[k + 3] - x0[k + 3]);
        s0 += d0 * d0;
        s1 += d1 * d1;
        s2 += d2 * d2;
        s3 += d3 * d3;
    }
    for (; k < n; ++k) {
        double d = (x2[k] - x1[k]) - (x1[k] - x0[k]);
        s0 += d * d;
    }
    return (s0 + s1) + (s2 + s3);
}

double rlgd_allan_sum(const double *x0, const double *x1, const double *x2, size_t n,
                      size_t block)
{
    double total = 0.0;
    size_t b;
    if (block == 0 || block > n)
        block = n;
    for (b = 0; b < n; b += block) {
        size_t len = n - b < block ? n - b : block;
        total += block_sum(x0 + b, x1 + b, x2 + b, len);
    }
    return total;
}
