/* sph_suites: the validation suites as a CTest script, generated from the case files by the case
 * library that parses them (SPEC section 6: cases are data; nothing here names a case).
 * Per case and per suite named in [case] suites (quick, nightly, paper), the tests are
 *   exact_<case>          an exact case's reference (sphsolid exact)                 FIXTURES_SETUP
 *   fem_<case>_m<M>       FEM on each matched mesh of [fem] meshes                   FIXTURES_SETUP, cached
 *   fem_<case>_paper      FEM on [fem] paper_mesh, implicit Euler, [fem] paper_steps (cached)
 *   sph_<case>_<N>_<K>    SPH at each [sph] particles x [sph] kernels                FIXTURES_SETUP
 *   cmp_<case>_<N>_<K>    sph_compare against the gold reference, the matched mesh and the paper run
 * for a case in suite paper the variants study (labels paper, variants) at each [sph] particles N:
 *   sphvar_<case>_<N>_<K>_<D>_<F>  sphsolid run with kernel K, sph.deformation=D, sph.force=F (cached;
 *                        a breakdown is a result: sph-run --breakdown-status/--breakdown-match)
 *   var_<case>_<N>_<K>_<D>_<F>     sph_variant: that run against the gold reference, or its breakdown
 * for a case with [ladder] (labels nightly, paper; long levels: paper, long):
 *   lsph_, lcmp_, lfem_, lfcmp_, ladder_<case>, ladder_long_<case>
 * and around them validate_begin / validate_report (one report per CTest invocation).
 *   gradefem_<case>_m<M>  (nightly) the FEM run on mesh M graded by sph-grade as if from another code: its
 *                        rows equal sph_compare --series against the gold (tests/test-grade-series.sh)
 * Each run of another code named in --grade-runs (make validate RUNS=...; CASE.ini:RUN.csv[:NAME]):
 *   grade_<case>_<NAME>   validate/sph-grade of that series (labels quick, nightly, grade), its rows in the
 *                        report beside sphsolid's (manifest lines rows and graded).
 * The fem_, sph_ and cmp_ tests carry the case's other suites (quick, nightly) only.
 * Longer than 400 lines: every test of a case and the fixtures that tie them are written here in one
 * pass, so that the suites can be read in one place. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sph_case.h"
#include "sph_error.h"
#include "sph_file.h"

#define MAXARGS 96
#define ARGLEN 1024

/* paths of the programs and directories the tests use */
typedef struct {
  const char *solver, *compare, *variant, *table, *report, *run_fem, *validate, *runs, *cache, *reports, *source,
      *binary, *freefem, *gmsh, *ff_version, *ff_loadpath, *gnuplot, *out, *manifest, *grade_runs;
} suites_paths;

typedef struct {
  int n;
  char v[MAXARGS][ARGLEN];
} arglist;

