/* core_driver.c: runs one C object of the core over a record, for bench/bench_core_instructions.py.
 *
 *     core_driver LIBRARY KIND STATE COUNTS PICKOFF|- [GUARD]
 *
 * LIBRARY is the shared core the Python package loads (librlgdemod_core.so or _f32); KIND is
 * demod, iqpipe or pipeline; STATE holds the bytes of the object as Python initialised it (the
 * C objects hold no pointers, so the bytes are the object); COUNTS n int64 counts; PICKOFF n
 * float64 values or "-". The block function (rlgd_*_process) runs once over the record, writing
 * every output, so that valgrind --tool=callgrind --toggle-collect=rlgd_*_process counts its
 * instructions exactly. With the environment variable CORE_DRIVER_REPEAT=R, the block function runs
 * R times, each from the object's bytes as read, and the best wall time per sample is printed (a
 * timing without Python; the machine's load still shows). With GUARD (the bytes of the rlgd_guard in front of the method), the guarded
 * block function (rlgd_guard_*_process, what rlgdemod runs) instead. A benchmark tool, not part of the core: it may allocate and print.
 */
#define _POSIX_C_SOURCE 199309L /* clock_gettime */
#include <dlfcn.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static void *slurp(const char *path, long *size)
{
    FILE *f = fopen(path, "rb");
    void *buf;
    if (!f) { perror(path); exit(2); }
    fseek(f, 0, SEEK_END);
    *size = ftell(f);
    fseek(f, 0, SEEK_SET);
    buf = malloc((size_t)*size + 16);
    if (!buf || fread(buf, 1, (size_t)*size, f) != (size_t)*size) { perror(path); exit(2); }
    fclose(f);
    return buf;
}

typedef void (*demod_fn)(void *, const int64_t *, const double *, int64_t, double *, double *,
                         double *, double *);
typedef void (*iqpipe_fn)(void *, const int64_t *, int64_t, double *, double *, double *,
                          double *, double *);
typedef void (*pipeline_fn)(void *, const int64_t *, int64_t, double *, double *, double *,
                            double *);
typedef void (*guard_demod_fn)(void *, void *, const int64_t *, const double *, const int64_t *,
                               int64_t, double *, double *, double *, double *, unsigned char *);
typedef void (*guard_iqpipe_fn)(void *, void *, const int64_t *, const int64_t *, int64_t,
                                double *, double *, double *, double *, double *, unsigned char *);
typedef void (*guard_pipeline_fn)(void *, void *, const int64_t *, const int64_t *, int64_t,
                                  double *, double *, double *, double *, unsigned char *);

static long state_bytes(const char *path)
{
    FILE *f = fopen(path, "rb");
    long size;
    if (!f) { perror(path); exit(2); }
    fseek(f, 0, SEEK_END);
    size = ftell(f);
    fclose(f);
    return size;
}

/* The bytes of a file in 64-byte aligned memory of their own. */
static void *object(const char *path)
{
    long size;
    void *bytes = slurp(path, &size), *obj = aligned_alloc(64, ((size_t)size + 63) / 64 * 64);
    memcpy(obj, bytes, (size_t)size);
    free(bytes);
    return obj;
}

int main(int argc, char **argv)
{
    long counts_size, pk_size = 0;
    void *lib, *obj, *guard = NULL;
    int64_t *z, n, i;
    double *pk = NULL, *out[5], check = 0;
    unsigned char *rejected;
    if (argc != 6 && argc != 7) {
        fprintf(stderr, "usage: core_driver LIBRARY demod|iqpipe|pipeline STATE COUNTS PICKOFF|- "
                        "[GUARD]\n");
        return 2;
    }
    lib = dlopen(argv[1], RTLD_NOW);
    if (!lib) { fprintf(stderr, "%s\n", dlerror()); return 2; }
    obj = object(argv[3]);
    z = slurp(argv[4], &counts_size);
    n = counts_size / 8;
    if (strcmp(argv[5], "-") != 0) pk = slurp(argv[5], &pk_size);
    if (argc == 7) guard = object(argv[6]);
    for (i = 0; i < 5; ++i) out[i] = calloc((size_t)(2 * n), sizeof(double));
    rejected = calloc((size_t)n + 1, 1);
    {
    const char *rep_env = getenv("CORE_DRIVER_REPEAT");
    const int repeats = rep_env ? atoi(rep_env) : 1;
    const size_t obj_size = (size_t)state_bytes(argv[3]), guard_size = guard ? (size_t)state_bytes(argv[6]) : 0;
    void *obj0 = malloc(obj_size), *guard0 = guard ? malloc(guard_size) : NULL;
    double best = 1e300;
    int r;
    memcpy(obj0, obj, obj_size);
    if (guard) memcpy(guard0, guard, guard_size);
    for (r = 0; r < repeats; ++r) {
    struct timespec t0, t1;
    memcpy(obj, obj0, obj_size);
    if (guard) memcpy(guard, guard0, guard_size);
    clock_gettime(CLOCK_MONOTONIC, &t0);
    if (guard && strcmp(argv[2], "demod") == 0) {
        guard_demod_fn f = (guard_demod_fn)dlsym(lib, "rlgd_guard_demod_process");
        f(guard, obj, z, pk, NULL, n, out[0], out[1], out[2], out[3], rejected);
    } else if (guard && strcmp(argv[2], "iqpipe") == 0) {
        guard_iqpipe_fn f = (guard_iqpipe_fn)dlsym(lib, "rlgd_guard_iqpipe_process");
        f(guard, obj, z, NULL, n, out[0], out[1], out[2], out[3], out[4], rejected);
    } else if (guard && strcmp(argv[2], "pipeline") == 0) {
        guard_pipeline_fn f = (guard_pipeline_fn)dlsym(lib, "rlgd_guard_pipeline_process");
        f(guard, obj, z, NULL, n, out[0], out[1], out[2], out[3], rejected);
    } else if (strcmp(argv[2], "demod") == 0) {
        demod_fn f = (demod_fn)dlsym(lib, "rlgd_demod_process");
        f(obj, z, pk, n, out[0], out[1], out[2], out[3]);
    } else if (strcmp(argv[2], "iqpipe") == 0) {
        iqpipe_fn f = (iqpipe_fn)dlsym(lib, "rlgd_iqpipe_process");
        f(obj, z, n, out[0], out[1], out[2], out[3], out[4]);
    } else if (strcmp(argv[2], "pipeline") == 0) {
        pipeline_fn f = (pipeline_fn)dlsym(lib, "rlgd_pipeline_process");
        f(obj, z, n, out[0], out[1], out[2], out[3]);
    } else {
        fprintf(stderr, "unknown kind %s\n", argv[2]);
        return 2;
    }
    clock_gettime(CLOCK_MONOTONIC, &t1);
    {
        const double ns = ((double)(t1.tv_sec - t0.tv_sec) * 1e9 + (double)(t1.tv_nsec - t0.tv_nsec)) / (double)n;
        if (ns < best) best = ns;
    }
    }
    if (rep_env) printf("best of %d: %.2f ns/sample\n", repeats, best);
    }
    for (i = 0; i < n; ++i) check += out[0][i] - (double)z[i];
    printf("%lld samples, mean zero_lag - counts %.6g\n", (long long)n, check / (double)n);
    return 0;
}
