/*
 * Timing harness for the CasADi-generated WMR control step (build/wmr_casadi_gen.c).
 *
 *   wmr_casadi_harness ITERS REPEATS < cases.txt
 *
 * stdin: NCASES, then per case 13 numbers: x[5] t theta_hat[6] sigma.
 * stdout:
 *   OUT k v0 v1 ... v21     outputs of case k (ua_cmd 2, ua_sat 2, W 2x6 column-major,
 *                           theta_hat_dot 6), printed with %.17g
 *   NS  rep ns_per_call     one line per repeat, timing ITERS calls on the LAST case
 *   SINK value              keeps the loop's results observable
 *
 * The generated function lives in another translation unit (no LTO), so each call is
 * a real call that cannot be hoisted out of the loop.
 */
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "wmr_casadi_gen.h"

#define N_IN 13
#define N_OUT 22

static double now_ns(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

int main(int argc, char **argv) {
    long iters = argc > 1 ? atol(argv[1]) : 1000000;
    int repeats = argc > 2 ? atoi(argv[2]) : 7;
    int ncases;
    if (scanf("%d", &ncases) != 1 || ncases < 1) {
        fprintf(stderr, "harness: expected NCASES on stdin\n");
        return 1;
    }
    double *in = malloc(sizeof(double) * N_IN * (size_t)ncases);
    for (int i = 0; i < N_IN * ncases; ++i) {
        if (scanf("%lf", &in[i]) != 1) {
            fprintf(stderr, "harness: short input at number %d\n", i);
            return 1;
        }
    }

    casadi_int sz_arg, sz_res, sz_iw, sz_w;
    if (wmr_step_work(&sz_arg, &sz_res, &sz_iw, &sz_w)) return 1;
    if (wmr_step_n_in() != 4 || wmr_step_n_out() != 4) {
        fprintf(stderr, "harness: unexpected signature\n");
        return 1;
    }
    const casadi_real **arg = malloc(sizeof(casadi_real *) * (size_t)(sz_arg > 4 ? sz_arg : 4));
    casadi_real **res = malloc(sizeof(casadi_real *) * (size_t)(sz_res > 4 ? sz_res : 4));
    casadi_int *iw = malloc(sizeof(casadi_int) * (size_t)(sz_iw > 0 ? sz_iw : 1));
    casadi_real *w = malloc(sizeof(casadi_real) * (size_t)(sz_w > 0 ? sz_w : 1));
    double out[N_OUT];
    res[0] = out;        /* ua_cmd        2 */
    res[1] = out + 2;    /* ua_sat        2 */
    res[2] = out + 4;    /* W 2x6        12 (column-major) */
    res[3] = out + 16;   /* theta_hat_dot 6 */

    wmr_step_incref();
    int mem = wmr_step_checkout();
    for (int k = 0; k < ncases; ++k) {
        const double *c = in + N_IN * k;
        arg[0] = c;       /* x         5 */
        arg[1] = c + 5;   /* t         1 */
        arg[2] = c + 6;   /* theta_hat 6 */
        arg[3] = c + 12;  /* sigma     1 */
        if (wmr_step(arg, res, iw, w, mem)) return 1;
        printf("OUT %d", k);
        for (int j = 0; j < N_OUT; ++j) printf(" %.17g", out[j]);
        printf("\n");
    }

    /* time the last case */
    double sink = 0.0;
    for (long i = 0; i < iters / 10; ++i) { /* warm-up */
        wmr_step(arg, res, iw, w, mem);
        sink += out[16];
    }
    for (int rep = 0; rep < repeats; ++rep) {
        double t0 = now_ns();
        for (long i = 0; i < iters; ++i) {
            wmr_step(arg, res, iw, w, mem);
            sink += out[16];
        }
        double t1 = now_ns();
        printf("NS %d %.3f\n", rep, (t1 - t0) / (double)iters);
    }
    printf("SINK %.17g\n", sink);
    wmr_step_release(mem);
    wmr_step_decref();
    free(in); free(arg); free(res); free(iw); free(w);
    return 0;
}
