#include <ctype.h>
#include <errno.h>
#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sph_file.h"
#include "val_cli.h"
#include "val_compare.h"
#include "val_metrics.h"
#include "val_period.h"
#include "sph_version.h"

typedef struct {
    const char *case_path, *run, *gold, *matched, *matched_label, *paper, *paper_label, *kernel, *out, *verdicts;
    const char *series, *against, *tmax; /* the two-series mode */
    const char *fields;                  /* the two-field-files mode (with against, tmax) */
    const char *map;                     /* the two-field-files mode: the map of the differences at this time */
    const char *period;                  /* the two-series mode: the periods of this column instead */
    const char *name;                    /* the grade mode: the graded code's name */
    int grade, strict;
    long particles;
    char gold_buf[4096], name_buf[32];
} val_compare_args;

static void val_compare_usage(FILE *f)
{
    fputs("usage: sph_compare --case CASE.ini --run RUN.csv --gold GOLD.csv --particles N --kernel K\n"
          "                   [--matched FEM.csv [--matched-label L]] [--paper FEM.csv [--paper-label L]]\n"
          "                   [--verdicts judged|info] [-o ROWS.csv]\n"
          "Compares one run with the gold reference (and the matched-mesh and paper FEM runs),\n"
          "prints the pass/fail rows and writes them as CSV. Exit 0: no FAIL row; 1: a row FAILs;\n"
          "2: an input error (message names the file and line). --verdicts info: every row is info\n"
          "(a refinement study measures, the default suite judges).\n"
          "usage: sph_compare --series A.csv --against B.csv [--tmax T]\n"
          "Two series on the same output times (FEM with FEM, any two runs), over t <= T: prints\n"
          "e_u e_sigma drift (SPEC section 7: A against B, the energy drift of A) as %.6e. Exit 2: an error.\n"
          "With --period COL (ux or uy): the oscillation of column COL instead (SPEC section 7, Period):\n"
          "T_A T_B |T_A - T_B|/T_B d_A d_B |d_A - d_B| (T the mean period, d the amplitude decay per period).\n"
          "usage: sph_compare --fields A.fields.csv --against B.fields.csv [--tmax T] [--case CASE.ini]\n"
          "Two field files (SPEC section 7, Field errors), A against B on B's grid ('# fields_grid:') at B's\n"
          "times t <= T: prints eu ev es eu_max ev_max es_max as %.6e. Exit 2: an error. With --case, the\n"
          "points within [fields] corner_radius of its clamped-free corners are left out, as in its rows.\n"
          "With --map T -o MAP.dat: also |u_A - u_B| and |sigma_A - sigma_B| at each grid point at B's time T,\n"
          "relative to max_t of B's largest |u| and |sigma| (the scale of the *_max rows): X Y eu es counted,\n"
          "a blank line after each grid row (gnuplot's grid format; counted 0: left out of the norms).\n"
          "A comparison whose case has [fields] nx > 0 and whose GOLD.csv has a GOLD.fields.csv reads\n"
          "RUN.fields.csv too (--grade: only when it exists): the rows eu_field ... esigma_field_max, and\n"
          "with -o ROWS.csv the norms at each time in ROWS.fields.csv.\n"
          "usage: sph_compare --grade --case CASE.ini --run RUN.csv [--name NAME] [--particles N]\n"
          "                   [--gold GOLD.csv] [--strict] [-o ROWS.csv]   (validate/sph-grade)\n"
          "Grades a series from any code (docs/csv-format.md) against the case's gold reference\n"
          "(default: reference/gold/<case>.csv beside the case's directory; an exact case: --gold with\n"
          "`sphsolid exact` output). Thresholds at N particles (--particles, else '# particles:'), else the\n"
          "generic ones. Exit 0: graded (the verdicts in the table; --strict: 1 when a row FAILs);\n"
          "2: an input error; 3: a file cannot be read or written.\n", f);
}

#define VAL_COMPARE_MAX_ARGS 64

