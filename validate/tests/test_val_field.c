/* Field files and the field norms (val_field, the field rows of val_compare) on inputs with known errors. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sph_case.h"
#include "val_compare.h"
#include "val_field.h"
#include "val_series.h"

#define TEST_FILES_DIR VAL_TEST_TMPDIR
#include "test_files.h"

/* Values pass through "%.17g" text exactly; each norm is a sum of a few dozen terms: 1e-12 relative. */
#define TOL_ROUND 1e-12

/* The gold: constant in space, u = (1 + t, 1/2), v = (t, -1), sigma = (2 + t, 1, 1/2, 1/4) (xx yy xy zz),
   on the 5 x 3 grid of [0, 2] x [0, 1] at t = 0, 0.5, 1. */
#define GW 2.0
#define GH 1.0
#define OFF_UX 0.3 /* the run's ux - gold's */
#define OFF_SXY 0.1 /* the run's sxy - gold's: |e_sigma| = sqrt(2) 0.1 (sxy counted twice) */

static void gold_fn(double t, double X, double Y, double v[8])
{
    (void)X;
    (void)Y;
    v[0] = 1.0 + t, v[1] = 0.5, v[2] = t, v[3] = -1.0, v[4] = 2.0 + t, v[5] = 1.0, v[6] = 0.5, v[7] = 0.25;
}

/* the run: the gold plus OFF_UX in ux, sqrt(X) in vx (|e_v|^2 = X, linear: the trapezoid rule is exact),
   OFF_SXY in sxy */
static void run_fn(double t, double X, double Y, double v[8])
{
    gold_fn(t, X, Y, v);
    v[0] += OFF_UX;
    v[2] += sqrt(X);
    v[6] += OFF_SXY;
}

typedef struct {
    const char *meta;
    int nx, ny, nt;
    const double *times;
    int shuffle;            /* rows in a scrambled order */
    double drop_t, drop_X, drop_Y; /* this row left out (drop_t < 0: none) */
    const char *header;     /* NULL: the exact header */
} field_spec;

static const double gold_times[3] = {0.0, 0.5, 1.0};
static const double run_times[5] = {0.0, 0.25, 0.5, 0.75, 1.0};

static void write_fields(const char *name, const field_spec *s, void (*fn)(double, double, double, double[8]))
{
    const int n = s->nx * s->ny * s->nt;
    char (*line)[512] = calloc((size_t)n, sizeof *line);
    int *perm = malloc((size_t)n * sizeof *perm), i, j, k, m = 0;
    FILE *f = fopen(path_of(name), "w");
    assert_non_null(f);
    assert_non_null(line);
    assert_non_null(perm);
    for (k = 0; k < s->nt; k++)
        for (j = 0; j < s->ny; j++)
            for (i = 0; i < s->nx; i++) {
                const double t = s->times[k], X = i * GW / (s->nx - 1), Y = j * GH / (s->ny - 1);
                double v[8];
                if (t == s->drop_t && X == s->drop_X && Y == s->drop_Y)
                    continue;
                fn(t, X, Y, v);
                snprintf(line[m], sizeof line[m], "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n",
                         t, X, Y, v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7]);
                perm[m] = m;
                m++;
            }
    /* a fixed permutation: i -> (7 i + 3) mod m when gcd(7, m) = 1, else reversed */
    for (i = 0; i < m; i++)
        perm[i] = !s->shuffle ? i : m % 7 ? (7 * i + 3) % m : m - 1 - i;
    fputs("# code: test\n", f);
    if (s->meta)
        fputs(s->meta, f);
    fprintf(f, "%s\n", s->header ? s->header : "t,X,Y,ux,uy,vx,vy,sxx,syy,sxy,szz");
    for (i = 0; i < m; i++)
        fputs(line[perm[i]], f);
    fclose(f);
    free(line);
    free(perm);
}

static const field_spec gold_spec = {"# fields_grid: 5 x 3\n", 5, 3, 3, gold_times, 0, -1.0, 0, 0, NULL};
/* the run: a finer grid (every gold point and others), more times, shuffled */
static const field_spec run_spec = {NULL, 9, 5, 5, run_times, 1, -1.0, 0, 0, NULL};

static val_field_file *read_fields(const char *name)
{
    val_field_file *f = NULL;
    sph_error_clear();
    if (val_field_read(path_of(name), &f) != SPH_OK)
        fail_msg("%s", sph_error_message());
    return f;
}

