/* core_probe.c -- two kinds of work that tell what two programs at once
 * share on this machine: `spin N` keeps to registers (four chains of N
 * dependent multiply-adds), `stream MB REPS` sums an array of MB megabytes
 * REPS times (memory bandwidth once MB outgrows the caches).  Each prints a
 * number that depends on all its work, so none of it can be left out.
 * bench/two_cores.sh runs each alone and two at once. */
#include <stdio.h>
#include <stdlib.h>

static double spin(long n, double seed)
{
    double a = seed, b = seed + 0.1, c = seed + 0.2, d = seed + 0.3;
    for (long i = 0; i < n; i++) {
        a = a * 0.9999999 + 1e-7;
        b = b * 0.9999998 + 2e-7;
        c = c * 0.9999997 + 3e-7;
        d = d * 0.9999996 + 4e-7;
    }
    return a + b + c + d;
}

static double stream(size_t bytes, long reps)
{
    size_t n = bytes / sizeof(double);
    double *x = malloc(n * sizeof *x), s = 0;
    if (!x) {
        fprintf(stderr, "core_probe: out of memory\n");
        exit(1);
    }
    for (size_t i = 0; i < n; i++) x[i] = (double)i;
    for (long r = 0; r < reps; r++)
        for (size_t i = 0; i < n; i++) s += x[i];
    free(x);
    return s;
}

int main(int argc, char **argv)
{
    if (argc == 3 && argv[1][0] == 's' && argv[1][1] == 'p') {
        printf("%.17g\n", spin(atol(argv[2]), argc * 0.5));
        return 0;
    }
    if (argc == 4 && argv[1][0] == 's' && argv[1][1] == 't') {
        printf("%.17g\n", stream((size_t)atol(argv[2]) << 20, atol(argv[3])));
        return 0;
    }
    fprintf(stderr, "usage: core_probe spin N | core_probe stream MB REPS\n");
    return 2;
}
