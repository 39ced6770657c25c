/* Peak stack of the library's heavy calls, measured by stack painting: each call runs on a thread whose stack
   (STACK_SIZE bytes, given with pthread_attr_setstack) was filled with a pattern beforehand; the bytes below the
   lowest one overwritten were never touched. The same measurement of an empty thread (the thread's own start-up
   and glibc's descriptor at the top of the given stack) is subtracted. `make stack` builds and runs it
   (mk/stack.mk: gcc -O2 by default, CC= and STACK_CFLAGS= to vary it). Prints one line per call. */
#define _POSIX_C_SOURCE 200809L
#define VIBROBED_IMPLEMENTATION
#include "vibrobed.h"

#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define STACK_SIZE (1024 * 1024)
#define PATTERN 0xA5

static vb_profile_node g_nodes[VB_MAX_STEPS];
static vb_ie_table g_table;
static int g_status;

typedef void (*job_fn)(void);

static void job_none(void) { g_status = VB_OK; }

static void solve_with(vb_integrator integrator, int with_profile)
{
    vb_params p = vb_params_default();
    vb_result r;
    vb_profile prof;
    p.integrator = integrator;
    vb_profile_init(&prof, g_nodes, VB_MAX_STEPS);
    g_status = vb_solve(&p, &r, with_profile ? &prof : NULL);
}

static void job_default(void) { solve_with(VB_INTEGRATOR_AUTO, 0); }
static void job_profile(void) { solve_with(VB_INTEGRATOR_AUTO, 1); }
static void job_dopri5(void) { solve_with(VB_INTEGRATOR_DOPRI5, 1); }
static void job_dop853(void) { solve_with(VB_INTEGRATOR_DOP853, 1); }
static void job_sine_table(void) { g_status = vb_ie_table_init(&g_table, VB_IE_SINE, 0.91); }

static void job_sine_solve(void)
{
    vb_params p = vb_params_default();
    vb_result r;
    p.input = VB_INPUT_SINE;
    p.ie_table = &g_table; /* built by job_sine_table before */
    g_status = vb_solve(&p, &r, NULL);
}

static void job_target(void)
{
    vb_params p = vb_params_default(), q;
    vb_result r;
    g_status = vb_solve_target(&p, VB_TARGET_ZM, 5.0, 0.0, &q, &r);
}

static void *run(void *arg)
{
    (*(job_fn *)arg)();
    return NULL;
}

/* bytes of the stack the job touched, or -1 */
static long measure(job_fn job)
{
    unsigned char *mem = (unsigned char *)malloc(STACK_SIZE);
    pthread_attr_t attr;
    pthread_t th;
    long i;
    if (!mem) return -1;
    memset(mem, PATTERN, STACK_SIZE);
    if (pthread_attr_init(&attr) != 0 || pthread_attr_setstack(&attr, mem, STACK_SIZE) != 0 ||
        pthread_create(&th, &attr, run, &job) != 0 || pthread_join(th, NULL) != 0) {
        free(mem);
        return -1;
    }
    pthread_attr_destroy(&attr);
    for (i = 0; i < STACK_SIZE && mem[i] == PATTERN; ++i) /* the stack grows down: untouched bytes at the bottom */
        ;
    free(mem);
    return STACK_SIZE - i;
}

int main(void)
{
    static const struct {
        const char *name;
        job_fn fn;
    } jobs[] = {{"vb_solve, default bed (auto: DOP853 at rtol 1e-8), no profile", job_default},
                {"vb_solve, default bed, with a profile", job_profile},
                {"vb_solve, default bed, DOPRI5, with a profile", job_dopri5},
                {"vb_solve, default bed, DOP853, with a profile", job_dop853},
                {"vb_ie_table_init(VB_IE_SINE, e_b = 0.91)", job_sine_table},
                {"vb_solve, default bed, --input sine (table built)", job_sine_solve},
                {"vb_solve_target, z_m* = 5", job_target}};
    long base;
    size_t k;
    int bad;
    /* each job once on the main thread first: the dynamic linker's lazy binding of libm (its resolver saves the
       vector registers on the stack, ~1-3 KiB) happens there, once per process, and is not the library's */
    for (k = 0; k < sizeof jobs / sizeof jobs[0]; ++k) jobs[k].fn();
    base = measure(job_none);
    bad = base < 0;
    printf("stack: an empty thread touches %ld bytes (subtracted below)\n", base);
    for (k = 0; k < sizeof jobs / sizeof jobs[0]; ++k) {
        long used = measure(jobs[k].fn);
        if (used < 0 || g_status != VB_OK) {
            printf("stack: %s: failed (status %s)\n", jobs[k].name, vb_status_name(g_status));
            bad = 1;
            continue;
        }
        printf("stack: %-62s %6ld bytes (%.1f KiB)\n", jobs[k].name, used - base, (used - base) / 1024.0);
    }
    return bad;
}