static int val_compare_parse(int argc, char **argv, val_compare_args *o)
{
    char *av[VAL_COMPARE_MAX_ARGS];
    int i, ac = 0;
    memset(o, 0, sizeof *o);
    o->matched_label = "fem matched";
    o->paper_label = "fem paper";
    /* the flags without a value: --grade, --strict */
    for (i = 0; i < argc; i++) {
        if (i > 0 && (!strcmp(argv[i], "--grade") || !strcmp(argv[i], "--strict"))) {
            *(argv[i][2] == 'g' ? &o->grade : &o->strict) = 1;
            continue;
        }
        if (ac == VAL_COMPARE_MAX_ARGS) {
            fprintf(stderr, "sph_compare: more than %d arguments\n", VAL_COMPARE_MAX_ARGS);
            return 0;
        }
        av[ac++] = argv[i];
    }
    argc = ac;
    argv = av;
    {
        const val_cli_opt opts[] = {{"--case", &o->case_path},       {"--run", &o->run},
                                    {"--gold", &o->gold},            {"--matched", &o->matched},
                                    {"--matched-label", &o->matched_label}, {"--paper", &o->paper},
                                    {"--paper-label", &o->paper_label}, {"--kernel", &o->kernel},
                                    {"--verdicts", &o->verdicts}, {"-o", &o->out},
                                    {"--series", &o->series}, {"--against", &o->against}, {"--tmax", &o->tmax},
                                    {"--period", &o->period}, {"--fields", &o->fields},
                                    {"--name", &o->name}, {"--map", &o->map}};
        if (!val_cli_options(argc, argv, "sph_compare", opts, (int)(sizeof opts / sizeof opts[0]), &o->particles,
                             val_compare_usage))
            return 0;
    }
    if (o->grade) {
        if (o->series || o->fields || o->against || o->tmax || o->period || o->matched || o->paper || o->kernel ||
            o->verdicts || o->map) {
            fputs("sph_compare: --grade takes --case, --run, --name, --particles, --gold and -o only\n", stderr);
            return 0;
        }
        if (o->case_path && o->run)
            return 1;
        fputs("sph_compare: --grade needs --case and --run\n", stderr);
        return 0;
    }
    if (o->strict || o->name) {
        fputs("sph_compare: --strict and --name go with --grade\n", stderr);
        return 0;
    }
    if (o->series || o->fields || o->against || o->tmax || o->period || o->map) {
        if (!o->series != !o->fields && o->against && !(o->fields && o->period) && !o->map == !(o->fields && o->out))
            return 1;
        fputs("sph_compare: --series (or --fields) and --against go together (--tmax with them, --period with "
              "--series, --map and -o with --fields)\n", stderr);
        return 0;
    }
    if (!o->case_path || !o->run || !o->gold || !o->kernel || o->particles <= 0) {
        fputs("sph_compare: --case, --run, --gold, --particles and --kernel are required\n", stderr);
        return 0;
    }
    if (o->verdicts && strcmp(o->verdicts, "judged") && strcmp(o->verdicts, "info")) {
        fprintf(stderr, "sph_compare: --verdicts %s: expected judged or info\n", o->verdicts);
        return 0;
    }
    return 1;
}

static void val_compare_num(FILE *f, double x, int width)
{
    if (isnan(x))
        fprintf(f, " %*s", width, "-");
    else
        fprintf(f, " %*.3e", width, x);
}

static void val_compare_print(FILE *f, const val_row *rows, size_t n)
{
    size_t i;
    fprintf(f, "%-8s %6s %-10s %-8s %10s %10s %-6s %10s %-13s %10s %10s\n", "case", "N", "kernel", "metric",
            "value", "threshold", "ref", "ref.err", "verdict", "vs matched", "vs paper");
    for (i = 0; i < n; i++) {
        const val_row *r = &rows[i];
        fprintf(f, "%-8s %6ld %-10s %-8s", r->case_name, r->particles, r->kernel, r->metric);
        val_compare_num(f, r->value, 10);
        val_compare_num(f, r->threshold, 10);
        fprintf(f, " %-6s", r->reference);
        val_compare_num(f, r->ref_err, 10);
        fprintf(f, " %-13s", val_verdict_name(r->verdict));
        val_compare_num(f, r->matched.value, 10);
        val_compare_num(f, r->paper.value, 10);
        fputc('\n', f);
    }
}