/* run against gold on the gold's grid; returns the error code, norms into nm (3 times) */
static int compare_files(const char *run_name, const char *gold_name, val_field_norms nm[3])
{
    val_field_file *run = read_fields(run_name), *gold = read_fields(gold_name);
    val_field_grid g;
    int rc;
    assert_int_equal(val_field_grid_of(gold, &g), SPH_OK);
    assert_int_equal(g.nx, 5);
    assert_int_equal(g.ny, 3);
    assert_near(g.W, GW, 0.0);
    assert_near(g.H, GH, 0.0);
    assert_int_equal((int)gold->ntimes, 3);
    sph_error_clear();
    rc = val_field_compare(run, gold, &g, nm);
    val_field_free(run);
    val_field_free(gold);
    return rc;
}

/* max_t |gold| of each quantity: at t = 1 (the gold grows with t); area W H = 2 */
static double n2_u(double t) { return (1.0 + t) * (1.0 + t) + 0.25; }
static double n2_v(double t) { return t * t + 1.0; }
static double n2_s(double t) { return (2.0 + t) * (2.0 + t) + 1.0 + 0.0625 + 2.0 * 0.25; }

static void test_field_norms_known(void **state)
{
    val_field_norms nm[3];
    val_field_errors e;
    const double area = GW * GH;
    int k;
    (void)state;
    write_fields("gold.fields.csv", &gold_spec, gold_fn);
    write_fields("run.fields.csv", &run_spec, run_fn);
    if (compare_files("run.fields.csv", "gold.fields.csv", nm) != SPH_OK)
        fail_msg("%s", sph_error_message());
    for (k = 0; k < 3; k++) {
        const double t = gold_times[k];
        assert_near(nm[k].t, t, 0.0);
        /* a constant offset c: e_L2 = |c| sqrt(area), e_max = |c| */
        assert_near(nm[k].e_l2[VAL_FQ_U], OFF_UX * sqrt(area), TOL_ROUND);
        assert_near(nm[k].e_max[VAL_FQ_U], OFF_UX, TOL_ROUND);
        /* |e_v|^2 = X: the trapezoid rule integrates it exactly, int_0^W int_0^H X = W^2 H / 2 */
        assert_near(nm[k].e_l2[VAL_FQ_V], sqrt(GW * GW * GH / 2.0), TOL_ROUND);
        assert_near(nm[k].e_max[VAL_FQ_V], sqrt(GW), TOL_ROUND);
        /* sxy counts twice: |e_sigma|^2 = 2 c^2 */
        assert_near(nm[k].e_l2[VAL_FQ_SIGMA], sqrt(2.0 * area) * OFF_SXY, TOL_ROUND);
        assert_near(nm[k].e_max[VAL_FQ_SIGMA], sqrt(2.0) * OFF_SXY, TOL_ROUND);
        assert_near(nm[k].n_l2[VAL_FQ_U], sqrt(area * n2_u(t)), TOL_ROUND);
        assert_near(nm[k].n_l2[VAL_FQ_V], sqrt(area * n2_v(t)), TOL_ROUND);
        assert_near(nm[k].n_l2[VAL_FQ_SIGMA], sqrt(area * n2_s(t)), TOL_ROUND);
        assert_near(nm[k].n_max[VAL_FQ_SIGMA], sqrt(n2_s(t)), TOL_ROUND);
    }
    val_field_summary(nm, 3, INFINITY, 1e-9, &e);
    assert_int_equal((int)e.ntimes, 3);
    assert_near(e.l2[VAL_FQ_U], OFF_UX * sqrt(area) / sqrt(area * n2_u(1.0)), TOL_ROUND);
    assert_near(e.max[VAL_FQ_U], OFF_UX / sqrt(n2_u(1.0)), TOL_ROUND);
    assert_near(e.l2[VAL_FQ_V], sqrt(GW * GW * GH / 2.0) / sqrt(area * n2_v(1.0)), TOL_ROUND);
    assert_near(e.max[VAL_FQ_V], sqrt(GW) / sqrt(n2_v(1.0)), TOL_ROUND);
    assert_near(e.l2[VAL_FQ_SIGMA], sqrt(2.0 * area) * OFF_SXY / sqrt(area * n2_s(1.0)), TOL_ROUND);
    assert_near(e.max[VAL_FQ_SIGMA], sqrt(2.0) * OFF_SXY / sqrt(n2_s(1.0)), TOL_ROUND);
    /* over t <= 0.5: the gold's largest norm at t = 0.5 */
    val_field_summary(nm, 3, 0.5, 1e-9, &e);
    assert_int_equal((int)e.ntimes, 2);
    assert_near(e.l2[VAL_FQ_U], OFF_UX / sqrt(n2_u(0.5)), TOL_ROUND);
}

