/* driver_random.c: a seeded random driver for fuzz_api.c, for compilers without libFuzzer.
 *
 *   fuzz_random [--seed S] [--seconds T] [--iterations N] [--max-len L] [FILE...]
 *
 * Without FILEs it calls LLVMFuzzerTestOneInput on random inputs (input i of seed S is the same on
 * every machine: splitmix64 of S and i) until T seconds (default 10) or N inputs have passed. With
 * FILEs it replays each (a libFuzzer crash file, or one this driver wrote). On a failed check or a
 * sanitizer report (run with ASAN_OPTIONS=abort_on_error=1 UBSAN_OPTIONS=abort_on_error=1) the input
 * is written to fuzz-crash-S-i and its seed and index printed: `fuzz_random --seed S --only i` runs
 * that input alone. Exit 0 when every input passed.
 */
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define MAX_LEN 65536

static uint8_t buf[MAX_LEN];
static size_t buf_len;
static unsigned long long cur_seed, cur_index;
static int replaying;

static uint64_t splitmix64(uint64_t *x)
{
    uint64_t z = (*x += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

static void make_input(unsigned long long seed, unsigned long long index, size_t max_len)
{
    uint64_t state = seed * 0x100000001B3ULL ^ (index + 1) * 0xD6E8FEB86659FD93ULL;
    size_t i;
    buf_len = (size_t)(splitmix64(&state) % (max_len + 1));
    for (i = 0; i < buf_len; i += 8) {
        uint64_t v = splitmix64(&state);
        size_t j;
        for (j = 0; j < 8 && i + j < buf_len; ++j) buf[i + j] = (uint8_t)(v >> (8 * j));
    }
}

static void on_abort(int sig)
{
    char name[96];
    FILE *f;
    (void)sig;
    if (!replaying) {
        sprintf(name, "fuzz-crash-%llu-%llu", cur_seed, cur_index);
        f = fopen(name, "wb");
        if (f) {
            fwrite(buf, 1, buf_len, f);
            fclose(f);
        }
        fprintf(stderr, "fuzz_random: input %llu of seed %llu failed; written to %s "
                "(rerun: fuzz_random --seed %llu --only %llu)\n", cur_index, cur_seed, name,
                cur_seed, cur_index);
    }
    signal(SIGABRT, SIG_DFL);
    abort();
}

int main(int argc, char **argv)
{
    unsigned long long seed = 1, iterations = 0, only = 0;
    int have_only = 0, nfiles = 0, i;
    double seconds = 10.0;
    size_t max_len = 4096;
    time_t start;
    for (i = 1; i < argc; ++i) {
        if (!strcmp(argv[i], "--seed") && i + 1 < argc) seed = strtoull(argv[++i], 0, 10);
        else if (!strcmp(argv[i], "--seconds") && i + 1 < argc) seconds = atof(argv[++i]);
        else if (!strcmp(argv[i], "--iterations") && i + 1 < argc) iterations = strtoull(argv[++i], 0, 10);
        else if (!strcmp(argv[i], "--only") && i + 1 < argc) { only = strtoull(argv[++i], 0, 10); have_only = 1; }
        else if (!strcmp(argv[i], "--max-len") && i + 1 < argc) {
            max_len = (size_t)strtoull(argv[++i], 0, 10);
            if (max_len > MAX_LEN) max_len = MAX_LEN;
        } else if (argv[i][0] == '-') {
            fprintf(stderr, "usage: fuzz_random [--seed S] [--seconds T] [--iterations N] "
                            "[--max-len L] [--only I] [FILE...]\n");
            return 2;
        } else {
            FILE *f = fopen(argv[i], "rb");
            if (!f) {
                fprintf(stderr, "fuzz_random: cannot open %s\n", argv[i]);
                return 2;
            }
            buf_len = fread(buf, 1, MAX_LEN, f);
            fclose(f);
            replaying = 1;
            LLVMFuzzerTestOneInput(buf, buf_len);
            ++nfiles;
        }
    }
    if (nfiles) {
        printf("fuzz_random: %d file(s) replayed, no failure\n", nfiles);
        return 0;
    }
    signal(SIGABRT, on_abort);
    cur_seed = seed;
    if (have_only) {
        cur_index = only;
        make_input(seed, only, max_len);
        LLVMFuzzerTestOneInput(buf, buf_len);
        printf("fuzz_random: input %llu of seed %llu passed\n", only, seed);
        return 0;
    }
    start = time(0);
    for (cur_index = 0;; ++cur_index) {
        if (iterations && cur_index >= iterations) break;
        if (!iterations && difftime(time(0), start) >= seconds) break;
        make_input(seed, cur_index, max_len);
        LLVMFuzzerTestOneInput(buf, buf_len);
    }
    printf("fuzz_random: %llu inputs of seed %llu in %.0f s, no failure\n", cur_index, seed,
           difftime(time(0), start));
    return 0;
}
