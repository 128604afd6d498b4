/* The field file (sph_fields.h) of short runs: its rows at the probe particles are the series' probe
 * values at the same times, the t = 0 velocities the case's initial expressions; a [fields] grid
 * that is not in the particle lattice is refused before the first step, with no file left. */
#include "test_util.h"

#include <math.h>

#include "sph_fields.h"
#include "sph_output.h"

#define NFC 11 /* t,X,Y,ux,uy,vx,vy,sxx,syy,sxy,szz */

typedef struct {
  int nrows, ncol;
  double *v;
  char meta[4096]; /* the # lines */
} csv;

/* the data rows of a CSV written by sph_output or sph_fields, the header checked when want is not NULL */
static void csv_read(const char *path, const char *want, csv *out)
{
  FILE *f = fopen(path, "r");
  assert_non_null(f);
  memset(out, 0, sizeof *out);
  char line[8192];
  int header = 0, cap = 0;
  while (fgets(line, sizeof line, f)) {
    if (line[0] == '#') {
      const size_t used = strlen(out->meta), n = strlen(line);
      if (used + n < sizeof out->meta)
        memcpy(out->meta + used, line, n + 1);
      continue;
    }
    line[strcspn(line, "\n")] = '\0';
    if (!header) {
      header = 1;
      if (want)
        assert_string_equal(line, want);
      out->ncol = 1;
      for (const char *p = line; *p; p++)
        out->ncol += *p == ',';
      continue;
    }
    if (out->nrows == cap) {
      cap = cap ? 2 * cap : 1024;
      out->v = realloc(out->v, (size_t)cap * out->ncol * sizeof *out->v);
      assert_non_null(out->v);
    }
    char *p = line, *end;
    for (int j = 0; j < out->ncol; j++) {
      out->v[(size_t)out->nrows * out->ncol + j] = strtod(p, &end);
      assert_true(end != p && (*end == ',' || (*end == '\0' && j + 1 == out->ncol)));
      p = end + (*end == ',');
    }
    out->nrows++;
  }
  fclose(f);
  assert_true(header);
}

static double at(const csv *c, int row, int col) { return c->v[(size_t)row * c->ncol + col]; }

/* the field row of point (X, Y) at time t, matched by coordinates (1e-9 W) and time (1e-9 t_end) */
static int field_row(const csv *f, double t, double X, double Y, double t_end)
{
  for (int i = 0; i < f->nrows; i++)
    if (fabs(at(f, i, 0) - t) <= 1e-9 * t_end && fabs(at(f, i, 1) - X) <= 1e-9 && fabs(at(f, i, 2) - Y) <= 1e-9)
      return i;
  fail_msg("no field row at t = %g, (%g, %g)", t, X, Y);
  return -1;
}

/* both printed from one double (the series with 17 digits, the field file with 11): equal to 5e-11 */
static void assert_same(double field, double series, const char *what, double t)
{
  if (!(fabs(field - series) <= 1e-10 * fabs(series)))
    fail_msg("%s at t = %g: field file %.17g, series %.17g", what, t, field, series);
}

/* Runs the case (path, or the base case when NULL) with overrides into a series and a field file;
 * returns the status of the run with the field file closed. */
static int run_fields(const char *path, const char *const *set, sph_case *c, const char *series, const char *fields)
{
  int n = 0;
  while (set[n])
    n++;
  if (path ? sph_case_load(c, path, n, (char *const *)set) : test_load(c, test_base_case, set))
    fail_msg("case: %s", sph_error_message());
  int nx, ny;
  assert_int_equal(sph_case_grid(c, c->particles[0], &nx, &ny), 0);
  sph_fields *w;
  assert_int_equal(sph_fields_alloc(c, nx, ny, fields, "test_fields", &w), 0);
  sph_run_opts o = {.fields = sph_fields_snapshot, .fields_ctx = w};
  sph_series s;
  int rc = sph_run(c, nx, ny, &o, &s);
  if (!rc)
    assert_int_equal(sph_output_series(series, c, &s, "test_fields"), 0);
  const int rc_close = sph_fields_close(w, rc == SPH_OK);
  sph_series_free(&s);
  return rc ? rc : rc_close;
}

