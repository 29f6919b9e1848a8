/* main.c: rlgdemod on a microcontroller, as firmware runs it.
 *
 * A timer interrupt at the sample rate reads each gyro's hardware up/down counter (16 or 32 bits),
 * unwraps it to the 64-bit count (rlgd_unwrap) and runs one step of the demodulator (rlgd_demod,
 * configured by the `const` tables that `rlgdemod export-c` wrote) behind the read-error guard
 * (rlgd_guard_demod_step: a count the model cannot have produced does not move the state, a slip
 * is followed), as the package runs it; the main loop prints what the interrupt produced. Built
 * with -DRLGD_EXAMPLE_GUARD=0 (make GUARD=0) the interrupt runs the demodulator alone
 * (rlgd_demod_step: the package's guard=False), in less memory. Here the "hardware" is a recorded counter sequence (recording.h, written by
 * make_recording.py from rlgdemod's simulator), fed one sample at a time into the counter
 * registers, and the interrupt is called as the timer would call it.
 *
 * The same file builds on the desktop (any C99 compiler) and for a Cortex-M4F (startup_cm4.c,
 * mps2_an386.ld: Arm's MPS2 AN386 board, which QEMU models; output by semihosting). On the board,
 * SysTick counts the cycles spent in the interrupt (under QEMU's -icount, instructions).
 *
 * Output, one line per sample: for each axis the count Z(k) (decimal) and the zero-lag angle
 * relative to it, zl(k) - Z(k) in pulses, as the bits of the rlgd_real (hex: exact, and no
 * floating-point formatting on the target); the absolute angle is Z(k) + zl(k) - Z(k). A final
 * line "# samples N axes A ticks T calibration_ticks_200000 C rejected R read_errors E jumps J"
 * reports the interrupt's cost (T SysTick ticks in the interrupt over the record, C for a loop of
 * 200000 instructions) and what the guard did, summed over the axes: R samples held, E of them
 * read errors, J slips followed.
 */
#include <stdio.h>
#include <string.h>

#include "rlgdemod.h"
#include "gyros.h"       /* from `rlgdemod export-c --name gyros`: gyros_axes[], gyros_init_axis */
#include "recording.h"   /* RECORDING_*: the counter readings */

#if RECORDING_NUM_AXES != GYROS_NUM_AXES
#error "the recording and the exported configuration have a different number of axes"
#endif
#define AXES RECORDING_NUM_AXES
#ifndef RLGD_EXAMPLE_GUARD
#define RLGD_EXAMPLE_GUARD 1
#endif

/* ---- the hardware, as the firmware sees it ---------------------------------------------------- */
static volatile uint32_t counter_register[AXES]; /* the gyros' up/down counters */

#ifdef RLGD_EXAMPLE_SYSTICK
/* SysTick (Armv7-M system timer), counting down from 2^24 - 1 at the core clock */
#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)
static void ticks_start(void)
{
    SYST_RVR = 0x00FFFFFFu;
    SYST_CVR = 0;
    SYST_CSR = 5u; /* enable, core clock, no interrupt */
}
static uint32_t ticks_now(void) { return SYST_CVR; }
static uint32_t ticks_between(uint32_t from, uint32_t to) { return (from - to) & 0x00FFFFFFu; }
/* SysTick's ticks for a loop of exactly 2 * 100000 instructions (subs + bne): under QEMU's -icount
 * the ratio is the instructions per tick. */
static uint32_t ticks_of_200000_instructions(void)
{
    uint32_t n = 100000u;
    const uint32_t t0 = ticks_now();
    __asm volatile("1: subs %0, %0, #1\n\tbne 1b" : "+r"(n) : : "cc");
    return ticks_between(t0, ticks_now());
}
#else
static uint32_t ticks_of_200000_instructions(void) { return 0; }
static void ticks_start(void) {}
static uint32_t ticks_now(void) { return 0; }
static uint32_t ticks_between(uint32_t from, uint32_t to) { return from - to; }
#endif

/* ---- the firmware's state: caller-owned, static, sized at compile time ------------------------- */
static rlgd_unwrap unwrap[AXES];
static rlgd_demod demod[AXES];
#if RLGD_EXAMPLE_GUARD
static rlgd_guard guard[AXES];
#endif

/* what the interrupt hands to the main loop (a one-sample mailbox: the loop here keeps up) */
static rlgd_demod_output latest[AXES];
static volatile int fresh;
static uint64_t isr_ticks; /* cycles spent in the interrupt, summed */

/* The sample-rate timer's interrupt: read, unwrap, demodulate. Nothing else. (External, as a
 * vector-table handler is: its call graph in the image is what the float-only check reads.) */
void sample_timer_isr(void);
void sample_timer_isr(void)
{
    const uint32_t t0 = ticks_now();
    int a;
    for (a = 0; a < AXES; ++a) {
        const rlgd_count z = rlgd_unwrap_step(&unwrap[a], counter_register[a]);
#if RLGD_EXAMPLE_GUARD
        (void)rlgd_guard_demod_step(&guard[a], &demod[a], z, 0, 0, &latest[a]);
#else
        rlgd_demod_step(&demod[a], z, 0, &latest[a]);
#endif
    }
    isr_ticks += ticks_between(t0, ticks_now());
    fresh = 1;
}

/* ---- the recording: compiled in (recording.h), or streamed from a file (semihosting on the
 * board) for records too long to compile in: RECORDING_FILE names it, raw uint32 little-endian
 * readings, sample x axis. */