static int val_compare_write(const char *path, const val_compare_args *o, const val_row *rows, size_t n)
{
    FILE *f = sph_file_open(path);
    if (!f)
        return SPH_EIO;
    fprintf(f, "# comparator: sph_compare %s\n# case_file: %s\n# run: %s\n# gold: %s\n# matched: %s\n# paper: %s\n",
            SPH_CODE_VERSION, o->case_path, o->run, o->gold, o->matched ? o->matched : "",
            o->paper ? o->paper : "");
    if (o->grade)
        fprintf(f, "# graded: %s (its name in the kernel column; particles 0: no particle count)\n", o->name);
    return val_cli_commit(f, path, val_csv_write_records(f, &val_rows_record, rows, n));
}

/* The time S of option OPT, read in full: positive (+inf allowed), or with finite a finite time >= 0 */
static int val_compare_time(const char *opt, const char *s, int finite, double *t)
{
    char *end;
    errno = 0;
    *t = strtod(s, &end);
    if (end == s || *end || (finite ? errno == ERANGE || !isfinite(*t) || *t < 0.0 : !(*t > 0)))
        return sph_error(SPH_EUSAGE, "%s %s: expected %s", opt, s, finite ? "a finite time >= 0" : "a positive time");
    return SPH_OK;
}

/* --tmax T (INFINITY without it) */
static int val_compare_tmax(const val_compare_args *o, double *tmax)
{
    *tmax = INFINITY;
    return o->tmax ? val_compare_time("--tmax", o->tmax, 0, tmax) : SPH_OK;
}

/* The field files of a comparison: GOLD.fields.csv when the case has [fields] nx > 0 and the file exists,
   then RUN.fields.csv (missing: an error, or with optional no field rows), and room for the norms. */
typedef struct {
    val_field_file *run, *gold, *matched;
    val_field_norms *norms;
} val_compare_fieldset;

static int val_compare_exists(const char *path)
{
    FILE *f = fopen(path, "r");
    if (f)
        fclose(f);
    return f != NULL;
}

static int val_compare_fields_load(const sph_case *c, const char *run, const char *gold, const char *matched,
                                   int optional, val_compare_fieldset *fs)
{
    char gp[4096], rp[4096], mp[4096];
    int rc;
    memset(fs, 0, sizeof *fs);
    if (c->fields_nx <= 0)
        return SPH_OK;
    if (val_field_path(gold, gp, sizeof gp) || val_field_path(run, rp, sizeof rp))
        return sph_error(SPH_EUSAGE, "%s, %s: a path too long", gold, run);
    if (!val_compare_exists(gp) || (optional && !val_compare_exists(rp)))
        return SPH_OK;
    if (!val_compare_exists(rp))
        return sph_error(SPH_EIO, "%s: the run's field file is missing (the gold has %s and [fields] of %s "
                                  "asks for the field comparison)", rp, gp, c->path);
    rc = val_field_read(gp, &fs->gold);
    if (!rc)
        rc = val_field_read(rp, &fs->run);
    if (!rc && !(fs->norms = malloc(fs->gold->ntimes * sizeof *fs->norms)))
        rc = sph_error(SPH_ENOMEM, "out of memory");
    /* the matched FEM run's field file, where it has one: the matched columns */
    if (!rc && matched && !val_field_path(matched, mp, sizeof mp) && val_compare_exists(mp))
        rc = val_field_read(mp, &fs->matched);
    return rc;
}

static void val_compare_fields_free(val_compare_fieldset *fs)
{
    val_field_free(fs->run);
    val_field_free(fs->gold);
    val_field_free(fs->matched);
    free(fs->norms);
}