/* the run: the gold plus a stress error of 5 at the corner (0, 0) only */
static void corner_fn(double t, double X, double Y, double v[8])
{
    gold_fn(t, X, Y, v);
    if (X == 0.0 && Y == 0.0)
        v[4] += 5.0;
}

/* [fields] corner_radius: with the bottom clamped the clamped-free corners are (0, 0) and (W, 0); the
   points within the radius leave the norms (an error there only: 0 with the radius, not without), r = 0
   leaves every point in, and the count of points that remain */
static void test_field_corner_exclusion(void **state)
{
    const int clamped[4] = {1, 0, 0, 0}; /* bottom, right, top, left */
    val_field_file *run, *gold;
    val_field_norms nm[3];
    val_field_grid g;
    int i, j, n = 0;
    (void)state;
    write_fields("gold.fields.csv", &gold_spec, gold_fn);
    write_fields("corner.fields.csv", &gold_spec, corner_fn);
    run = read_fields("corner.fields.csv");
    gold = read_fields("gold.fields.csv");
    assert_int_equal(val_field_grid_of(gold, &g), SPH_OK);
    assert_int_equal(g.ncorners, 0);
    assert_int_equal(val_field_compare(run, gold, &g, nm), SPH_OK);
    /* the corner's trapezoid weight dX dY / 4 = 1/16: e_L2 = 5 / 4, e_max = 5 */
    assert_near(nm[2].e_l2[VAL_FQ_SIGMA], 5.0 / 4.0, TOL_ROUND);
    assert_near(nm[2].e_max[VAL_FQ_SIGMA], 5.0, TOL_ROUND);
    val_field_grid_corners(&g, clamped, 0.0);
    assert_int_equal(g.ncorners, 0);
    val_field_grid_corners(&g, clamped, 0.3); /* below the spacing 0.5: the corner points only */
    assert_int_equal(g.ncorners, 2);
    assert_near(g.corner[1][0], GW, 0.0);
    assert_near(g.corner[1][1], 0.0, 0.0);
    for (j = 0; j < g.ny; j++)
        for (i = 0; i < g.nx; i++)
            n += val_field_point_counts(&g, i, j);
    assert_int_equal(n, 5 * 3 - 2);
    assert_int_equal(val_field_compare(run, gold, &g, nm), SPH_OK);
    assert_near(nm[2].e_l2[VAL_FQ_SIGMA], 0.0, 0.0);
    assert_near(nm[2].e_max[VAL_FQ_SIGMA], 0.0, 0.0);
    assert_true(nm[2].n_l2[VAL_FQ_SIGMA] > 0.0);
    val_field_grid_corners(&g, clamped, 0.5); /* the spacing: the corners and their 2 + 2 neighbours */
    n = 0;
    for (j = 0; j < g.ny; j++)
        for (i = 0; i < g.nx; i++)
            n += val_field_point_counts(&g, i, j);
    assert_int_equal(n, 5 * 3 - 6);
    val_field_free(run);
    val_field_free(gold);
}

/* the error of reading name (or of comparing it with the gold), which must contain want */
static void expect_error(int rc, int code, const char *want)
{
    assert_int_equal(rc, code);
    if (!strstr(sph_error_message(), want))
        fail_msg("message '%s' does not say '%s'", sph_error_message(), want);
}

static void test_field_missing_point(void **state)
{
    field_spec s = run_spec;
    val_field_norms nm[3];
    (void)state;
    s.drop_t = 0.5, s.drop_X = 1.0, s.drop_Y = 0.5;
    write_fields("gold.fields.csv", &gold_spec, gold_fn);
    write_fields("run-nopoint.fields.csv", &s, run_fn);
    expect_error(compare_files("run-nopoint.fields.csv", "gold.fields.csv", nm), SPH_EFORMAT,
                 "run-nopoint.fields.csv: no point (1, 0.5) at t = 0.5 (the gold");
    /* a point of the run that the gold lacks is ignored: the gold without a point is refused instead */
    s = gold_spec;
    s.drop_t = 1.0, s.drop_X = 0.0, s.drop_Y = 1.0;
    write_fields("gold-nopoint.fields.csv", &s, gold_fn);
    write_fields("run.fields.csv", &run_spec, run_fn);
    expect_error(compare_files("run.fields.csv", "gold-nopoint.fields.csv", nm), SPH_EFORMAT,
                 "gold-nopoint.fields.csv: no point (0, 1) at t = 1");
}