#ifdef RECORDING_FILE
static FILE *recording_file;
static uint32_t chunk[512][AXES];
static int64_t chunk_start = -1, chunk_len = 0;
static const uint32_t *reading(int64_t k)
{
    if (k >= chunk_start + chunk_len) {
        chunk_start = k;
        chunk_len = (int64_t)fread(chunk, sizeof chunk[0], 512, recording_file);
        if (chunk_len <= 0) return 0;
    }
    return chunk[k - chunk_start];
}
#else
static const uint32_t *reading(int64_t k) { return recording_raw[k]; }
#endif

/* ---- output: hand-formatted (no printf of floating point on the target) ------------------------ */
static char line[64 * AXES];

static char *put_dec(char *p, int64_t v)
{
    char tmp[24];
    int n = 0;
    uint64_t u = v < 0 ? (uint64_t)0 - (uint64_t)v : (uint64_t)v;
    if (v < 0) *p++ = '-';
    do {
        tmp[n++] = (char)('0' + (int)(u % 10u));
        u /= 10u;
    } while (u);
    while (n) *p++ = tmp[--n];
    return p;
}

static char *put_hex_real(char *p, rlgd_real x)
{
    static const char digits[] = "0123456789abcdef";
    unsigned char b[sizeof(rlgd_real)];
    int i;
    memcpy(b, &x, sizeof b);
    for (i = (int)sizeof b - 1; i >= 0; --i) { /* little-endian target and host */
        *p++ = digits[b[i] >> 4];
        *p++ = digits[b[i] & 15];
    }
    return p;
}

int main(void)
{
    int64_t k;
    int a;
    static char outbuf[8192];
    setvbuf(stdout, outbuf, _IOFBF, sizeof outbuf);
#ifdef RECORDING_FILE
    recording_file = fopen(RECORDING_FILE, "rb");
    if (!recording_file) {
        printf("# error: cannot open %s\n", RECORDING_FILE);
        return 2;
    }
#endif

    for (a = 0; a < AXES; ++a) {
        rlgd_status st = rlgd_unwrap_init(&unwrap[a], RECORDING_COUNTER_BITS);
        if (st == RLGD_OK) st = gyros_init_axis(&demod[a], a);
#if RLGD_EXAMPLE_GUARD
        if (st == RLGD_OK) st = gyros_init_guard(&guard[a], a);
#endif
        if (st != RLGD_OK) {
            printf("# error: axis %d: %s\n", a, rlgd_status_string(st));
            return 2;
        }
        rlgd_unwrap_start_at(&unwrap[a], recording_start_count[a]);
    }
    printf("# rlgdemod %d, %s build, %d axes, state %d bytes per axis (rlgd_demod %d + "
           "rlgd_unwrap %d), read-error guard %d bytes per axis\n", RLGD_VERSION,
           sizeof(rlgd_real) == 4 ? "float" : "double", AXES,
           (int)(sizeof(rlgd_demod) + sizeof(rlgd_unwrap)), (int)sizeof(rlgd_demod),
           (int)sizeof(rlgd_unwrap), RLGD_EXAMPLE_GUARD ? (int)sizeof(rlgd_guard) : 0);

    ticks_start();
    for (k = 0; k < RECORDING_NUM_SAMPLES; ++k) {
        char *p = line;
        const uint32_t *raw = reading(k);
        if (!raw) {
            printf("# error: the recording ends at sample %ld\n", (long)k);
            return 2;
        }
        for (a = 0; a < AXES; ++a) counter_register[a] = raw[a]; /* the hardware */
        sample_timer_isr();                                                  /* the timer */
        /* the main loop: what the interrupt left */
        fresh = 0;
        if (k % RECORDING_PRINT_EVERY != 0) continue;
        for (a = 0; a < AXES; ++a) {
            p = put_dec(p, latest[a].origin);
            *p++ = ' ';
            p = put_hex_real(p, latest[a].zero_lag);
            *p++ = a + 1 < AXES ? ' ' : '\n';
        }
        fwrite(line, 1, (size_t)(p - line), stdout);
    }
    {
        char *p = line;
        p += sprintf(p, "# samples ");
        p = put_dec(p, RECORDING_NUM_SAMPLES);
        p += sprintf(p, " axes %d ticks ", AXES);
        p = put_dec(p, (int64_t)isr_ticks);
        p += sprintf(p, " calibration_ticks_200000 ");
        p = put_dec(p, (int64_t)ticks_of_200000_instructions());
        {
            int64_t counts[3] = {0, 0, 0};
#if RLGD_EXAMPLE_GUARD
            for (a = 0; a < AXES; ++a) {
                int64_t rejected, read_errors, jumps;
                rlgd_guard_stats(&guard[a], &rejected, &read_errors, &jumps, 0, 0);
                counts[0] += rejected;
                counts[1] += read_errors;
                counts[2] += jumps;
            }
#endif
            p += sprintf(p, " rejected ");
            p = put_dec(p, counts[0]);
            p += sprintf(p, " read_errors ");
            p = put_dec(p, counts[1]);
            p += sprintf(p, " jumps ");
            p = put_dec(p, counts[2]);
        }
        *p++ = '\n';
        fwrite(line, 1, (size_t)(p - line), stdout);
    }
    fflush(stdout);
    return 0;
}