/* ROWS.fields.csv: the norms at each gold field time (SPEC section 7, Field errors) */
static int val_compare_fields_write(const char *out, const val_compare_args *o, const val_compare_fieldset *fs)
{
    static const char *const q[VAL_FQ_N] = {"u", "v", "s"};
    char path[4096];
    FILE *f;
    size_t k;
    int i;
    if (!fs->norms || !out)
        return SPH_OK;
    if (val_field_path(out, path, sizeof path))
        return sph_error(SPH_EUSAGE, "%s: path too long", out);
    f = sph_file_open(path);
    if (!f)
        return SPH_EIO;
    fprintf(f, "# comparator: sph_compare %s\n# case_file: %s\n# run_fields: %s\n# gold_fields: %s\n"
               "# columns: e*_l2, n*_l2 the L2 norms (trapezoidal weights) of the error and of the gold, e*_max, "
               "n*_max their maxima over the points\nt",
            SPH_CODE_VERSION, o->case_path, fs->run->csv->path, fs->gold->csv->path);
    for (i = 0; i < VAL_FQ_N; i++)
        fprintf(f, ",e%s_l2,n%s_l2,e%s_max,n%s_max", q[i], q[i], q[i], q[i]);
    fputc('\n', f);
    for (k = 0; k < fs->gold->ntimes; k++) {
        const val_field_norms *n = &fs->norms[k];
        fprintf(f, "%.10g", n->t);
        for (i = 0; i < VAL_FQ_N; i++) {
            val_csv_put_number(f, n->e_l2[i]);
            val_csv_put_number(f, n->n_l2[i]);
            val_csv_put_number(f, n->e_max[i]);
            val_csv_put_number(f, n->n_max[i]);
        }
        fputc('\n', f);
    }
    return val_cli_commit(f, path, ferror(f) ? SPH_EIO : SPH_OK);
}

/* MAP.dat of the two-field-files mode: |q_A - q_B| / max_t n_max(q) of u and sigma at B's time index k. */
static int val_compare_map_write(const val_compare_args *o, const val_field_file *a, const val_field_file *b,
                                 const val_field_grid *g, const val_field_norms *norms, size_t k)
{
    const size_t np = (size_t)g->nx * (size_t)g->ny;
    double *buf = malloc(VAL_FQ_N * np * sizeof *buf), *err[VAL_FQ_N], scale[VAL_FQ_N] = {0.0};
    FILE *f;
    size_t i, p;
    int q, rc;
    if (!buf)
        return sph_error(SPH_ENOMEM, "out of memory");
    for (q = 0; q < VAL_FQ_N; q++)
        err[q] = buf + (size_t)q * np;
    for (i = 0; i < b->ntimes; i++)
        for (q = 0; q < VAL_FQ_N; q++)
            scale[q] = fmax(scale[q], norms[i].n_max[q]);
    rc = val_field_errors_at(a, b, g, k, err);
    if (!rc && !(scale[VAL_FQ_U] > 0.0 && scale[VAL_FQ_SIGMA] > 0.0))
        rc = sph_error(SPH_EINVAL, "%s: u or sigma is zero at every time: no relative map", o->against);
    f = rc ? NULL : sph_file_open(o->out);
    if (!rc && !f)
        rc = SPH_EIO;
    if (!rc) {
        fprintf(f, "# comparator: sph_compare %s\n# case_file: %s\n# fields_a: %s\n# fields_b: %s\n# t: %.10g\n"
                   "# columns: X Y eu es counted; eu = |u_A - u_B| / %.9e, es = |sigma_A - sigma_B|_F / %.9e (max_t "
                   "of B's largest |u| and |sigma|_F); counted 0: within corner_radius of a clamped-free corner\n",
                SPH_CODE_VERSION, o->case_path ? o->case_path : "none", a->csv->path, b->csv->path, b->times[k],
                scale[VAL_FQ_U], scale[VAL_FQ_SIGMA]);
        for (p = 0; p < np; p++) {
            const int ix = (int)(p % (size_t)g->nx), jy = (int)(p / (size_t)g->nx);
            fprintf(f, "%.10g %.10g %.9e %.9e %d\n", ix * g->W / (g->nx - 1), jy * g->H / (g->ny - 1),
                    err[VAL_FQ_U][p] / scale[VAL_FQ_U], err[VAL_FQ_SIGMA][p] / scale[VAL_FQ_SIGMA],
                    val_field_point_counts(g, ix, jy));
            if (ix == g->nx - 1)
                fputc('\n', f);
        }
        rc = val_cli_commit(f, o->out, ferror(f) ? SPH_EIO : SPH_OK);
    }
    free(buf);
    return rc;
}