static void test_field_missing_time(void **state)
{
    static const double early[4] = {0.0, 0.25, 0.5, 0.75};
    field_spec s = run_spec;
    val_field_norms nm[3];
    (void)state;
    s.nt = 4, s.times = early;
    write_fields("gold.fields.csv", &gold_spec, gold_fn);
    write_fields("run-notime.fields.csv", &s, run_fn);
    expect_error(compare_files("run-notime.fields.csv", "gold.fields.csv", nm), SPH_EFORMAT,
                 "run-notime.fields.csv: no fields at t = 1 (the gold");
}

static void test_field_off_grid_and_twice(void **state)
{
    field_spec s = run_spec;
    val_field_norms nm[3];
    (void)state;
    /* a gold point off its own grid (the run's finer grid under the gold's fields_grid) */
    s.meta = "# fields_grid: 5 x 3\n", s.nt = 3, s.times = gold_times, s.shuffle = 0;
    write_fields("gold-fine.fields.csv", &s, gold_fn);
    write_fields("run.fields.csv", &run_spec, run_fn);
    expect_error(compare_files("run.fields.csv", "gold-fine.fields.csv", nm), SPH_EFORMAT,
                 "is not on the 5 x 3 grid");
    /* a point twice at one time: line 4 holds (0, 0) at t = 0, line 49 a copy */
    write_fields("gold.fields.csv", &gold_spec, gold_fn);
    {
        FILE *f = fopen(path_of("gold.fields.csv"), "a");
        assert_non_null(f);
        fputs("0,0,0,1,0.5,0,-1,2,1,0.5,0.25\n", f);
        fclose(f);
    }
    expect_error(compare_files("run.fields.csv", "gold.fields.csv", nm), SPH_EFORMAT,
                 "gold.fields.csv:49: point (0, 0) at t = 0 a second time (line 4)");
}

static void test_field_bad_input(void **state)
{
    static const char *const bad[] = {"1.5x", "nan", "inf", "", "0x"};
    field_spec s = gold_spec;
    val_field_file *f = NULL;
    char text[512];
    size_t k;
    (void)state;
    for (k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        snprintf(text, sizeof text, "# fields_grid: 2 x 2\nt,X,Y,ux,uy,vx,vy,sxx,syy,sxy,szz\n"
                                    "0,0,0,0,0,0,0,0,0,0,0\n0,1,0,0,%s,0,0,0,0,0,0\n", bad[k]);
        write_file("bad.fields.csv", text);
        sph_error_clear();
        expect_error(val_field_read(path_of("bad.fields.csv"), &f), SPH_EFORMAT, "bad.fields.csv:4: column 'uy'");
        assert_null(f);
    }
    /* the header exactly: two columns swapped, one missing */
    s.header = "t,X,Y,ux,uy,vx,vy,sxx,syy,szz,sxy";
    write_fields("swapped.fields.csv", &s, gold_fn);
    expect_error(val_field_read(path_of("swapped.fields.csv"), &f), SPH_ECOLUMN, "swapped.fields.csv:3: the header");
    write_file("short.fields.csv", "t,X,Y,ux,uy,vx,vy,sxx,syy,sxy\n0,0,0,0,0,0,0,0,0,0\n");
    expect_error(val_field_read(path_of("short.fields.csv"), &f), SPH_ECOLUMN, "short.fields.csv:1: the header");
    /* the grid of the gold: NX x NY, each >= 2 */
    s = gold_spec;
    s.meta = "# fields_grid: 5 x 1\n";
    write_fields("grid.fields.csv", &s, gold_fn);
    f = read_fields("grid.fields.csv");
    {
        val_field_grid g;
        expect_error(val_field_grid_of(f, &g), SPH_EFORMAT, "'# fields_grid: 5 x 1': expected NX x NY");
    }
    val_field_free(f);
}

/* the matched FEM run: the gold plus 0.05 in uy */
static void fem_fn(double t, double X, double Y, double v[8])
{
    gold_fn(t, X, Y, v);
    v[1] += 0.05;
}