/* The field file against the series of the same run: grid order, times, probe values. */
static void check_run(const char *what, const char *path, const char *const *set, int initial)
{
  char series[64], fields[64];
  snprintf(series, sizeof series, "/tmp/sph_fields_s_XXXXXX");
  snprintf(fields, sizeof fields, "/tmp/sph_fields_f_XXXXXX");
  close(mkstemp(series));
  close(mkstemp(fields));
  sph_case c;
  if (run_fields(path, set, &c, series, fields))
    fail_msg("%s: %s", what, sph_error_message());
  csv s, f;
  csv_read(series, NULL, &s);
  csv_read(fields, SPH_FIELDS_HEADER, &f);
  unlink(series);
  unlink(fields);
  assert_int_equal(f.ncol, NFC);
  char want[128];
  snprintf(want, sizeof want, "# fields_grid: %d x %d\n# fields_every: %d\n", c.fields_nx, c.fields_ny,
           c.fields_every);
  assert_non_null(strstr(f.meta, want));
  assert_non_null(strstr(f.meta, "# code_version: "));
  assert_non_null(strstr(f.meta, c.n_fields_maps ? "# fields_maps: 0, 0.2" : "# fields_maps: none\n"));
  assert_non_null(strstr(f.meta, "# kernel: "));
  const int np = c.fields_nx * c.fields_ny, nt = (s.nrows - 1) / c.fields_every + 1;
  assert_int_equal(f.nrows, nt * np);
  /* rows grouped by time, j outer, i inner, at the grid points */
  for (int r = 0; r < f.nrows; r++) {
    const int k = r / np, i = r % np % c.fields_nx, j = r % np / c.fields_nx;
    assert_true(fabs(at(&f, r, 0) - k * c.fields_every * c.dt_out) <= 1e-9 * c.t_end);
    assert_true(fabs(at(&f, r, 1) - i * c.W / (c.fields_nx - 1)) <= 1e-9 * c.W);
    assert_true(fabs(at(&f, r, 2) - j * c.H / (c.fields_ny - 1)) <= 1e-9 * c.H);
  }
  for (int k = 0; k < s.nrows; k += c.fields_every) {
    const double t = at(&s, k, 0);
    const int ru = field_row(&f, t, c.probe_u[0], c.probe_u[1], c.t_end);
    const int rs = field_row(&f, t, c.probe_s[0], c.probe_s[1], c.t_end);
    assert_same(at(&f, ru, 3), at(&s, k, SPH_UX), "ux", t);
    assert_same(at(&f, ru, 4), at(&s, k, SPH_UY), "uy", t);
    for (int q = 0; q < 4; q++)
      assert_same(at(&f, rs, 7 + q), at(&s, k, SPH_SXX + q), "stress", t);
  }
  /* t = 0: u = 0, v = (0.5 Y, 0) of [initial] (0 on the clamped edge Y = 0 too), to the 11 digits printed */
  for (int r = 0; r < np && initial; r++) {
    assert_true(at(&f, r, 3) == 0 && at(&f, r, 4) == 0 && at(&f, r, 6) == 0);
    assert_true(fabs(at(&f, r, 5) - 0.5 * at(&f, r, 2)) <= 1e-10 * 0.5);
  }
  print_message("%s: %d field rows, %d times, probe rows equal the series\n", what, f.nrows, nt);
  free(s.v);
  free(f.v);
}

static void test_swing_forms(void **state)
{
  (void)state;
  const char *ref[] = {"time.end=0.2", "fields.nx=21", "fields.ny=21", "fields.every=2", NULL};
  check_run("referential", NULL, ref, 1);
  const char *rate[] = {"time.end=0.2", "fields.nx=21", "fields.ny=21", "fields.every=2", "sph.deformation=rate", NULL};
  check_run("rate", NULL, rate, 1);
  const char *maxw[] = {"time.end=0.2",           "fields.nx=11",   "fields.ny=21",        "fields.every=1",
                        "material.model=maxwell", "material.eta=1", "fields.maps=0, 0.2", NULL};
  check_run("maxwell", NULL, maxw, 1);
}