/* The two-field-files mode: A against B on B's grid at B's times t <= --tmax. */
static int val_compare_fields(const val_compare_args *o)
{
    val_field_file *a = NULL, *b = NULL;
    val_field_norms *norms = NULL;
    val_field_errors e;
    val_field_grid g;
    double tmax;
    int rc = val_compare_tmax(o, &tmax);
    if (!rc)
        rc = val_field_read(o->fields, &a);
    if (!rc)
        rc = val_field_read(o->against, &b);
    if (!rc)
        rc = val_field_grid_of(b, &g);
    if (!rc && o->case_path) {
        sph_case *c = NULL;
        rc = sph_case_read(o->case_path, &c);
        if (!rc && (fabs(c->W - g.W) > 1e-9 * fmax(c->W, c->H) || fabs(c->H - g.H) > 1e-9 * fmax(c->W, c->H)))
            rc = sph_error(SPH_EINVAL, "%s: the field grid spans %g x %g, the case %s is %g x %g", o->against, g.W,
                           g.H, o->case_path, c->W, c->H);
        if (!rc)
            val_field_grid_corners(&g, c->clamped, c->fields_corner_radius);
        sph_case_free(c);
    }
    if (!rc && !(norms = malloc(b->ntimes * sizeof *norms)))
        rc = sph_error(SPH_ENOMEM, "out of memory");
    if (!rc)
        rc = val_field_compare(a, b, &g, norms);
    if (!rc) {
        val_field_summary(norms, b->ntimes, tmax, 1e-9 * g.t_end, &e);
        if (e.ntimes == 0)
            rc = sph_error(SPH_EINVAL, "%s: no field time t <= %g", o->against, tmax);
    }
    if (!rc && o->map) {
        double tm;
        long k = -1;
        rc = val_compare_time("--map", o->map, 1, &tm);
        if (!rc && (k = val_field_time_index(b, tm, 1e-9 * g.t_end)) < 0)
            rc = sph_error(SPH_EINVAL, "--map %s: %s has no field time %g", o->map, o->against, tm);
        if (!rc)
            rc = val_compare_map_write(o, a, b, &g, norms, (size_t)k);
    }
    free(norms);
    val_field_free(a);
    val_field_free(b);
    if (val_cli_finish("sph_compare", NULL, rc))
        return 2;
    printf("%.6e %.6e %.6e %.6e %.6e %.6e\n", e.l2[VAL_FQ_U], e.l2[VAL_FQ_V], e.l2[VAL_FQ_SIGMA], e.max[VAL_FQ_U],
           e.max[VAL_FQ_V], e.max[VAL_FQ_SIGMA]);
    return 0;
}