/* snprintf that refuses to truncate (a path or a list too long for the buffers here) */
static void str(char *dst, size_t len, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
static void str(char *dst, size_t len, const char *fmt, ...)
{
  va_list ap;
  va_start(ap, fmt);
  const int n = vsnprintf(dst, len, fmt, ap);
  va_end(ap);
  if (n < 0 || (size_t)n >= len) {
    fprintf(stderr, "sph_suites: '%.60s...' is longer than %zu characters\n", dst, len - 1);
    exit(1);
  }
}

static void arg(arglist *a, const char *fmt, ...)
{
  if (a->n == MAXARGS) {
    fprintf(stderr, "sph_suites: more than %d arguments in one test\n", MAXARGS);
    exit(1);
  }
  va_list ap;
  va_start(ap, fmt);
  const int n = vsnprintf(a->v[a->n++], ARGLEN, fmt, ap);
  va_end(ap);
  if (n < 0 || n >= ARGLEN) {
    fprintf(stderr, "sph_suites: an argument longer than %d characters\n", ARGLEN - 1);
    exit(1);
  }
}

/* one level of a ladder table: method, particles or nodes, rows file, run file */
typedef struct {
  char method[64], rows[ARGLEN], run[ARGLEN];
  int resolution;
} ladder_level;

typedef struct {
  int n;
  ladder_level v[2 * SPH_CASE_LIST * 4];
} ladder_levels;

static void level_add(ladder_levels *l, const char *method, int resolution, const char *rows, const char *run)
{
  if (l->n == (int)(sizeof l->v / sizeof l->v[0])) {
    fprintf(stderr, "sph_suites: too many ladder levels\n");
    exit(1);
  }
  ladder_level *v = &l->v[l->n++];
  str(v->method, sizeof v->method, "%s", method);
  str(v->rows, sizeof v->rows, "%s", rows);
  str(v->run, sizeof v->run, "%s", run);
  v->resolution = resolution;
}

/* "method|N|h|rows|run", h the spacing W / (nx - 1) of N particles or nodes on the case's lattice of
 * equal spacing (sph_case_grid; W / (sqrt(N) - 1) on a square) */
static void level_args(arglist *a, const ladder_levels *l, const sph_case *c)
{
  for (int i = 0; i < l->n; i++) {
    int nx, ny;
    const double h = sph_case_grid(c, l->v[i].resolution, &nx, &ny) ? c->W / (sqrt((double)l->v[i].resolution) - 1.0)
                                                                   : c->W / (nx - 1);
    arg(a, "%s|%d|%.12g|%s|%s", l->v[i].method, l->v[i].resolution, h, l->v[i].rows, l->v[i].run);
  }
}

/* P2 nodes of run-fem's mesh m: m square cells across the shorter side, (2 mx + 1) (2 my + 1) nodes */
static int fem_nodes(const sph_case *c, int m)
{
  const long along = lround(m * (c->W >= c->H ? c->W / c->H : c->H / c->W));
  return (int)((2 * along + 1) * (2 * m + 1));
}

/* the words of a comma- or space-separated list, appended as arguments */
static void arg_words(arglist *a, const char *list)
{
  for (const char *p = list; *p;) {
    p += strspn(p, ", \t");
    const size_t n = strcspn(p, ", \t");
    if (n)
      arg(a, "%.*s", (int)n, p);
    p += n;
  }
}

static void put_quoted(FILE *f, const char *s)
{
  fputc('"', f);
  for (; *s; s++) {
    if (*s == '"' || *s == '\\' || *s == '$')
      fputc('\\', f);
    fputc(*s, f);
  }
  fputc('"', f);
}

static void add_test(FILE *f, const char *name, const arglist *cmd)
{
  fprintf(f, "add_test([=[%s]=]", name);
  for (int i = 0; i < cmd->n; i++) {
    fputc(' ', f);
    put_quoted(f, cmd->v[i]);
  }
  fputs(")\n", f);
}

/* properties as name/value pairs in CMake's (alphabetical) order, NULL-terminated; empty values skipped */
static void set_props(FILE *f, const char *name, ...)
{
  fprintf(f, "set_tests_properties([=[%s]=] PROPERTIES ", name);
  va_list ap;
  va_start(ap, name);
  for (const char *key; (key = va_arg(ap, const char *));) {
    const char *value = va_arg(ap, const char *);
    if (!value || !*value)
      continue;
    fprintf(f, " %s ", key);
    put_quoted(f, value);
  }
  va_end(ap);
  fputs(")\n", f);
}

/* a ;-joined label or fixture list */
static void join(char *dst, size_t len, const char *a, const char *b)
{
  char tmp[ARGLEN];
  str(tmp, sizeof tmp, "%s%s%s", a, *a && *b ? ";" : "", b);
  str(dst, len, "%s", tmp);
}

static int has_word(const char *list, const char *word)
{
  const size_t len = strlen(word);
  for (const char *p = list; *p;) {
    p += strspn(p, ", \t");
    const size_t n = strcspn(p, ", \t");
    if (n == len && !strncmp(p, word, n))
      return 1;
    p += n;
  }
  return 0;
}

/* a case with a [fields] sample grid: the run also writes OUT.fields.csv (sph-run --fields-out) */
static void fields_out(arglist *a, const sph_case *c, const char *out)
{
  const size_t n = strlen(out);
  if (c->fields_nx < 2)
    return;
  arg(a, "--fields-out"), arg(a, "%.*s.fields.csv", (int)(n > 4 && !strcmp(out + n - 4, ".csv") ? n - 4 : n), out);
}

static void sph_run_cmd(arglist *a, const suites_paths *P, const char *label, const char *out, const sph_case *c,
                        const char *ini)
{
  arg(a, "%s/sph-run", P->validate);
  arg(a, "--label"), arg(a, "%s", label), arg(a, "--out"), arg(a, "%s", out);
  arg(a, "--cache"), arg(a, "%s/sph", P->cache), arg(a, "--hash-file"), arg(a, "%s", P->solver);
  arg(a, "--hash-file"), arg(a, "%s", ini);
  fields_out(a, c, out);
}

static void fem_run_cmd(arglist *a, const suites_paths *P, const char *label, const char *out, const sph_case *c,
                        const char *ini)
{
  arg(a, "%s/sph-run", P->validate);
  arg(a, "--label"), arg(a, "%s", label), arg(a, "--out"), arg(a, "%s", out);
  arg(a, "--cache"), arg(a, "%s/fem", P->cache), arg(a, "--hash-dir"), arg(a, "%s/reference", P->source);
  arg(a, "--hash-file"), arg(a, "%s", ini), arg(a, "--hash-file"), arg(a, "%s", P->freefem);
  arg(a, "--hash-file"), arg(a, "%s", P->gmsh), arg(a, "--hash-text"), arg(a, "freefem %s", P->ff_version);
  arg(a, "--hash-export"), arg(a, "%s", P->solver), arg(a, "%s", ini);
  fields_out(a, c, out);
  arg(a, "--"), arg(a, "%s", P->run_fem);
  arg(a, "%s", ini);
}

/* The ladder of one case: SPH and FEM levels, their comparisons, the tables and order checks. */
static int write_ladder(FILE *f, const suites_paths *P, const sph_case *c, const char *ini, const char *dir,
                        const char *gold, const char *gold_fixture, const char *fem_env)
{
  const char *cs = c->name;
  char name[ARGLEN], label[ARGLEN], out[ARGLEN], rows[ARGLEN], fix[ARGLEN];
  ladder_levels specs = {0}, lspecs = {0};
  if (c->n_ladder_meshes != c->n_ladder_steps)
    return sph_error(SPH_EINVAL, "%s: [ladder] meshes and steps differ in length (%d, %d)", ini, c->n_ladder_meshes,
                     c->n_ladder_steps);
  for (int i = 0; i < c->n_ladder_particles + c->n_ladder_long; i++) {
    const int islong = i >= c->n_ladder_particles;
    const int n = islong ? c->ladder_long[i - c->n_ladder_particles] : c->ladder_particles[i];
    const char *llabels = islong ? "paper;ladder;long" : "nightly;paper;ladder";
    char lfix[ARGLEN];
    str(lfix, sizeof lfix, islong ? "ladder_long_%s" : "ladder_%s", cs);
    for (const char *p = c->ladder_kernels; *p;) {
      p += strspn(p, ", \t");
      const int kn = (int)strcspn(p, ", \t");
      if (!kn)
        break;
      char k[64];
      str(k, sizeof k, "%.*s", kn, p);
      p += kn;
      arglist cmd = {0};
      str(out, sizeof out, "%s/ladder-sph-%d-%s.csv", dir, n, k);
      str(rows, sizeof rows, "%s/ladder-cmp-%d-%s.rows.csv", dir, n, k);
      str(label, sizeof label, "%s ladder sph %d %s", cs, n, k);
      str(name, sizeof name, "lsph_%s_%d_%s", cs, n, k);
      sph_run_cmd(&cmd, P, label, out, c, ini);
      arg(&cmd, "--"), arg(&cmd, "%s", P->solver), arg(&cmd, "run"), arg(&cmd, "%s", ini), arg(&cmd, "--particles"), arg(&cmd, "%d", n);
      arg(&cmd, "--kernel"), arg(&cmd, "%s", k), arg(&cmd, "--quiet");
      add_test(f, name, &cmd);
      char labels[ARGLEN];
      join(labels, sizeof labels, llabels, "sph");
      set_props(f, name, "ENVIRONMENT", "OMP_NUM_THREADS=1", "FIXTURES_SETUP", name, "LABELS", labels, "TIMEOUT",
                "3600", (char *)NULL);
      arglist cmp = {0};
      arg(&cmp, "%s", P->compare), arg(&cmp, "--case"), arg(&cmp, "%s", ini), arg(&cmp, "--run"), arg(&cmp, "%s", out);
      arg(&cmp, "--gold"), arg(&cmp, "%s", gold), arg(&cmp, "--particles"), arg(&cmp, "%d", n), arg(&cmp, "--kernel");
      arg(&cmp, "%s", k), arg(&cmp, "--verdicts"), arg(&cmp, "info"), arg(&cmp, "-o"), arg(&cmp, "%s", rows);
      char cname[ARGLEN];
      str(cname, sizeof cname, "lcmp_%s_%d_%s", cs, n, k);
      add_test(f, cname, &cmp);
      str(fix, sizeof fix, "%s;validate_comparator;%s", name, gold_fixture);
      join(labels, sizeof labels, llabels, "compare");
      set_props(f, cname, "FIXTURES_REQUIRED", fix, "FIXTURES_SETUP", lfix, "LABELS", labels, "TIMEOUT", "120",
                (char *)NULL);
      str(label, sizeof label, "SPH %s", k);
      level_add(islong ? &lspecs : &specs, label, n, rows, out);
    }
  }
  for (int i = 0; i < c->n_ladder_meshes; i++) {
    const int m = c->ladder_meshes[i], st = c->ladder_steps[i], nodes = fem_nodes(c, m);
    arglist cmd = {0};
    str(out, sizeof out, "%s/ladder-fem-m%d.csv", dir, m);
    str(rows, sizeof rows, "%s/ladder-fcmp-m%d.rows.csv", dir, m);
    str(label, sizeof label, "%s ladder fem m=%d newmark %d", cs, m, st);
    str(name, sizeof name, "lfem_%s_m%d", cs, m);
    fem_run_cmd(&cmd, P, label, out, c, ini);
    arg(&cmd, "--mesh"), arg(&cmd, "%d", m), arg(&cmd, "--scheme"), arg(&cmd, "newmark"), arg(&cmd, "--steps");
    arg(&cmd, "%d", st);
    for (const char *p = c->ladder_grading; *p;) { /* split on single spaces, as the options are written */
      const size_t n = strcspn(p, " ");
      arg(&cmd, "%.*s", (int)n, p);
      p += n + (p[n] == ' ');
    }
    add_test(f, name, &cmd);
    set_props(f, name, "ENVIRONMENT", fem_env, "FIXTURES_SETUP", name, "LABELS", "nightly;paper;ladder;fem",
              "TIMEOUT", "3600", (char *)NULL);
    arglist cmp = {0};
    arg(&cmp, "%s", P->compare), arg(&cmp, "--case"), arg(&cmp, "%s", ini), arg(&cmp, "--run"), arg(&cmp, "%s", out);
    arg(&cmp, "--gold"), arg(&cmp, "%s", gold), arg(&cmp, "--particles"), arg(&cmp, "%d", nodes);
    arg(&cmp, "--kernel"), arg(&cmp, "fem"), arg(&cmp, "--verdicts"), arg(&cmp, "info"), arg(&cmp, "-o");
    arg(&cmp, "%s", rows);
    char cname[ARGLEN], lfix[ARGLEN];
    str(cname, sizeof cname, "lfcmp_%s_m%d", cs, m);
    add_test(f, cname, &cmp);
    str(fix, sizeof fix, "%s;validate_comparator;%s", name, gold_fixture);
    str(lfix, sizeof lfix, "ladder_%s", cs);
    set_props(f, cname, "FIXTURES_REQUIRED", fix, "FIXTURES_SETUP", lfix, "LABELS", "nightly;paper;ladder;compare",
              "TIMEOUT", "120", (char *)NULL);
    level_add(&specs, "FEM P2 newmark", nodes, rows, out);
  }
  arglist cmd = {0};
  arg(&cmd, "%s/sph-ladder", P->validate), arg(&cmd, "--case"), arg(&cmd, "%s", cs), arg(&cmd, "--out");
  arg(&cmd, "%s/ladder/%s", P->binary, cs), arg(&cmd, "--table"), arg(&cmd, "%s", P->table);
  if (*c->ladder_expected) {
    arg(&cmd, "--check"), arg(&cmd, "--expected"), arg(&cmd, "%s", c->ladder_expected);
    if (sph_case_given(c, "ladder", "fem_expected"))
      arg(&cmd, "--fem-expected"), arg(&cmd, "%s", c->ladder_fem_expected);
    arg(&cmd, "--fit-from"), arg(&cmd, "%d", c->ladder_fit_from);
  }
  arg(&cmd, "--");
  level_args(&cmd, &specs, c);
  str(name, sizeof name, "ladder_%s", cs);
  add_test(f, name, &cmd);
  set_props(f, name, "FIXTURES_REQUIRED", name, "LABELS", "nightly;paper;ladder", "TIMEOUT", "120", (char *)NULL);
  if (!c->exact_modes && has_word(c->suites, "paper")) { /* make paper: one factor of the scheme at a time */
    arglist ab = {0};
    char work[ARGLEN], prefix[ARGLEN], plist[ARGLEN] = "";
    for (int i = 0; i < c->n_ladder_particles; i++) {
      const size_t used = strlen(plist);
      str(plist + used, sizeof plist - used, "%s%d", i ? " " : "", c->ladder_particles[i]);
    }
    str(work, sizeof work, "%s/ablation", dir);
    str(prefix, sizeof prefix, "%s/ladder/%s/ablation", P->binary, cs);
    arg(&ab, "%s/sph-ablation", P->validate), arg(&ab, "--case"), arg(&ab, "%s", ini), arg(&ab, "--gold");
    arg(&ab, "%s", gold), arg(&ab, "--solver"), arg(&ab, "%s", P->solver), arg(&ab, "--compare");
    arg(&ab, "%s", P->compare), arg(&ab, "--table"), arg(&ab, "%s", P->table), arg(&ab, "--work");
    arg(&ab, "%s", work), arg(&ab, "--out"), arg(&ab, "%s", prefix), arg(&ab, "--particles"), arg(&ab, "%s", plist);
    str(name, sizeof name, "ablation_%s", cs);
    add_test(f, name, &ab);
    str(fix, sizeof fix, "validate_comparator;%s", gold_fixture);
    set_props(f, name, "FIXTURES_REQUIRED", fix, "LABELS", "paper;ablation", "TIMEOUT", "14400", (char *)NULL);
  }
  if (lspecs.n) { /* make paper only: the same tables and checks with the long levels added */
    level_args(&cmd, &lspecs, c);
    char lname[ARGLEN];
    str(lname, sizeof lname, "ladder_long_%s", cs);
    add_test(f, lname, &cmd);
    join(fix, sizeof fix, name, lname);
    set_props(f, lname, "DEPENDS", name, "FIXTURES_REQUIRED", fix, "LABELS", "paper;ladder;long", "TIMEOUT", "120",
              (char *)NULL);
  }
  return SPH_OK;
}

/* the cases whose manifest lines (case, gold) are written */
static char manifest_cases[2 * SPH_CASE_LIST * 16][64];
static int n_manifest_cases;

static int manifest_has_case(const char *name)
{
  for (int i = 0; i < n_manifest_cases; i++)
    if (!strcmp(manifest_cases[i], name))
      return 1;
  return 0;
}

static void manifest_case(FILE *man, const char *name, const char *ini, const char *gold)
{
  if (manifest_has_case(name))
    return;
  if (n_manifest_cases == (int)(sizeof manifest_cases / sizeof manifest_cases[0])) {
    fprintf(stderr, "sph_suites: too many cases\n");
    exit(1);
  }
  str(manifest_cases[n_manifest_cases++], sizeof manifest_cases[0], "%s", name);
  fprintf(man, "case\t%s\t%s\ngold\t%s\t%s\n", name, ini, name, gold);
}

/* The tests of one case; its labels are appended to all_labels, its manifest lines to man. */
static int write_case(FILE *f, FILE *man, const suites_paths *P, const sph_case *c, const char *ini,
                      char *all_labels)
{
  const char *cs = c->name;
  char labels[ARGLEN] = "", dir[ARGLEN], gold[ARGLEN], gold_fixture[ARGLEN] = "", name[ARGLEN], out[ARGLEN];
  char fem_env[3 * ARGLEN], tmp[ARGLEN];
  const int variants = has_word(c->suites, "paper");
  if (has_word(c->suites, "quick"))
    join(labels, sizeof labels, labels, "quick");
  if (has_word(c->suites, "nightly"))
    join(labels, sizeof labels, labels, "nightly");
  if (!*labels && !variants)
    return SPH_OK;
  /* suite paper only: the variants study, no pass/fail runs and no FEM */
  const int runs = *labels != '\0';
  const char *kernels = runs ? c->kernels : "";
  const int n_meshes = runs && sph_case_given(c, "fem", "meshes") ? c->n_meshes : 0;
  const int paper_fem = runs && sph_case_given(c, "fem", "paper_mesh") && sph_case_given(c, "fem", "paper_steps");
  const int cmp_paper = sph_case_given(c, "fem", "paper_mesh") && sph_case_given(c, "fem", "paper_steps");
  const char *scheme = c->scheme;
  char steps[32] = "";
  if (sph_case_given(c, "fem", "steps"))
    str(steps, sizeof steps, "%d", c->steps);
  str(dir, sizeof dir, "%s/%s", P->runs, cs);
  str(gold, sizeof gold, "%s/reference/gold/%s.csv", P->source, cs);
  str(fem_env, sizeof fem_env, "FF_LOADPATH=%s;OMP_NUM_THREADS=1;SPHSOLID=%s", P->ff_loadpath, P->solver);
  if (c->exact_modes) { /* an exact case's reference is its exact solution, generated here */
    str(gold, sizeof gold, "%s/exact.csv", dir);
    str(gold_fixture, sizeof gold_fixture, "exact_%s", cs);
    arglist cmd = {0};
    arg(&cmd, "sh"), arg(&cmd, "-c");
    arg(&cmd, "mkdir -p '%s' && '%s' exact '%s' -o '%s'", dir, P->solver, ini, gold);
    add_test(f, gold_fixture, &cmd);
    set_props(f, gold_fixture, "FIXTURES_SETUP", gold_fixture, "LABELS", "quick;nightly;paper", "TIMEOUT", "120",
              (char *)NULL);
  }
  manifest_case(man, cs, ini, gold);
  /* FEM: matched meshes, then the paper's configuration */
  for (int i = 0; i < n_meshes + paper_fem; i++) {
    const int paper = i == n_meshes, m = paper ? c->paper_mesh : c->meshes[i];
    const char *sch = paper ? "euler" : scheme;
    char nst[32], title[ARGLEN];
    if (paper)
      str(nst, sizeof nst, "%d", c->paper_steps);
    else
      str(nst, sizeof nst, "%s", steps);
    if (paper)
      str(title, sizeof title, "paper m=%d euler %s", m, nst);
    else
      str(title, sizeof title, "m=%d %s %s", m, sch, nst);
    for (size_t n = strlen(title); n && title[n - 1] == ' '; n--)
      title[n - 1] = '\0';
    if (paper)
      str(name, sizeof name, "fem_%s_paper", cs), str(out, sizeof out, "%s/fem-paper.csv", dir);
    else
      str(name, sizeof name, "fem_%s_m%d", cs, m), str(out, sizeof out, "%s/fem-m%d.csv", dir, m);
    str(tmp, sizeof tmp, "%s fem %s", cs, title);
    arglist cmd = {0};
    fem_run_cmd(&cmd, P, tmp, out, c, ini);
    arg(&cmd, "--mesh"), arg(&cmd, "%d", m), arg(&cmd, "--scheme"), arg(&cmd, "%s", sch);
    if (*nst)
      arg(&cmd, "--steps"), arg(&cmd, "%s", nst);
    add_test(f, name, &cmd);
    join(tmp, sizeof tmp, labels, "fem");
    set_props(f, name, "ENVIRONMENT", fem_env, "FIXTURES_REQUIRED", "validate_report", "FIXTURES_SETUP", name,
              "LABELS", tmp, "TIMEOUT", "3600", (char *)NULL);
    fprintf(man, "fem\t%s\t%s\t%s\n", cs, title, out);
    if (!paper && has_word(c->suites, "nightly")) { /* the FEM run graded as if from another code */
      char gname[ARGLEN], gfix[3 * ARGLEN], window[32], n[32], gn[64];
      str(window, sizeof window, isnan(c->window) ? "none" : "%.17g", c->window);
      str(n, sizeof n, "%d", (2 * m + 1) * (2 * m + 1));
      str(gn, sizeof gn, "fem-m%d", m);
      str(gname, sizeof gname, "gradefem_%s_m%d", cs, m);
      arglist g = {0};
      arg(&g, "bash"), arg(&g, "%s/tests/test-grade-series.sh", P->validate), arg(&g, "%s/sph-grade", P->validate);
      arg(&g, "%s", P->compare), arg(&g, "%s", ini), arg(&g, "%s", out), arg(&g, "%s", gold), arg(&g, "%s", window);
      arg(&g, "%s", n), arg(&g, "%s", gn), arg(&g, "%s/grade-fem", dir);
      add_test(f, gname, &g);
      str(gfix, sizeof gfix, "%s;validate_comparator", name);
      join(gfix, sizeof gfix, gfix, gold_fixture);
      set_props(f, gname, "FIXTURES_REQUIRED", gfix, "LABELS", "nightly;grade", "TIMEOUT", "120", (char *)NULL);
    }
  }
  for (int i = 0; i < c->n_particles; i++) {
    const int n = c->particles[i];
    int matched = 0; /* the matched mesh: as many P2 nodes as particles */
    for (int j = 0; j < n_meshes; j++)
      if (fem_nodes(c, c->meshes[j]) == n)
        matched = c->meshes[j];
    for (const char *p = kernels; *p;) {
      p += strspn(p, ", \t");
      const int kn = (int)strcspn(p, ", \t");
      if (!kn)
        break;
      char k[64], rows[ARGLEN], needs[3 * ARGLEN];
      str(k, sizeof k, "%.*s", kn, p);
      p += kn;
      str(name, sizeof name, "sph_%s_%d_%s", cs, n, k);
      str(out, sizeof out, "%s/sph-%d-%s.csv", dir, n, k);
      str(tmp, sizeof tmp, "%s sph %d %s", cs, n, k);
      arglist cmd = {0};
      sph_run_cmd(&cmd, P, tmp, out, c, ini);
      arg(&cmd, "--"), arg(&cmd, "%s", P->solver), arg(&cmd, "run"), arg(&cmd, "%s", ini), arg(&cmd, "--particles");
      arg(&cmd, "%d", n), arg(&cmd, "--kernel"), arg(&cmd, "%s", k);
      add_test(f, name, &cmd);
      join(tmp, sizeof tmp, labels, "sph");
      set_props(f, name, "ENVIRONMENT", "OMP_NUM_THREADS=1", "FIXTURES_REQUIRED", "validate_report", "FIXTURES_SETUP",
                name, "LABELS", tmp, "TIMEOUT", "3600", (char *)NULL);
      fprintf(man, "sph\t%s\t%d\t%s\t%s\n", cs, n, k, out);
      str(rows, sizeof rows, "%s/cmp-%d-%s.rows.csv", dir, n, k);
      arglist cmp = {0};
      arg(&cmp, "%s", P->compare), arg(&cmp, "--case"), arg(&cmp, "%s", ini), arg(&cmp, "--run"), arg(&cmp, "%s", out);
      arg(&cmp, "--gold"), arg(&cmp, "%s", gold), arg(&cmp, "--particles"), arg(&cmp, "%d", n), arg(&cmp, "--kernel");
      arg(&cmp, "%s", k), arg(&cmp, "-o"), arg(&cmp, "%s", rows);
      str(needs, sizeof needs, "%s", name);
      if (matched) {
        arg(&cmp, "--matched"), arg(&cmp, "%s/fem-m%d.csv", dir, matched), arg(&cmp, "--matched-label");
        arg(&cmp, "fem m=%d %s %s", matched, scheme, steps);
        str(tmp, sizeof tmp, "fem_%s_m%d", cs, matched);
        join(needs, sizeof needs, needs, tmp);
      }
      if (cmp_paper) {
        arg(&cmp, "--paper"), arg(&cmp, "%s/fem-paper.csv", dir), arg(&cmp, "--paper-label");
        arg(&cmp, "fem paper m=%d euler %d", c->paper_mesh, c->paper_steps);
        str(tmp, sizeof tmp, "fem_%s_paper", cs);
        join(needs, sizeof needs, needs, tmp);
      }
      join(needs, sizeof needs, needs, "validate_report;validate_comparator");
      join(needs, sizeof needs, needs, gold_fixture);
      str(tmp, sizeof tmp, "cmp_%s_%d_%s", cs, n, k);
      add_test(f, tmp, &cmp);
      char lab[ARGLEN];
      join(lab, sizeof lab, labels, "compare");
      set_props(f, tmp, "FIXTURES_REQUIRED", needs, "LABELS", lab, "TIMEOUT", "120", (char *)NULL);
      fprintf(man, "rows\t%s\t%d\t%s\t%s\n", cs, n, k, rows);
    }
  }
  /* the variants study: [sph] particles x variants_kernels x variants_deformation x variants_force */
  for (int i = 0; i < c->n_particles && variants; i++) {
    const int n = c->particles[i];
    arglist ks = {0}, ds = {0}, fs = {0};
    arg_words(&ks, c->variants_kernels), arg_words(&ds, c->variants_deformation), arg_words(&fs, c->variants_force);
    for (int a = 0; a < ks.n; a++)
      for (int b = 0; b < ds.n; b++)
        for (int d = 0; d < fs.n; d++) {
          const char *k = ks.v[a], *de = ds.v[b], *fo = fs.v[d];
          const size_t dl = strlen(de);
          const int band = dl > 5 && !strcmp(de + dl - 5, "-band");
          char id[ARGLEN], vrow[ARGLEN], fix[3 * ARGLEN], form[ARGLEN], deformation[ARGLEN];
          str(form, sizeof form, "%.*s", (int)(dl - (band ? 5 : 0)), de);
          /* de = <form>-<smoothing>: the rate or updated form with that smoothing length */
          const char *dash = strchr(form, '-'), *sm = dash ? dash + 1 : "fixed";
          str(deformation, sizeof deformation, "%.*s", dash ? (int)(dash - form) : (int)strlen(form), form);
          if (sph_case_refusal(deformation, fo, band, c->hourglass_str)) /* sphsolid would refuse it */
            continue;
          str(id, sizeof id, "%s_%d_%s_%s_%s", cs, n, k, de, fo);
          str(out, sizeof out, "%s/var-%d-%s-%s-%s.csv", dir, n, k, de, fo);
          str(vrow, sizeof vrow, "%s/var-%d-%s-%s-%s.row.csv", dir, n, k, de, fo);
          str(tmp, sizeof tmp, "%s variant %d %s %s %s", cs, n, k, de, fo);
          /* a breakdown: exit 2 (J <= 0, NaN) or 1 (a singular correction in the rate form) with
           * "step N, t = T" in the message; bad input (also exit 1) fails before any step */
          arglist cmd = {0};
          sph_run_cmd(&cmd, P, tmp, out, c, ini);
          arg(&cmd, "--breakdown-status"), arg(&cmd, "1,2"), arg(&cmd, "--breakdown-match");
          arg(&cmd, "step [0-9]+, t = "), arg(&cmd, "--"), arg(&cmd, "%s", P->solver), arg(&cmd, "run");
          arg(&cmd, "%s", ini), arg(&cmd, "--particles"), arg(&cmd, "%d", n), arg(&cmd, "--kernel"), arg(&cmd, "%s", k);
          arg(&cmd, "--set"), arg(&cmd, "sph.deformation=%s", deformation);
          arg(&cmd, "--set"), arg(&cmd, "sph.smoothing=%s", sm);
          if (band)
            arg(&cmd, "--set"), arg(&cmd, "sph.referential_band=%.17g", c->variants_band), arg(&cmd, "--set"),
                arg(&cmd, "sph.referential_band_unit=%s", c->variants_band_unit_str);
          arg(&cmd, "--set"), arg(&cmd, "sph.force=%s", fo);
          str(name, sizeof name, "sphvar_%s", id);
          add_test(f, name, &cmd);
          set_props(f, name, "ENVIRONMENT", "OMP_NUM_THREADS=1", "FIXTURES_REQUIRED", "validate_report",
                    "FIXTURES_SETUP", name, "LABELS", "paper;variants;sph", "TIMEOUT", "3600", (char *)NULL);
          arglist var = {0};
          arg(&var, "%s", P->variant), arg(&var, "--case"), arg(&var, "%s", ini), arg(&var, "--run"), arg(&var, "%s", out);
          arg(&var, "--gold"), arg(&var, "%s", gold), arg(&var, "--particles"), arg(&var, "%d", n);
          arg(&var, "--kernel"), arg(&var, "%s", k), arg(&var, "--deformation"), arg(&var, "%s", de);
          arg(&var, "--force"), arg(&var, "%s", fo), arg(&var, "-o"), arg(&var, "%s", vrow);
          str(fix, sizeof fix, "%s;validate_report;validate_comparator;%s", name, gold_fixture);
          str(tmp, sizeof tmp, "var_%s", id);
          add_test(f, tmp, &var);
          set_props(f, tmp, "FIXTURES_REQUIRED", fix, "LABELS", "paper;variants;compare", "TIMEOUT", "120",
                    (char *)NULL);
          fprintf(man, "vsph\t%s\t%d\t%s/%s/%s\t%s\n", cs, n, k, de, fo, out);
          fprintf(man, "variant\t%s\t%d\t%s/%s/%s\t%s\n", cs, n, k, de, fo, vrow);
        }
  }
  if (variants)
    join(labels, sizeof labels, labels, "paper;variants");
  int rc = c->n_ladder_particles ? write_ladder(f, P, c, ini, dir, gold, gold_fixture, fem_env) : SPH_OK;
  for (const char *p = labels; *p && !rc;) { /* the union of labels, in order of appearance */
    const size_t n = strcspn(p, ";");
    char word[64];
    str(word, sizeof word, "%.*s", (int)n, p);
    char padded[ARGLEN + 2], probe[80];
    str(padded, sizeof padded, ";%s;", all_labels);
    str(probe, sizeof probe, ";%s;", word);
    if (!strstr(padded, probe))
      join(all_labels, ARGLEN, all_labels, word);
    p += n + (p[n] == ';');
  }
  return rc;
}

/* One run of another code, "CASE.ini:RUN.csv[:NAME]" (paths relative to the source directory unless
   absolute; NAME, default the run's file name without .csv, names it in the rows): its grade test and
   manifest lines. */
static int write_grade(FILE *f, FILE *man, const suites_paths *P, const char *spec)
{
  char ini[ARGLEN], run[ARGLEN], name[64], field[3][ARGLEN] = {"", "", ""}, dir[ARGLEN], rows[ARGLEN], test[ARGLEN];
  int nf = 0;
  for (const char *p = spec; nf < 3;) {
    const size_t n = strcspn(p, ":");
    str(field[nf++], ARGLEN, "%.*s", (int)n, p);
    if (!p[n])
      break;
    p += n + 1;
  }
  int colons = 0;
  for (const char *p = spec; *p; p++)
    colons += *p == ':';
  if (nf < 2 || colons > 2 || !*field[0] || !*field[1])
    return sph_error(SPH_EINVAL, "RUNS: '%s': expected CASE.ini:RUN.csv[:NAME]", spec);
  str(ini, sizeof ini, "%s%s%s", field[0][0] == '/' ? "" : P->source, field[0][0] == '/' ? "" : "/", field[0]);
  str(run, sizeof run, "%s%s%s", field[1][0] == '/' ? "" : P->source, field[1][0] == '/' ? "" : "/", field[1]);
  if (*field[2])
    str(name, sizeof name, "%s", field[2]);
  else {
    const char *b = strrchr(field[1], '/');
    b = b ? b + 1 : field[1];
    const size_t n = strlen(b) > 4 && !strcmp(b + strlen(b) - 4, ".csv") ? strlen(b) - 4 : strlen(b);
    if (n >= sizeof name)
      return sph_error(SPH_EINVAL, "RUNS: '%s': the name '%.*s' is longer than %zu characters", spec, (int)n, b,
                       sizeof name - 1);
    str(name, sizeof name, "%.*s", (int)n, b);
  }
  if (!*name || strlen(name) > 31 || strspn(name, "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789._-") !=
                                          strlen(name))
    return sph_error(SPH_EINVAL, "RUNS: '%s': the name '%s' is not 1 to 31 letters, digits, '.', '_' or '-'", spec,
                     name);
  FILE *t = fopen(run, "r");
  if (!t)
    return sph_error(SPH_EIO, "RUNS: '%s': %s: cannot open", spec, run);
  fclose(t);
  sph_case *c;
  int rc = sph_case_read(ini, &c);
  if (rc)
    return rc;
  char gold[ARGLEN], fixtures[ARGLEN] = "validate_report;validate_comparator";
  str(dir, sizeof dir, "%s/%s", P->runs, c->name);
  str(rows, sizeof rows, "%s/grade-%s.rows.csv", dir, name);
  str(test, sizeof test, "grade_%s_%s", c->name, name);
  arglist cmd = {0};
  arg(&cmd, "sh"), arg(&cmd, "-c"), arg(&cmd, "mkdir -p \"$0\" && exec \"$@\""), arg(&cmd, "%s", dir);
  arg(&cmd, "%s/sph-grade", P->validate), arg(&cmd, "%s", ini), arg(&cmd, "%s", run), arg(&cmd, "--name");
  arg(&cmd, "%s", name), arg(&cmd, "-o"), arg(&cmd, "%s", rows);
  if (c->exact_modes) { /* an exact case's gold is its exact solution (the exact_<case> test writes it) */
    str(gold, sizeof gold, "%s/exact.csv", dir);
    arg(&cmd, "--gold"), arg(&cmd, "%s", gold);
    char tmp[ARGLEN];
    str(tmp, sizeof tmp, "exact_%s", c->name);
    join(fixtures, sizeof fixtures, fixtures, tmp);
  } else {
    const char *slash = strrchr(ini, '/');
    str(gold, sizeof gold, "%.*s/../reference/gold/%s.csv", slash ? (int)(slash - ini) : 1, slash ? ini : ".",
        c->name);
  }
  add_test(f, test, &cmd);
  char env[ARGLEN];
  str(env, sizeof env, "SPH_COMPARE=%s", P->compare);
  set_props(f, test, "ENVIRONMENT", env, "FIXTURES_REQUIRED", fixtures, "LABELS", "quick;nightly;grade", "TIMEOUT",
            "120", (char *)NULL);
  manifest_case(man, c->name, ini, gold);
  fprintf(man, "graded\t%s\t-\t%s\t%s\n", c->name, name, run);
  fprintf(man, "rows\t%s\t-\t%s\t%s\n", c->name, name, rows);
  sph_case_free(c);
  return SPH_OK;
}

/* the words of the --grade-runs file (one run each, blank-separated) */
static int write_grades(FILE *f, FILE *man, const suites_paths *P)
{
  FILE *in = fopen(P->grade_runs, "r");
  char word[3 * ARGLEN];
  int rc = SPH_OK;
  if (!in)
    return sph_error(SPH_EIO, "%s: cannot open", P->grade_runs);
  while (rc == SPH_OK && fscanf(in, " %3071s", word) == 1)
    rc = write_grade(f, man, P, word);
  fclose(in);
  return rc;
}

static void usage(FILE *f)
{
  fputs("usage: sph_suites --out FILE.cmake --manifest FILE.tsv --solver P --compare P --variant P --table P\n"
        "       --report P --run-fem P --validate DIR --runs DIR --cache DIR --reports DIR --source DIR\n"
        "       --binary DIR --freefem P --gmsh P --ff-version V --ff-loadpath DIR --gnuplot P --grade-runs FILE\n"
        "       CASE.ini...\n"
        "Writes the CTest script of the validation suites of the case files (and the report's manifest);\n"
        "FILE lists runs of other codes to grade, CASE.ini:RUN.csv[:NAME] each (may be empty).\n",
        f);
}

int main(int argc, char **argv)
{
  suites_paths P = {0};
  struct {
    const char *name, **dst;
  } opts[] = {{"--solver", &P.solver},       {"--compare", &P.compare},   {"--variant", &P.variant},
              {"--table", &P.table},         {"--report", &P.report},     {"--run-fem", &P.run_fem},
              {"--validate", &P.validate},   {"--runs", &P.runs},         {"--cache", &P.cache},
              {"--reports", &P.reports},     {"--source", &P.source},     {"--binary", &P.binary},
              {"--freefem", &P.freefem},     {"--gmsh", &P.gmsh},         {"--ff-version", &P.ff_version},
              {"--ff-loadpath", &P.ff_loadpath}, {"--gnuplot", &P.gnuplot}, {"--out", &P.out},
              {"--manifest", &P.manifest}, {"--grade-runs", &P.grade_runs}};
  const int nopts = (int)(sizeof opts / sizeof opts[0]);
  int i = 1;
  for (; i < argc && !strncmp(argv[i], "--", 2); i += 2) {
    int k = 0;
    while (k < nopts && strcmp(argv[i], opts[k].name))
      k++;
    if (k == nopts || i + 1 >= argc) {
      fprintf(stderr, "sph_suites: %s: unknown option or missing value\n", argv[i]);
      usage(stderr);
      return 1;
    }
    *opts[k].dst = argv[i + 1];
  }
  for (int k = 0; k < nopts; k++)
    if (!*opts[k].dst) {
      fprintf(stderr, "sph_suites: %s is required\n", opts[k].name);
      usage(stderr);
      return 1;
    }
  FILE *f = sph_file_open(P.out), *man = f ? sph_file_open(P.manifest) : NULL;
  if (!f || !man) {
    fprintf(stderr, "sph_suites: %s\n", sph_error_message());
    if (f)
      sph_file_commit(f, P.out, 0);
    return 3;
  }
  fputs("# Generated by sph_suites from the case files: the validation suites (do not edit).\n", f);
  char all_labels[ARGLEN] = "";
  int rc = SPH_OK;
  for (; i < argc && !rc; i++) {
    sph_case *c;
    rc = sph_case_read(argv[i], &c);
    if (!rc) {
      rc = write_case(f, man, &P, c, argv[i], all_labels);
      sph_case_free(c);
    }
  }
  if (!rc)
    rc = write_grades(f, man, &P);
  if (!rc && *all_labels) { /* one report per CTest invocation, of the comparisons that ran */
    arglist cmd = {0};
    arg(&cmd, "%s/sph-report", P.validate), arg(&cmd, "--begin"), arg(&cmd, "--manifest"), arg(&cmd, "%s", P.manifest);
    add_test(f, "validate_begin", &cmd);
    set_props(f, "validate_begin", "FIXTURES_SETUP", "validate_report", "LABELS", all_labels, (char *)NULL);
    arglist rep = {0};
    arg(&rep, "%s/sph-report", P.validate), arg(&rep, "--manifest"), arg(&rep, "%s", P.manifest);
    arg(&rep, "--reports"), arg(&rep, "%s", P.reports), arg(&rep, "--source"), arg(&rep, "%s", P.source);
    arg(&rep, "--exe"), arg(&rep, "%s", P.report), arg(&rep, "--gnuplot"), arg(&rep, "%s", P.gnuplot);
    arg(&rep, "--plots"), arg(&rep, "%s/plots", P.validate);
    add_test(f, "validate_report", &rep);
    set_props(f, "validate_report", "FIXTURES_CLEANUP", "validate_report", "FIXTURES_REQUIRED", "validate_comparator",
              "LABELS", all_labels, "TIMEOUT", "300", (char *)NULL);
  }
  if (rc)
    fprintf(stderr, "sph_suites: %s\n", sph_error_message());
  const int ok = rc == SPH_OK;
  const int wrc = sph_file_commit(man, P.manifest, ok) | sph_file_commit(f, P.out, ok);
  if (ok && wrc)
    fprintf(stderr, "sph_suites: %s\n", sph_error_message());
  return rc ? 1 : wrc ? 3 : 0;
}