/* The probe series of run and gold: equal, constant energies (their rows are not what this is about) */
static const char *write_probe_series(const char *name, const char *meta)
{
    FILE *f = fopen(path_of(name), "w");
    int k;
    assert_non_null(f);
    fputs(meta, f);
    fputs("t,ux,uy,sxx,syy,sxy,szz,K,U,D,Whg,E,hg\n", f);
    for (k = 0; k < 3; k++)
        fprintf(f, "%.17g,1,0.5,2,1,0.5,0.25,0.5,0.5,0,0,1,0\n", gold_times[k]);
    fclose(f);
    return path_of(name);
}

static const val_row *row_of(const val_row *rows, size_t n, const char *metric)
{
    size_t i;
    for (i = 0; i < n; i++)
        if (!strcmp(rows[i].metric, metric))
            return &rows[i];
    fail_msg("no row %s", metric);
    return NULL;
}

/* val_compare_rows with the field files of the run and the gold, the case's window (NULL: none) */
static void field_rows(const char *window, val_row *rows, size_t *n)
{
    char text[1024];
    sph_case *c;
    val_series *run, *gold;
    val_field_file *rf, *gf, *mf;
    val_field_norms nm[3];
    val_compare_input in = {0};
    field_spec gs = gold_spec;
    snprintf(text, sizeof text,
             "[case]\nname = synth\n[time]\nend = 1\noutput = 0.5\n[fields]\nnx = 5\nny = 3\n"
             "[thresholds]\neu_field = 0.5\nesigma_field_max = 1e-3\n%s%s\n"
             "[geometry]\nW = 2\nH = 1\nclamped = bottom\n[material]\nmodel = neo-hooke\nrho0 = 1\nmu = 1\nk = 1\n"
             "[initial]\nvx = 0\nvy = 0\n[probes]\ndisplacement = 1, 1\nstress = 0.5, 0.5\n[sph]\nparticles = 231\n",
             window ? "window = " : "", window ? window : "");
    write_file("fields.ini", text);
    assert_int_equal(sph_case_read(path_of("fields.ini"), &c), SPH_OK);
    assert_int_equal(c->fields_nx, 5);
    assert_int_equal(val_series_read(write_probe_series("run.csv", "# particles: 231\n"), &run), SPH_OK);
    assert_int_equal(val_series_read(write_probe_series("gold.csv", "# est_err_u: 1e-3\n# est_err_sigma: 1e-3\n"
                                                                    "# est_window_tmax: 1\n# est_err_u_window: 1e-3\n"
                                                                    "# est_err_sigma_window: 1e-3\n"),
                                     &gold),
                     SPH_OK);
    gs.meta = "# fields_grid: 5 x 3\n# est_err_field_u: 1e-3\n# est_err_field_sigma_max: 2e-3\n"
              "# est_err_field_u_window: 5e-4\n";
    write_fields("gold.fields.csv", &gs, gold_fn);
    write_fields("run.fields.csv", &run_spec, run_fn);
    write_fields("fem.fields.csv", &gold_spec, fem_fn);
    rf = read_fields("run.fields.csv");
    gf = read_fields("gold.fields.csv");
    mf = read_fields("fem.fields.csv");
    in.matched_fields = mf;
    in.matched_label = "fem m=10";
    in.c = c;
    in.kernel = "corrected";
    in.particles = 231; /* 21 x 11 */
    in.run = run;
    in.gold = gold;
    in.run_fields = rf;
    in.gold_fields = gf;
    in.field_norms = nm;
    sph_error_clear();
    if (val_compare_rows(&in, rows, n) != SPH_OK)
        fail_msg("%s", sph_error_message());
    assert_near(nm[2].e_l2[VAL_FQ_U], OFF_UX * sqrt(GW * GH), TOL_ROUND);
    val_field_free(rf);
    val_field_free(gf);
    val_field_free(mf);
    val_series_free(run);
    val_series_free(gold);
    sph_case_free(c);
}