static void test_exact_case(void **state)
{
  (void)state;
  const char *set[] = {"time.end=0.2", "fields.nx=21", "fields.ny=21", "fields.every=2", NULL};
  check_run("mms", SPH_TEST_CASES_DIR "/mms.ini", set, 0);
}

/* The particles chosen are those at the grid points; a grid not in the lattice is refused. */
static void test_select(void **state)
{
  (void)state;
  sph_case c;
  const char *set[] = {"geometry.W=2", "geometry.H=0.5", "sph.particles=85", "probes.displacement=2,0.5",
                       "fields.nx=9", "fields.ny=3", NULL};
  assert_int_equal(test_load(&c, test_base_case, set), 0);
  const int clamped[4] = {1, 0, 0, 0};
  sph_lattice *l = sph_lattice_alloc(2, 0.5, 17, 5, clamped, 2); /* dx = 1/8: the 9 x 3 grid is every other point */
  assert_non_null(l);
  int idx[27];
  assert_int_equal(sph_fields_select(&c, l, idx), 0);
  for (int j = 0; j < 3; j++)
    for (int i = 0; i < 9; i++) {
      const int a = idx[i + 9 * j];
      assert_true(a >= 0 && a < l->n_body);
      assert_true(fabs(l->X[2 * a] - 0.25 * i) <= 1e-15 && fabs(l->X[2 * a + 1] - 0.25 * j) <= 1e-15);
    }
  c.fields_ny = 4; /* Y = 1/6 is no lattice row */
  assert_int_equal(sph_fields_select(&c, l, idx), SPH_EINVAL);
  assert_non_null(strstr(sph_error_message(), "the particle lattice 17x5 of 85 particles does not contain the field "
                                              "grid 9 x 4 of [fields] ("));
  sph_lattice_free(l);
}

static void test_refusal(void **state)
{
  (void)state;
  char series[64], fields[64], tmp[80];
  snprintf(series, sizeof series, "/tmp/sph_fields_s_XXXXXX");
  snprintf(fields, sizeof fields, "/tmp/sph_fields_f_XXXXXX");
  close(mkstemp(series));
  close(mkstemp(fields));
  unlink(series);
  unlink(fields);
  /* 4 points on [0, 1]: X = 1/3 is not a multiple of dx = 1/20 */
  const char *set[] = {"time.end=0.2", "fields.nx=4", "fields.ny=4", NULL};
  sph_case c;
  assert_int_equal(run_fields(NULL, set, &c, series, fields), SPH_EINVAL);
  assert_non_null(strstr(sph_error_message(), "the particle lattice 21x21 of 441 particles does not contain the field "
                                              "grid 4 x 4 of [fields] ("));
  assert_non_null(strstr(sph_error_message(), "(0.3333333333, 0)"));
  snprintf(tmp, sizeof tmp, "%s.tmp", fields);
  assert_true(access(fields, F_OK) != 0 && access(tmp, F_OK) != 0 && access(series, F_OK) != 0);
  /* more grid rows than lattice rows: refused before anything is allocated */
  sph_fields *w;
  const char *big[] = {"fields.nx=21", "fields.ny=1000000", NULL};
  assert_int_equal(test_load(&c, test_base_case, big), 0);
  assert_int_equal(sph_fields_alloc(&c, 21, 21, fields, "", &w), SPH_EINVAL);
  assert_non_null(strstr(sph_error_message(), "the particle lattice 21x21 of 441 particles does not contain the field "
                                              "grid 21 x 1000000 of [fields] ("));
  assert_null(w);
  /* no [fields] grid: no writer */
  assert_int_equal(test_load(&c, test_base_case, NULL), 0);
  assert_int_equal(sph_fields_alloc(&c, 21, 21, fields, "", &w), SPH_EINVAL);
  assert_non_null(strstr(sph_error_message(), "a field file needs a [fields] grid"));
}

int main(void)
{
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_swing_forms), cmocka_unit_test(test_exact_case),
      cmocka_unit_test(test_select),      cmocka_unit_test(test_refusal),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
