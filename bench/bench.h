/* Shared declarations of the benchmark program build/bench/bench (see bench/README.md).
   One process runs everything, so vibrobed and the GSL peer are timed in the same run on the same machine. */
#ifndef VB_BENCH_H
#define VB_BENCH_H

#include "vibrobed.h"
#include <stdio.h>

/* ---- timing (bench/common.c) ---- */
double bench_now(void);              /* seconds, CLOCK_MONOTONIC */
extern volatile double bench_sink;   /* results are folded into this so nothing is optimised away */
double bench_median(double *v, int n); /* sorts v */

/* ---- one solve, by any method ---- */
typedef struct bench_solve {
    int status;                      /* VB_OK, or the method's failure code */
    double zm, Tm, eta0, T0;
    double err_zm, err_Tm;           /* the method's own error estimate (vibrobed only; else -1) */
    long n_rhs, n_rhs_last, n_shots;
    int n_outer;
    double jac[2][2];                /* vibrobed's Jacobian at the solution (for warm starts) */
} bench_solve;

/* Run solve(ctx, out) until at least min_total seconds have been spent and min_reps made (at most max_reps);
   return the median wall time of one call in seconds, *reps the number of calls. *out holds the last result. */
typedef void (*bench_solve_fn)(void *ctx, bench_solve *out);
#define BENCH_MAX_REPS 2000
double bench_time_solve(bench_solve_fn solve, void *ctx, bench_solve *out, double min_total, int min_reps,
                        int max_reps, int *reps);

/* ---- DOPRI5 against DOP853 in shots and solves (bench/dop853.c) ---- */
void bench_dop853(int quick);

/* ---- microbenchmarks (bench/micro.c) and the energy input (bench/energy.c) ---- */
void bench_micro(FILE *csv, int quick);
void bench_energy(void); /* energy-input evaluations, tables, solves with each input */

/* ---- the GSL peer (bench/gsl_peer.c) ---- */
enum { PEER_RKF45 = 0, PEER_RK8PD = 1, PEER_N = 2 };
typedef struct peer peer;           /* GSL stepper, evolve and root solvers for one bed, allocated once */
const char *peer_name(int stepper); /* "gsl-rkf45", "gsl-rk8pd" */
peer *peer_new(const vb_params *p, int stepper); /* NULL on failure (invalid p, not Warr-Huntley, no memory) */
void peer_free(peer *P);
/* The paper's nested shooting with gsl_odeiv2 and gsl_root_fsolver_brent at tolerance tol. */
void peer_solve(peer *P, double tol, bench_solve *out);
/* One shot from (eta0, T0) at tolerance tol: returns 1 if it reached z_top; adds its accepted steps and RHS
   calls to *n_steps and *n_rhs. */
int peer_shoot_once(peer *P, double tol, double eta0, double T0, long *n_steps, long *n_rhs);
/* The same shot as residuals F = (J_top/(2 J0 - J_top), ln(N_model/N)) and its z_m*, T_m*; adds its RHS calls
   to *n_rhs; returns 1 if it reached z_top (F[1], zm, Tm are NAN otherwise). */
int peer_shot_F(peer *P, double tol, double eta0, double T0, double F[2], double *zm, double *Tm, long *n_rhs);
const vb_model *peer_model(const peer *P);
double peer_T_hi(const peer *P); /* just below the Warr-Huntley input's critical temperature */

/* ---- the fair peer (bench/fair_peer.c): GSL on vibrobed's own shot system, Newton or hybridsj, timed
   side by side with vb_solve at equal error ---- */
void bench_fair(int quick);

#endif