static void test_field_rows(void **state)
{
    val_row rows[VAL_COMPARE_MAX_ROWS];
    size_t n;
    const val_row *r;
    (void)state;
    field_rows(NULL, rows, &n);
    r = row_of(rows, n, "eu_field");
    assert_near(r->value, OFF_UX / sqrt(n2_u(1.0)), TOL_ROUND);
    assert_string_equal(r->reference, "gold fields (15 points)");
    assert_near(r->threshold, 0.5, 0.0);
    assert_near(r->ref_err, 1e-3, 0.0);
    assert_int_equal(r->verdict, VAL_VERDICT_PASS); /* 0.146 + 1e-3 <= 0.5 */
    /* the matched columns: the run against the FEM run (u differs by (0.3, -0.05), |u_fem|^2 = (1 + t)^2 +
       0.55^2), the FEM run against the gold (0.05 in uy) */
    assert_near(r->matched.value, sqrt(0.09 + 0.0025) / sqrt(4.0 + 0.55 * 0.55), TOL_ROUND);
    assert_near(r->matched.ref_err, 0.05 / sqrt(n2_u(1.0)), TOL_ROUND);
    assert_string_equal(r->matched.ref, "fem m=10");
    r = row_of(rows, n, "esigma_field_max");
    assert_near(r->value, sqrt(2.0) * OFF_SXY / sqrt(n2_s(1.0)), TOL_ROUND);
    assert_near(r->ref_err, 2e-3, 0.0);
    assert_int_equal(r->verdict, VAL_VERDICT_FAIL); /* 0.0435 - 2e-3 > 1e-3 */
    r = row_of(rows, n, "ev_field_max");
    assert_near(r->value, sqrt(GW) / sqrt(n2_v(1.0)), TOL_ROUND);
    assert_true(isnan(r->ref_err)); /* no est_err_field_v_max in the gold */
    assert_int_equal(r->verdict, VAL_VERDICT_INFO);
    row_of(rows, n, "ev_field");
    row_of(rows, n, "esigma_field");
    row_of(rows, n, "eu_field_max");
    /* with a window: the plain rows over t <= 0.5, the _full rows over the run, info */
    field_rows("0.5", rows, &n);
    r = row_of(rows, n, "eu_field");
    assert_near(r->value, OFF_UX / sqrt(n2_u(0.5)), TOL_ROUND);
    assert_near(r->ref_err, 5e-4, 0.0);
    assert_int_equal(r->verdict, VAL_VERDICT_PASS);
    r = row_of(rows, n, "eu_field_full");
    assert_near(r->value, OFF_UX / sqrt(n2_u(1.0)), TOL_ROUND);
    assert_near(r->ref_err, 1e-3, 0.0);
    assert_int_equal(r->verdict, VAL_VERDICT_INFO);
    r = row_of(rows, n, "esigma_field_max_full");
    assert_near(r->value, sqrt(2.0) * OFF_SXY / sqrt(n2_s(1.0)), TOL_ROUND);
}

/* A run field file of another case is refused, naming it. */
static void test_field_rows_other_case(void **state)
{
    sph_case *c;
    val_field_file *rf, *gf;
    val_field_norms nm[3];
    val_row rows[VAL_COMPARE_MAX_ROWS];
    val_compare_input in = {0};
    field_spec rs = run_spec;
    size_t n = 0;
    (void)state;
    write_file("other.ini", "[case]\nname = synth\n[time]\nend = 1\noutput = 0.5\n[fields]\nnx = 5\nny = 3\n"
                            VAL_TEST_CASE_WH);
    assert_int_equal(sph_case_read(path_of("other.ini"), &c), SPH_OK);
    rs.meta = "# case: swing\n";
    write_fields("other.fields.csv", &rs, run_fn);
    write_fields("gold.fields.csv", &gold_spec, gold_fn);
    rf = read_fields("other.fields.csv");
    gf = read_fields("gold.fields.csv");
    in.c = c;
    in.kernel = "corrected";
    in.run_fields = rf;
    in.gold_fields = gf;
    in.field_norms = nm;
    sph_error_clear();
    assert_int_equal(val_compare_field_rows(&in, rows, &n), SPH_EFORMAT);
    assert_non_null(strstr(sph_error_message(), "other.fields.csv: metadata says case swing"));
    val_field_free(rf);
    val_field_free(gf);
    sph_case_free(c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_field_norms_known),  cmocka_unit_test(test_field_missing_point),
        cmocka_unit_test(test_field_missing_time), cmocka_unit_test(test_field_off_grid_and_twice),
        cmocka_unit_test(test_field_bad_input),    cmocka_unit_test(test_field_rows),
        cmocka_unit_test(test_field_rows_other_case), cmocka_unit_test(test_field_corner_exclusion),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
