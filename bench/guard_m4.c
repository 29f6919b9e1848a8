/* The read-error guard's cost on a Cortex-M4F, float build: SysTick ticks per rlgd_guard_screen
 * call (the prediction and the method's step not counted), in front of kalman-iq (the C tests'
 * 8-state gain), on 40000 samples of csrc/tests/test_guard.c's turn with read errors of 150,
 * -4000, 10000 and 20 pulses. Under QEMU's -icount the ticks are instructions / the calibration's
 * (a loop of 200000). Built and run (from the repository; examples/firmware has the board files):
 *
 *   E=examples/firmware; arm-none-eabi-gcc -std=c99 -O2 -fno-math-errno -mcpu=cortex-m4 -mthumb \
 *     -mfpu=fpv4-sp-d16 -mfloat-abi=hard -ffunction-sections -fdata-sections -DRLGD_USE_FLOAT \
 *     -Icsrc -Icsrc/tests bench/guard_m4.c csrc/*.c $E/startup_cm4.c --specs=rdimon.specs \
 *     -T $E/mps2_an386.ld -Wl,--gc-sections -lm -o guard_m4.elf
 *   qemu-system-arm -M mps2-an386 -nographic -semihosting-config enable=on,target=native \
 *     -icount shift=0 -kernel guard_m4.elf
 *
 * A benchmark tool, not part of the core. */
#include "rlgd_test.h"
#include <stdint.h>
#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)
static uint32_t ticks_between(uint32_t from, uint32_t to) { return (from - to) & 0x00FFFFFFu; }
#define N 40000
static rlgd_count z[N];
static rlgd_iqpipe p;
static rlgd_guard g;
int main(void)
{
    double h[81];
    int i, fl;
    uint64_t ticks = 0, empty = 0;
    uint32_t n = 100000u, t0;
    rlgd_iqkf_config cfg = rlgd_test_iq_config();
    rlgd_guard_config gc = rlgd_guard_default_config;
    rlgd_iqpipe_output o;
    gc.sigma = 0.534;
    gc.delay = 40;
    rlgd_test_lowpass(h, 81, 100.0 / 4000.0);
    if (rlgd_iqpipe_init(&p, h, 81, &cfg, rlgd_test_iq_gain8(), 8) != RLGD_OK) return 1;
    if (rlgd_guard_init(&g, &gc) != RLGD_OK) return 2;
    for (i = 0; i < N; ++i) {
        const double t = i / 4000.0;
        z[i] = (rlgd_count)floor(0.3 * i + 200.0 * sin(2 * 3.14159265358979 * 0.5 * t) +
                                 500.0 * sin(2 * 3.14159265358979 * 343.0 * t + 1.0) + 0.5);
    }
    z[6000] += 150; z[16001] -= 4000; z[26002] += 10000; z[33000] += 20;
    SYST_RVR = 0x00FFFFFFu; SYST_CVR = 0; SYST_CSR = 5u;
    for (i = 0; i < N; ++i) {
        const rlgd_real dz = i ? rlgd_iqkf_predict_dz(&p.kf) : 0;
        rlgd_count fed;
        t0 = SYST_CVR;
        fed = rlgd_guard_screen(&g, z[i], dz, &fl);
        ticks += ticks_between(t0, SYST_CVR);
        t0 = SYST_CVR;
        empty += ticks_between(t0, SYST_CVR);
        rlgd_iqpipe_step(&p, fed, &o);
    }
    t0 = SYST_CVR;
    __asm volatile("1: subs %0, %0, #1\n\tbne 1b" : "+r"(n) : : "cc");
    {
        const uint32_t cal = ticks_between(t0, SYST_CVR);
        printf("rlgd_guard_screen: %.1f SysTick ticks a sample (an empty interval %.1f), %lu for "
               "200000 instructions: %.0f instructions a sample; %d held, %d read errors\n",
               (double)ticks / N, (double)empty / N, (unsigned long)cal,
               (double)ticks / N * 200000.0 / cal, (int)g.rejected, (int)g.read_errors);
    }
    return 0;
}