/* The two-series mode: A against B over t <= --tmax. */
static int val_compare_series(const val_compare_args *o)
{
    val_series *a = NULL, *b = NULL;
    val_accuracy acc;
    val_energy en;
    val_period pa, pb;
    double tmax;
    int rc = val_compare_tmax(o, &tmax);
    if (!rc)
        rc = val_series_read(o->series, &a);
    if (!rc)
        rc = val_series_read(o->against, &b);
    if (!rc && o->period && strcmp(o->period, "ux") && strcmp(o->period, "uy"))
        rc = sph_error(SPH_EUSAGE, "--period %s: expected ux or uy", o->period);
    if (!rc && o->period) {
        rc = val_period_measure(a, o->period, tmax, &pa);
        if (!rc)
            rc = val_period_measure(b, o->period, tmax, &pb);
        if (!rc && (!pa.n_periods || !pb.n_periods || isnan(pa.amp_decay) || isnan(pb.amp_decay)))
            rc = sph_error(SPH_EMATH, "--period %s: %s shows %d full periods, %s %d (at least one each, and two "
                           "half cycles)", o->period, o->series, pa.n_periods, o->against, pb.n_periods);
    } else if (!rc)
        rc = val_metrics_diff(a, b, tmax, &acc, &en);
    val_series_free(a);
    val_series_free(b);
    if (val_cli_finish("sph_compare", NULL, rc))
        return 2;
    if (o->period)
        printf("%.9e %.9e %.6e %.6e %.6e %.6e\n", pa.mean, pb.mean, fabs(pa.mean - pb.mean) / pb.mean, pa.amp_decay,
               pb.amp_decay, fabs(pa.amp_decay - pb.amp_decay));
    else
        printf("%.6e %.6e %.6e\n", acc.e_u, acc.e_sigma, en.drift);
    return 0;
}

/* The grade mode (validate/sph-grade): a series from any code in the format of docs/csv-format.md. */
static const char *const val_compare_required[] = {"t", "ux", "uy", "sxx", "syy", "sxy", "szz"};

/* --particles N, else the run's '# particles: N', else 0 (unknown: the generic thresholds) */
static int val_compare_grade_particles(val_compare_args *o, const val_series *run)
{
    const char *p = val_series_meta(run, "particles");
    char *end;
    long n;
    if (!p)
        return SPH_OK;
    errno = 0;
    n = strtol(p, &end, 10);
    if (end == p || *end || errno || n <= 0)
        return sph_error(SPH_EFORMAT, "%s: metadata '# particles: %s' is not a positive integer",
                         val_series_path(run), p);
    if (o->particles > 0 && n != o->particles)
        return sph_error(SPH_EFORMAT, "%s: metadata says particles %ld, --particles %ld",
                         val_series_path(run), n, o->particles);
    o->particles = n;
    return SPH_OK;
}

/* --name, else the first word of the run's '# code:', else the run file's name without .csv; characters
   other than letters, digits and ._+- become '_' (the name is a CSV field of the rows). */
static int val_compare_grade_name(val_compare_args *o, const val_series *run)
{
    const char *src = o->name, *code = val_series_meta(run, "code"), *base = strrchr(o->run, '/');
    size_t i, len;
    if (src)
        len = strlen(src);
    else if (code && *code) {
        src = code;
        len = strcspn(code, " \t");
    } else {
        src = base ? base + 1 : o->run;
        len = strlen(src);
        if (len > 4 && !strcmp(src + len - 4, ".csv"))
            len -= 4;
    }
    if (len == 0 || len >= sizeof o->name_buf)
        return sph_error(SPH_EUSAGE, "--name '%.*s': 1 to %zu characters", (int)len, src, sizeof o->name_buf - 1);
    for (i = 0; i < len; i++) {
        char ch = src[i];
        o->name_buf[i] = isalnum((unsigned char)ch) || strchr("._+-", ch) ? ch : '_';
    }
    o->name_buf[len] = '\0';
    o->name = o->name_buf;
    return SPH_OK;
}

