/*
 * driver.c -- run the C reference kernels of limit.c on the systems exported by
 * `cargo run --release -p padsim-dynamics --example perf_compare -- DIR`, time them and check
 * padsim's ZOH output against the C one.
 *
 *   cc -O3 -march=native -o driver driver.c limit.c && ./driver DIR [N] [REPEATS]
 *
 * Prints one line per n: "c <n> <steps/s median> <steps/s best> zoh-simd4 <max|dy|> <max|y|>
 * <steps/cpu-s median> <steps/cpu-s best>" (the last two per second of the thread's CPU time,
 * which a shared machine's other processes do not inflate).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

int lim_zoh(int n, int variant, long N, const double *AdT, const double *Bd,
            const double *C, const double *D, const double *u, double *y);

static double *load(const char *dir, const char *name, long count)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "rb");
    if (!f) { fprintf(stderr, "cannot open %s\n", path); exit(2); }
    double *v = malloc(sizeof(double) * (size_t)count);
    if (fread(v, sizeof(double), (size_t)count, f) != (size_t)count) {
        fprintf(stderr, "short read %s (want %ld doubles)\n", path, count); exit(2);
    }
    fclose(f);
    return v;
}

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static double cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int main(int argc, char **argv)
{
    const char *dir = argc > 1 ? argv[1] : "perf_export";
    long N = argc > 2 ? (long)atof(argv[2]) : 1000000;
    int reps = argc > 3 ? atoi(argv[3]) : 5;
    double *u = load(dir, "u.f64", N);
    double *y = malloc(sizeof(double) * 2 * (size_t)N);
    int ns[3] = {4, 8, 16};
    for (int t = 0; t < 3; t++) {
        int n = ns[t];
        char name[64];
        snprintf(name, sizeof name, "n%d_AdT.f64", n); double *AdT = load(dir, name, (long)n * n);
        snprintf(name, sizeof name, "n%d_Bd.f64", n);  double *Bd = load(dir, name, n);
        snprintf(name, sizeof name, "n%d_C.f64", n);   double *C = load(dir, name, 2L * n);
        snprintf(name, sizeof name, "n%d_D.f64", n);   double *D = load(dir, name, 2);
        snprintf(name, sizeof name, "n%d_y.f64", n);   double *yr = load(dir, name, 2 * N);
        lim_zoh(n, 2, N, AdT, Bd, C, D, u, y); /* warm-up */
        double rates[64], crates[64];
        if (reps > 64) reps = 64;
        for (int r = 0; r < reps; r++) {
            double t0 = now(), c0 = cpu_now();
            lim_zoh(n, 2, N, AdT, Bd, C, D, u, y);
            double c1 = cpu_now();
            rates[r] = N / (now() - t0);
            crates[r] = N / (c1 - c0);
        }
        qsort(rates, reps, sizeof(double), cmp);
        qsort(crates, reps, sizeof(double), cmp);
        double dmax = 0, ymax = 0;
        for (long k = 0; k < 2 * N; k++) {
            double d = fabs(y[k] - yr[k]);
            if (d > dmax) dmax = d;
            if (fabs(y[k]) > ymax) ymax = fabs(y[k]);
        }
        printf("c %d %.4e %.4e zoh-simd4 %.3e %.3e %.4e %.4e\n", n, rates[reps / 2], rates[reps - 1],
               dmax, ymax, crates[reps / 2], crates[reps - 1]);
        free(AdT); free(Bd); free(C); free(D); free(yr);
    }
    free(u); free(y);
    return 0;
}
