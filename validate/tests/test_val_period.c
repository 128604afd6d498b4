/* The oscillation metrics (val_period, val_compare_period_rows) on series whose period and decay
   are known in closed form. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>

#define TEST_FILES_DIR VAL_TEST_TMPDIR
#include "test_files.h"
#include "val_compare.h"
#include "val_period.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* q(t) = A exp(-lambda t) sin(2 pi t / T + phase) + r sin(2 pi f t) on t = 0, dt, ..., tend, written
   as a SPEC section 8 series (uy = q, the other columns 0 or constant) */
static const char *write_series(const char *name, double T, double lambda, double phase, double ripple, double f,
                                double dt, double tend)
{
    const char *path = path_of(name);
    FILE *o = fopen(path, "w");
    const long n = lround(tend / dt);
    assert_non_null(o);
    fputs("# case: osc\nt,ux,uy,sxx,syy,sxy,szz,K,U,D,Whg,E\n", o);
    for (long i = 0; i <= n; i++) {
        const double t = i * dt;
        const double q = 0.02 * exp(-lambda * t) * sin(2.0 * M_PI * t / T + phase) + ripple * sin(2.0 * M_PI * f * t);
        fprintf(o, "%.17g,0,%.17g,%.17g,0,0,0,1,1,0,0,2\n", t, q, 1e3 * q);
    }
    fclose(o);
    return path;
}

static void measure(const char *path, val_period *p)
{
    val_series *s = NULL;
    assert_int_equal(val_series_read(path, &s), SPH_OK);
    assert_int_equal(val_period_measure(s, "uy", INFINITY, p), SPH_OK);
    val_series_free(s);
}

/* An undamped sine sampled at dt = 1e-3: crossings at k T / 2; the first one counted is T/2 (t = 0 is
   where q starts, not a crossing), so over [0, 1] with T = 0.25 the crossings are 0.125 ... 0.875 (7),
   5 full periods. Linear interpolation at a zero of a sine errs by O(omega^2 dt^3) = 5e-8 s: 1e-6 T. */
static void test_sine(void **state)
{
    val_period p;
    (void)state;
    measure(write_series("sine.csv", 0.25, 0.0, 0.0, 0.0, 0.0, 1e-3, 1.0), &p);
    assert_int_equal(p.n_periods, 5);
    assert_near(p.mean, 0.25, 1e-6 * 0.25);
    assert_near(p.spread, 0.0, 2e-6 * 0.25);
    assert_int_equal(p.n_peaks, 6);
    /* peaks sampled at the outputs: each low by at most (omega dt)^2 / 8 = 7.9e-5 relative, so the
       fitted decay of an undamped sine is within about 2 x 7.9e-5 of 0 */
    assert_near(p.amp_decay, 0.0, 2e-4);
}

/* A damped sine, lambda = 0.4 / s: the peaks decay by exp(-lambda T) per period; the peak of a damped
   sine sits at a fixed offset before the undamped one, so ln|peak| is still linear in t. Tolerance as
   above (the sampling error of the peaks), the period as above. */
static void test_damped(void **state)
{
    val_period p;
    (void)state;
    measure(write_series("damped.csv", 0.26, 0.4, 0.3, 0.0, 0.0, 1e-3, 1.0), &p);
    assert_near(p.mean, 0.26, 1e-5 * 0.26);
    assert_near(p.amp_decay, 1.0 - exp(-0.4 * 0.26), 2e-4);
}

/* A ripple of 5 % of the amplitude at 40 times the frequency makes q cross 0 several times near each
   zero (its slope is twice the sine's); the band of 10 % counts each crossing once. A sign change lies
   within 0.05 / omega of the true zero, so each period within 0.1 / omega. */
static void test_ripple(void **state)
{
    val_period p;
    const double T = 0.25, omega = 2.0 * M_PI / T;
    (void)state;
    measure(write_series("ripple.csv", T, 0.0, 0.0, 0.05 * 0.02, 40.0 / T, 1e-4, 1.0), &p);
    assert_int_equal(p.n_periods, 5);
    assert_near(p.mean, T, 0.1 / omega);
    assert_true(p.spread <= 0.2 / omega);
}

/* No crossing: a monotone series has no period; a zero series is an error */
static void test_no_oscillation(void **state)
{
    val_period p;
    val_series *s = NULL;
    (void)state;
    measure(write_series("slow.csv", 8.0, 0.0, 0.0, 0.0, 0.0, 1e-2, 1.0), &p);
    assert_int_equal(p.n_periods, 0);
    assert_true(isnan(p.mean));
    assert_true(isnan(p.amp_decay));
    assert_int_equal(val_series_read(write_series("cols.csv", 0.25, 0.0, 0.0, 0.0, 0.0, 1e-3, 1.0), &s), SPH_OK);
    assert_int_equal(val_period_measure(s, "vy", INFINITY, &p), SPH_ECOLUMN);
    assert_int_equal(val_period_measure(s, "ux", INFINITY, &p), SPH_EMATH);
    val_series_free(s);
    write_file("flat.csv", "t,ux,uy,sxx,syy,sxy,szz,K,U,D,Whg,E\n0,0,0,0,0,0,0,1,1,0,0,2\n1,0,0,0,0,0,0,1,1,0,0,2\n");
    assert_int_equal(val_series_read(path_of("flat.csv"), &s), SPH_OK);
    assert_int_equal(val_period_measure(s, "uy", INFINITY, &p), SPH_EMATH);
    val_series_free(s);
}