/* --gold, else reference/gold/<case>.csv beside the case file's directory (DIR/../reference/gold) */
static int val_compare_grade_gold(val_compare_args *o, const sph_case *c)
{
    const char *slash = strrchr(c->path, '/');
    FILE *g;
    if (!o->gold && c->exact_modes)
        return sph_error(SPH_EINVAL, "%s: an exact case has no gold file: give --gold EXACT.csv, written by "
                                     "`sphsolid exact %s -o EXACT.csv`", c->path, c->path);
    if (!o->gold) {
        int len = slash ? (int)(slash - c->path) : 1;
        if (snprintf(o->gold_buf, sizeof o->gold_buf, "%.*s/../reference/gold/%s.csv", len,
                     slash ? c->path : ".", c->name) >= (int)sizeof o->gold_buf)
            return sph_error(SPH_EUSAGE, "%s: the case's path is too long", c->path);
        o->gold = o->gold_buf;
    }
    g = fopen(o->gold, "r");
    if (!g)
        return sph_error(SPH_EIO, "%s: cannot open the gold reference of case %s: %s (give --gold GOLD.csv)",
                         o->gold, c->name, strerror(errno));
    fclose(g);
    return SPH_OK;
}

static void val_compare_grade_print(FILE *f, const val_compare_args *o, const sph_case *c, const val_series *run,
                                    const val_row *rows, size_t n)
{
    size_t i;
    if (o->particles > 0)
        fprintf(f, "case %s, code %s, %ld particles: thresholds of [thresholds] at %ld\n", c->name, o->name,
                o->particles, o->particles);
    else
        fprintf(f, "case %s, code %s, no particle count (--particles or '# particles:'): the generic thresholds\n",
                c->name, o->name);
    fprintf(f, "run %s against the gold %s\n", o->run, o->gold);
    fprintf(f, "%-13s %6s %10s %10s %-12s %10s %s\n", "metric", "N", "value", "threshold", "reference", "ref.err",
            "verdict");
    for (i = 0; i < n; i++) {
        const val_row *r = &rows[i];
        fprintf(f, "%-13s", r->metric);
        if (r->particles > 0)
            fprintf(f, " %6ld", r->particles);
        else
            fprintf(f, " %6s", "-");
        val_compare_num(f, r->value, 10);
        val_compare_num(f, r->threshold, 10);
        fprintf(f, " %-12s", r->reference);
        val_compare_num(f, r->ref_err, 10);
        fprintf(f, " %s\n", val_verdict_name(r->verdict));
    }
    if (val_csv_column(run->csv, "K") < 0 || val_csv_column(run->csv, "U") < 0)
        fputs("no drift or balance row: the run has no K and U columns\n", f);
    else if (val_csv_column(run->csv, "D") < 0 || val_csv_column(run->csv, "Whg") < 0)
        fputs("no balance row: the run has no D and Whg columns\n", f);
}

static int val_compare_grade(val_compare_args *o)
{
    sph_case *c = NULL;
    val_series *run = NULL, *gold = NULL;
    val_row rows[VAL_COMPARE_MAX_ROWS];
    val_compare_fieldset fs = {0};
    int idx[sizeof val_compare_required / sizeof val_compare_required[0]], rc;
    size_t n = 0, nfail;

    rc = sph_case_read(o->case_path, &c);
    if (!rc)
        rc = val_series_read(o->run, &run);
    if (!rc)
        rc = val_series_columns(run, val_compare_required, idx, sizeof idx / sizeof idx[0]);
    if (!rc)
        rc = val_compare_grade_particles(o, run);
    if (!rc)
        rc = val_compare_grade_name(o, run);
    if (!rc)
        rc = val_compare_grade_gold(o, c);
    if (!rc)
        rc = val_series_read(o->gold, &gold);
    if (!rc)
        rc = val_compare_fields_load(c, o->run, o->gold, NULL, 1, &fs);
    if (!rc) {
        val_compare_input in = {0};
        in.run_fields = fs.run;
        in.gold_fields = fs.gold;
        in.field_norms = fs.norms;
        in.matched_fields = fs.matched;
        in.c = c;
        in.kernel = o->name;
        in.particles = o->particles;
        in.run = run;
        in.gold = gold;
        in.grade = 1;
        rc = val_compare_rows(&in, rows, &n);
    }
    if (!rc && o->out)
        rc = val_compare_write(o->out, o, rows, n);
    if (!rc)
        rc = val_compare_fields_write(o->out, o, &fs);
    if (!rc)
        val_compare_grade_print(stdout, o, c, run, rows, n);
    val_compare_fields_free(&fs);
    val_series_free(run);
    val_series_free(gold);
    sph_case_free(c);
    if (val_cli_finish("sph_compare", o->out, rc))
        return rc == SPH_EIO ? 3 : 2;
    nfail = val_compare_count(rows, n, VAL_VERDICT_FAIL);
    printf("%zu rows: %zu PASS, %zu FAIL, %zu inconclusive, %zu info\n", n,
           val_compare_count(rows, n, VAL_VERDICT_PASS), nfail, val_compare_count(rows, n, VAL_VERDICT_INCONCLUSIVE),
           val_compare_count(rows, n, VAL_VERDICT_INFO));
    return o->strict && nfail ? 1 : 0;
}

