/* Test equations with exact solutions and small helpers, shared by the integrator tests (DOPRI5 in
   tests/test_integrator.c, DOP853 in tests/test_dop853.c). Include after vibrobed.h and vb_test.h. */
#ifndef VB_ODE_TEST_H
#define VB_ODE_TEST_H

#define PI 3.14159265358979323846

/* ------------------------------------------------------------------------------------------------
   Right-hand sides with exact solutions
   ------------------------------------------------------------------------------------------------ */
static int rhs_decay(void *u, double t, const double *y, double *d) /* y = exp(-t) */
{
    (void)u;
    (void)t;
    d[0] = -y[0];
    return 0;
}
static void exact_decay(double t, double *y) { y[0] = exp(-t); }

static int rhs_cos(void *u, double t, const double *y, double *d) /* y = sin t */
{
    (void)u;
    (void)y;
    d[0] = cos(t);
    return 0;
}
static void exact_cos(double t, double *y) { y[0] = sin(t); }

static int rhs_ycos(void *u, double t, const double *y, double *d) /* y = exp(sin t) */
{
    (void)u;
    d[0] = y[0] * cos(t);
    return 0;
}
static void exact_ycos(double t, double *y) { y[0] = exp(sin(t)); }

static int rhs_osc(void *u, double t, const double *y, double *d) /* (cos t, -sin t) */
{
    (void)u;
    (void)t;
    d[0] = y[1];
    d[1] = -y[0];
    return 0;
}
static void exact_osc(double t, double *y)
{
    y[0] = cos(t);
    y[1] = -sin(t);
}

static int rhs_one(void *u, double t, const double *y, double *d) /* y = y0 + t */
{
    (void)u;
    (void)t;
    (void)y;
    d[0] = 1.0;
    return 0;
}

static int rhs_msin(void *u, double t, const double *y, double *d) /* y = cos t */
{
    (void)u;
    (void)y;
    d[0] = -sin(t);
    return 0;
}

typedef struct ode_case {
    const char *name;
    vb_ode_rhs_fn rhs;
    void (*exact)(double t, double *y);
    int dim;
    double t1;
} ode_case;

static vb_ode_problem make_problem(int dim, vb_ode_rhs_fn rhs, void *user)
{
    vb_ode_problem p;
    memset(&p, 0, sizeof p);
    p.dim = dim;
    p.rhs = rhs;
    p.user = user;
    return p;
}

static vb_ode_options make_options(double rtol, double atol)
{
    vb_ode_options o;
    int i;
    memset(&o, 0, sizeof o);
    o.rtol = rtol;
    for (i = 0; i < VB_ODE_MAX_DIM; ++i) o.atol[i] = atol;
    return o;
}

/* Fixed step h: a huge tolerance so that no step is rejected, h0 = hmax = h so that it never grows. */
static vb_ode_options fixed_options(double h)
{
    vb_ode_options o = make_options(1e3, 1e3);
    o.h0 = h;
    o.hmax = h;
    return o;
}

static double max_abs_err(int dim, const double *y, const double *ex)
{
    double e = 0.0;
    int i;
    for (i = 0; i < dim; ++i)
        if (fabs(y[i] - ex[i]) > e) e = fabs(y[i] - ex[i]);
    return e;
}

#endif