static const char *plate_case = "[case]\nname = osc\n[geometry]\nW = 0.2\nH = 0.02\nclamped = left\n"
                                "[material]\nmodel = neo-hooke\nrho0 = 1000\nmu = 715563.5062611807\n"
                                "k = 3252032.520325204\n[initial]\nvx = 0\nvy = 0\n[time]\nend = 1\n"
                                "output = 1e-3\n[probes]\ndisplacement = 0.2, 0.01\nstress = 0.05, 0.01\n"
                                "[sph]\nparticles = 1111\n[period]\ncomponent = uy\ntheory = euler-bernoulli\n"
                                "[thresholds]\nperiod = 0.03\namp_decay = 0.01\n";

/* Euler-Bernoulli: E = 2e6, nu = 0.3975 from mu and k; omega^2 = E H^2 k^4 / (12 rho0 (1 - nu^2)) with
   k = 1.875 / 0.2: T = 0.25406063485842 s (evaluated independently); rounding only. Another clamp
   than exactly one edge: no cantilever, NaN. */
static void test_theory(void **state)
{
    sph_case *c = NULL;
    (void)state;
    write_file("osc.ini", plate_case);
    assert_int_equal(sph_case_read(path_of("osc.ini"), &c), SPH_OK);
    assert_near(val_period_theory(c), 0.25406063485842, 1e-12);
    c->clamped[SPH_EDGE_RIGHT] = 1;
    assert_true(isnan(val_period_theory(c)));
    sph_case_free(c);
}

static const val_row *find(const val_row *rows, size_t n, const char *metric, const char *reference)
{
    for (size_t i = 0; i < n; i++)
        if (!strcmp(rows[i].metric, metric) && !strcmp(rows[i].reference, reference))
            return &rows[i];
    fail_msg("no row %s against %s", metric, reference);
    return NULL;
}

/* The rows: a run with a 2 % longer period against a gold with est_err_period 1e-3: value 0.02, PASS
   under 0.03; the theory row info with |T - T_EB| / T_EB; the decay difference against the gold's. */
static void test_rows(void **state)
{
    sph_case *c = NULL;
    val_series *run = NULL, *gold = NULL;
    val_row rows[VAL_COMPARE_MAX_ROWS];
    val_compare_input in = {0};
    size_t n = 0;
    FILE *g;
    char line[256];
    (void)state;
    write_file("osc.ini", plate_case);
    assert_int_equal(sph_case_read(path_of("osc.ini"), &c), SPH_OK);
    write_series("run.csv", 0.255 * 1.02, 0.2, 0.0, 0.0, 0.0, 1e-3, 1.0);
    write_series("gold0.csv", 0.255, 0.0, 0.0, 0.0, 0.0, 1e-3, 1.0);
    /* the gold: the same series with its error estimates in the header */
    g = fopen(path_of("gold.csv"), "w");
    assert_non_null(g);
    fputs("# est_err_u: 0.01\n# est_err_sigma: 0.01\n# est_err_period: 1e-3\n# est_err_amp_decay: 1e-4\n", g);
    {
        FILE *src = fopen(path_of("gold0.csv"), "r");
        assert_non_null(src);
        while (fgets(line, sizeof line, src))
            fputs(line, g);
        fclose(src);
    }
    fclose(g);
    assert_int_equal(val_series_read(path_of("run.csv"), &run), SPH_OK);
    assert_int_equal(val_series_read(path_of("gold.csv"), &gold), SPH_OK);
    in.c = c;
    in.kernel = "corrected";
    in.particles = 1111;
    in.run = run;
    in.gold = gold;
    assert_int_equal(val_compare_rows(&in, rows, &n), SPH_OK);
    {
        const val_row *p = find(rows, n, "period", "fem"), *th = find(rows, n, "period_th", "theory");
        const val_row *d = find(rows, n, "amp_decay", "fem"), *m = find(rows, n, "period_mean", "run");
        /* both periods measured to 1e-6 relative (test_sine) */
        assert_near(p->value, 0.02, 1e-5);
        assert_near(p->ref_err, 1e-3, 0.0);
        assert_int_equal(p->verdict, VAL_VERDICT_PASS);
        assert_near(th->value, fabs(0.255 * 1.02 - 0.25406063485842) / 0.25406063485842, 1e-5);
        assert_int_equal(th->verdict, VAL_VERDICT_INFO);
        assert_near(m->value, 0.255 * 1.02, 1e-5);
        /* the run decays by 1 - exp(-0.2 T) per period, the gold not at all (2e-4: test_sine) */
        assert_near(d->value, 1.0 - exp(-0.2 * 0.255 * 1.02), 2e-4);
        assert_int_equal(d->verdict, VAL_VERDICT_FAIL);
    }
    val_series_free(run);
    val_series_free(gold);
    sph_case_free(c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_sine),   cmocka_unit_test(test_damped),
                                       cmocka_unit_test(test_ripple), cmocka_unit_test(test_no_oscillation),
                                       cmocka_unit_test(test_theory), cmocka_unit_test(test_rows)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