int main(int argc, char **argv)
{
    val_compare_args o;
    sph_case *c = NULL;
    val_series *run = NULL, *gold = NULL, *matched = NULL, *paper = NULL;
    val_row rows[VAL_COMPARE_MAX_ROWS];
    val_compare_input in = {0};
    val_compare_fieldset fs = {0};
    size_t n = 0, nfail;
    int rc;

    gsl_set_error_handler_off();
    sph_error_clear();
    if (!val_compare_parse(argc, argv, &o)) {
        val_compare_usage(stderr);
        return 2;
    }
    if (o.series)
        return val_compare_series(&o);
    if (o.fields)
        return val_compare_fields(&o);
    if (o.grade)
        return val_compare_grade(&o);
    rc = sph_case_read(o.case_path, &c);
    if (!rc)
        rc = val_series_read(o.run, &run);
    if (!rc) {
        FILE *g = fopen(o.gold, "r");
        if (!g)
            rc = sph_error(SPH_EIO, "%s: the gold reference is missing: produce it (make reference) "
                                              "and commit it, see docs/harness.md", o.gold);
        else
            fclose(g);
    }
    if (!rc)
        rc = val_series_read(o.gold, &gold);
    if (!rc && o.matched)
        rc = val_series_read(o.matched, &matched);
    if (!rc && o.paper)
        rc = val_series_read(o.paper, &paper);
    if (!rc)
        rc = val_compare_fields_load(c, o.run, o.gold, o.matched, 0, &fs);
    if (!rc) {
        in.run_fields = fs.run;
        in.gold_fields = fs.gold;
        in.field_norms = fs.norms;
        in.matched_fields = fs.matched;
        in.c = c;
        in.kernel = o.kernel;
        in.particles = o.particles;
        in.run = run;
        in.gold = gold;
        in.matched = matched;
        in.matched_label = o.matched_label;
        in.paper = paper;
        in.paper_label = o.paper_label;
        rc = val_compare_rows(&in, rows, &n);
    }
    if (!rc && o.verdicts && !strcmp(o.verdicts, "info"))
        for (size_t i = 0; i < n; i++)
            rows[i].verdict = VAL_VERDICT_INFO;
    if (!rc && o.out)
        rc = val_compare_write(o.out, &o, rows, n);
    if (!rc)
        rc = val_compare_fields_write(o.out, &o, &fs);
    val_compare_fields_free(&fs);
    val_series_free(run);
    val_series_free(gold);
    val_series_free(matched);
    val_series_free(paper);
    sph_case_free(c);
    if (val_cli_finish("sph_compare", o.out, rc))
        return 2;
    val_compare_print(stdout, rows, n);
    nfail = val_compare_count(rows, n, VAL_VERDICT_FAIL);
    printf("%zu rows: %zu PASS, %zu FAIL, %zu inconclusive, %zu expected-fail, %zu info\n", n,
           val_compare_count(rows, n, VAL_VERDICT_PASS), nfail,
           val_compare_count(rows, n, VAL_VERDICT_INCONCLUSIVE), val_compare_count(rows, n, VAL_VERDICT_XFAIL),
           val_compare_count(rows, n, VAL_VERDICT_INFO));
    return nfail ? 1 : 0;
}
