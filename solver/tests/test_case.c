/* Case files: every kind of bad input is rejected with a message naming the place. */
#include "test_util.h"
#include "sph_correct.h"
#include "sph_freefem.h"

#include <math.h>

static void expect_error(const char *text, const char *const *set, const char *fragment)
{
  sph_case c;
  int rc = test_load(&c, text, set);
  if (rc == 0 || !strstr(sph_error_message(), fragment))
    fail_msg("expected an error containing '%s', got %d '%s'", fragment, rc, sph_error_message());
}

static void test_valid_and_overrides(void **state)
{
  (void)state;
  sph_case c;
  const char *set[] = {"material.mu = 2.5", "sph.kernel=standard", "sph.particles=441,1681", NULL};
  assert_int_equal(test_load(&c, test_base_case, set), 0);
  assert_true(c.mu == 2.5 && c.k == 68.0 && c.kernel == SPH_KERNEL_STANDARD);
  assert_int_equal(c.n_particles, 2);
  assert_int_equal(c.particles[1], 1681);
  assert_true(c.clamped[SPH_EDGE_BOTTOM] && !c.clamped[SPH_EDGE_TOP]);
  assert_true(c.kh == 1.3 && c.cfl == 0.2 && c.hourglass == SPH_HG_FORCE && isinf(c.eta));
  int nx, ny;
  assert_int_equal(sph_case_grid(&c, 1681, &nx, &ny), 0);
  assert_true(nx == 41 && ny == 41);
}

static void test_rectangle_grid(void **state)
{
  (void)state;
  sph_case c;
  const char *set[] = {"geometry.W=2", "geometry.H=0.5", "sph.particles=85", "probes.displacement=2,0.5",
                       "geometry.clamped=left, top", NULL};
  assert_int_equal(test_load(&c, test_base_case, set), 0);
  int nx, ny;
  /* 85 = 17 x 5 with dx = 2/16 = 0.5/4 */
  assert_int_equal(sph_case_grid(&c, 85, &nx, &ny), 0);
  assert_true(nx == 17 && ny == 5);
  assert_int_equal(sph_case_grid(&c, 45, &nx, &ny), SPH_EINVAL);
  assert_true(c.clamped[SPH_EDGE_LEFT] && c.clamped[SPH_EDGE_TOP] && !c.clamped[SPH_EDGE_BOTTOM]);
}

static void test_errors(void **state)
{
  (void)state;
  { const char *s[] = {"material.mu=0", NULL}; expect_error(test_base_case, s, "[material] mu = 0: must lie in (0"); }
  { const char *s[] = {"material.k=-3", NULL}; expect_error(test_base_case, s, "[material] k"); }
  { const char *s[] = {"time.cfl=1.5", NULL}; expect_error(test_base_case, s, "[time] cfl"); }
  { const char *s[] = {"time.cfl=0", NULL}; expect_error(test_base_case, s, "[time] cfl"); }
  { const char *s[] = {"probes.stress=1.5,0.5", NULL}; expect_error(test_base_case, s, "outside the body"); }
  { const char *s[] = {"sph.particles=3", NULL}; expect_error(test_base_case, s, "particles"); }
  { const char *s[] = {"sph.particles=442", NULL}; expect_error(test_base_case, s, "do not form a grid"); }
  { const char *s[] = {"sph.kernel=fancy", NULL}; expect_error(test_base_case, s, "expected one of"); }
  { const char *s[] = {"sph.bogus=1", NULL}; expect_error(test_base_case, s, "unknown key 'bogus' in section [sph]"); }
  { const char *s[] = {"initial.vx=0.5*Z", NULL}; expect_error(test_base_case, s, "only the variables X and Y"); }
  { const char *s[] = {"initial.vx=0.5*(Y", NULL}; expect_error(test_base_case, s, "not a valid expression"); }
  { const char *s[] = {"time.end=5.01", NULL}; expect_error(test_base_case, s, "whole number of output intervals"); }
  { const char *s[] = {"nodot=1", NULL}; expect_error(test_base_case, s, "expected section.key=value"); }
  /* a wrong key in the file is reported with its line number */
  char text[2048];
  snprintf(text, sizeof text, "%s[fem]\nmeshes = 10\nschem = euler\n", test_base_case);
  int line = 1;
  for (const char *p = text; *p; p++)
    line += *p == '\n';
  char want[64];
  snprintf(want, sizeof want, ":%d: unknown key 'schem'", line - 1);
  expect_error(text, NULL, want);
  snprintf(text, sizeof text, "%s[thresholds]\ne_u.441 = 0.06\ne_x = 1\n", test_base_case);
  expect_error(text, NULL, "[thresholds] unknown key 'e_x'");
  snprintf(text, sizeof text, "%s[weird]\na = 1\n", test_base_case);
  expect_error(text, NULL, "unknown section [weird]");
  /* a required key missing */
  const char *nomu = "[case]\nname=x\n[geometry]\nW=1\nH=1\nclamped=none\n[material]\nmodel=neo-hooke\nrho0=1\nk=1\n"
                     "[initial]\nvx=0\nvy=0\n[time]\nend=1\noutput=0.1\n[probes]\ndisplacement=1,1\nstress=0,0\n"
                     "[sph]\nparticles=441\n";
  expect_error(nomu, NULL, "missing required key 'mu' in section [material]");
  /* unreadable file */
  sph_case c;
  assert_int_equal(sph_case_load(&c, "/nonexistent/case.ini", 0, NULL), SPH_EIO);
  assert_non_null(strstr(sph_error_message(), "/nonexistent/case.ini"));
}

/* the FreeFEM include of c (free it) */
static char *freefem_text(const sph_case *c)
{
  char *buf = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&buf, &len);
  assert_non_null(f);
  assert_int_equal(sph_case_write_freefem(c, f), 0);
  fclose(f);
  return buf;
}

static void test_freefem_export(void **state)
{
  (void)state;
  sph_case c;
  const char *set[] = {"initial.vx=Y/2 + 3", "initial.uy=1e-3*X^2", NULL};
  assert_int_equal(test_load(&c, test_base_case, set), 0);
  char *buf = freefem_text(&c);
  /* integer literals become reals: FreeFEM's 1/2 is 0 */
  assert_non_null(strstr(buf, "macro initVx(X, Y) "));
  assert_null(strstr(buf, "/2)"));
  assert_non_null(strstr(buf, "/2.)"));
  assert_non_null(strstr(buf, "1e-3") ? strstr(buf, "1e-3") : strstr(buf, "0.001"));
  assert_non_null(strstr(buf, "clampBottom = 1"));
  assert_non_null(strstr(buf, "eta = 0;"));
  free(buf);
}

/* The harness's part of the schema: thresholds, the window, expected failures, the ladder, and
 * which keys were given (the suites depend on it); the kernel index is the solver's enum. */
static void test_harness_keys(void **state)
{
  (void)state;
  sph_case c;
  char text[4096];
  snprintf(text, sizeof text,
           "%s[fem]\nsteps = 400\n[thresholds]\ne_u.441 = 0.06\ne_u.1681 = 0.03\ne_sigma = 0.25\nbalance = 1e-5\n"
           "window = 3.5\nexpect_fail = standard, corrected-fd\n[ladder]\nparticles = 441, 1681\n"
           "meshes = 10, 20\nsteps = 400, 800\ngrading = --grading 2\nexpected = eu_l2=2, es_max=1.5\nfit_from = 1681\n",
           test_base_case);
  assert_int_equal(test_load(&c, text, NULL), 0);
  assert_true(sph_case_threshold(&c, "e_u", 441) == 0.06 && sph_case_threshold(&c, "e_u", 1681) == 0.03);
  assert_true(isnan(sph_case_threshold(&c, "e_u", 6561)));                     /* no generic bound */
  assert_true(sph_case_threshold(&c, "e_sigma", 1681) == 0.25);              /* the generic bound */
  assert_true(isnan(sph_case_threshold(&c, "drift", 441)));
  assert_true(c.window == 3.5 && c.n_thresholds == 4);
  assert_true(sph_case_expect_fail(&c, "standard") && sph_case_expect_fail(&c, "corrected-fd"));
  assert_false(sph_case_expect_fail(&c, "corrected"));
  assert_true(c.n_ladder_particles == 2 && c.ladder_particles[1] == 1681 && c.n_ladder_long == 0);
  assert_true(c.n_ladder_meshes == 2 && c.ladder_steps[1] == 800 && c.ladder_fit_from == 1681);
  assert_string_equal(c.ladder_kernels, "corrected"); /* the default */
  assert_true(sph_case_given(&c, "fem", "steps") && !sph_case_given(&c, "fem", "meshes"));
  assert_true(!sph_case_given(&c, "fem", "paper_mesh") && sph_case_given(&c, "ladder", "expected"));
  assert_false(c.free_body);
  assert_string_equal(c.period_component, "none"); /* no oscillation rows unless asked for */
  const char *per[] = {"period.component=uy", "thresholds.amp_decay=0.01", NULL};
  assert_int_equal(test_load(&c, test_base_case, per), 0);
  assert_string_equal(c.period_component, "uy");
  assert_true(sph_case_threshold(&c, "amp_decay", 1111) == 0.01);
  const char *std[] = {"sph.kernel=standard", NULL}, *fd[] = {"sph.kernel=corrected-fd", NULL};
  assert_int_equal(test_load(&c, test_base_case, std), 0);
  assert_int_equal(c.kernel, SPH_KERNEL_STANDARD);
  assert_true(isnan(c.window));
  assert_int_equal(test_load(&c, test_base_case, fd), 0);
  assert_int_equal(c.kernel, SPH_KERNEL_CORRECTED_FD);
  const char *none[] = {"geometry.clamped=none", NULL};
  assert_int_equal(test_load(&c, test_base_case, none), 0);
  assert_true(c.free_body);
  static const char *const bad[][2] = {
      {"[thresholds]\ne_u = 0.1\ne_u = 0.2\n", "e_u set twice"},
      {"[thresholds]\nwindow = -1\n", "window = '-1': expected a positive time"},
      {"[thresholds]\nwindow = 0\n", "window = '0': expected a positive time"},
      {"[thresholds]\nwindow = 1\nwindow = 2\n", "window set twice"},
      {"[thresholds]\ne_u.abc = 0.1\n", "unknown key 'e_u.abc'"},
      {"[thresholds]\nbalance = lots\n", "balance = 'lots': expected a positive number"},
      {"[thresholds]\nexpect_fail = fancy\n", "'fancy' is not one of"},
      {"[ladder]\nexpected = eu_l2 2\n", "is not metric=order"},
      {"[ladder]\nparticles = 441, x\n", "[ladder] particles: 'x' is not an integer"},
      {"[period]\ncomponent = uz\n", "[period] component = 'uz': expected one of none|ux|uy"},
      {"[period]\ntheory = timoshenko\n", "expected one of none|euler-bernoulli"},
      {"[thresholds]\nperiod.1111 = -0.01\n", "period.1111 = '-0.01': expected a positive number"},
  };
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    snprintf(text, sizeof text, "%s%s", test_base_case, bad[i][0]);
    expect_error(text, NULL, bad[i][1]);
  }
  const char *badnames[] = {"case.name=two words", "case.name=it's", "case.name=a,b", "case.name=a/b",
                            "case.name=a\"b", "case.name=-a", "case.name=..", "case.name=a;b"};
  for (size_t i = 0; i < sizeof badnames / sizeof badnames[0]; i++) {
    const char *set[] = {badnames[i], NULL};
    expect_error(test_base_case, set, "a case name is one word of letters, digits and . _ + -");
  }
}

/* Input that libmatheval, inih or strtod would take silently for something else is rejected. */
static void test_hostile_values(void **state)
{
  (void)state;
  { const char *s[] = {"initial.vx=0.5*Y\xc2\xb2", NULL}; expect_error(test_base_case, s, "character 6 (byte 0xc2) is not part"); }
  { const char *s[] = {"initial.vx=0.5*Y@", NULL}; expect_error(test_base_case, s, "character 6 (byte 0x40)"); }
  { const char *s[] = {"initial.vy=X'", NULL}; expect_error(test_base_case, s, "is not part of an expression"); }
  { const char *s[] = {"material.rho0=inf", NULL}; expect_error(test_base_case, s, "not a finite number"); }
  { const char *s[] = {"material.mu=inf", NULL}; expect_error(test_base_case, s, "not a finite number"); }
  { const char *s[] = {"time.end=inf", NULL}; expect_error(test_base_case, s, "not a finite number"); }
  { const char *s[] = {"time.output=nan", NULL}; expect_error(test_base_case, s, "not a number"); }
  { const char *s[] = {"time.end=4294967296", NULL}; expect_error(test_base_case, s, "more than 1e+07"); }
  { const char *s[] = {"material.k=1e999", NULL}; expect_error(test_base_case, s, "not a number"); }
  const char *eta[] = {"material.eta=inf", NULL}; /* no viscosity: the one key where inf is meaningful */
  sph_case c;
  assert_int_equal(test_load(&c, test_base_case, eta), 0);
  assert_true(isinf(c.eta));
  /* a line longer than inih's buffer: an error with its line, unless it is a comment (skipped whole) */
  char text[4096], pad[400];
  memset(pad, 'x', sizeof pad - 1);
  pad[sizeof pad - 1] = '\0';
  snprintf(text, sizeof text, "; %s mu = 9\n%s[fem]\nschem = 1\n", pad, test_base_case);
  int line = 1;
  for (const char *p = text; *p; p++)
    line += *p == '\n';
  char want[64];
  snprintf(want, sizeof want, ":%d: unknown key 'schem'", line - 1); /* line numbers stay right */
  expect_error(text, NULL, want);
  snprintf(text, sizeof text, "; %s mu = 9\n%s", pad, test_base_case);
  assert_int_equal(test_load(&c, text, NULL), 0);
  assert_true(c.mu == 1.25); /* not the 9 in the comment's tail */
  snprintf(text, sizeof text, "%s[sph]\ndescription_of_nothing = %s\n", test_base_case, pad);
  expect_error(text, NULL, "line longer than");
}

/* Every committed case file is valid. */
static void test_committed_cases(void **state)
{
  (void)state;
  char list[] = SPH_TEST_CASE_FILES;
  int n = 0, want = 1;
  for (const char *q = list; *q; q++)
    want += *q == '|';
  /* split by hand: the parser's own list keys use strtok, which a strtok loop here would share */
  for (char *p = list; p; n++) {
    char *bar = strchr(p, '|');
    sph_case *c;
    if (bar)
      *bar = '\0';
    if (sph_case_read(p, &c))
      fail_msg("%s", sph_error_message());
    sph_case_free(c);
    p = bar ? bar + 1 : NULL;
  }
  assert_int_equal(n, want);
  assert_true(n >= 9);
}

/* [fields]: the grid, the output stride and the map times, each bad value refused with its place. */
static void test_fields_keys(void **state)
{
  (void)state;
  sph_case c;
  assert_int_equal(test_load(&c, test_base_case, NULL), 0);
  assert_true(c.fields_nx == 0 && c.fields_ny == 0 && c.fields_every == 1 && c.n_fields_maps == 0);
  char text[4096];
  snprintf(text, sizeof text, "%s[fields]\nnx = 21\nny = 11\nevery = 2\nmaps = 0, 0.1 3.5,5\n", test_base_case);
  assert_int_equal(test_load(&c, text, NULL), 0);
  assert_true(c.fields_nx == 21 && c.fields_ny == 11 && c.fields_every == 2 && c.n_fields_maps == 4);
  assert_true(c.fields_maps[0] == 0 && c.fields_maps[1] == 0.1 && c.fields_maps[2] == 3.5 && c.fields_maps[3] == 5);
  char *buf = freefem_text(&c);
  assert_non_null(strstr(buf, "int fieldNX = 21;  int fieldNY = 11;  int fieldEvery = 2;"));
  free(buf);
  /* the run's metadata: the [fields] lines when there is a grid, none without */
  size_t len = 0;
  FILE *f = open_memstream(&buf, &len);
  sph_case_print(&c, f);
  fclose(f);
  assert_non_null(
      strstr(buf, "# fields_grid: 21 x 11\n# fields_every: 2\n# fields_maps: 0, 0.10000000000000001, 3.5, 5\n"));
  free(buf);
  sph_case plain;
  assert_int_equal(test_load(&plain, test_base_case, NULL), 0);
  f = open_memstream(&buf, &len);
  sph_case_print(&plain, f);
  fclose(f);
  assert_null(strstr(buf, "fields"));
  free(buf);
  /* 0.15 = 3 dt_out is an output time but not a field time with every = 2; the message names the line */
  int line = 1;
  for (const char *p = test_base_case; *p; p++)
    line += *p == '\n';
  snprintf(text, sizeof text, "%s[fields]\nnx = 21\nny = 21\nevery = 2\nmaps = 0.1, 0.15\n", test_base_case);
  char want[128];
  snprintf(want, sizeof want, ":%d: [fields] maps: 0.15 is not a field time", line + 4);
  expect_error(text, NULL, want);
  static const char *const bad[][4] = {
      {"fields.nx=1", "fields.ny=5", NULL, "[fields] nx = 1, ny = 5: both 0 (no field comparison) or both >= 2"},
      {"fields.nx=5", NULL, NULL, "[fields] nx = 5, ny = 0: both 0"},
      {"fields.ny=5", NULL, NULL, "[fields] nx = 0, ny = 5: both 0"},
      {"fields.nx=-2", NULL, NULL, "[fields] nx = '-2': expected an integer in [0, inf]"},
      {"fields.nx=21x", NULL, NULL, "[fields] nx = '21x': expected an integer"},
      {"fields.every=0", NULL, NULL, "[fields] every = '0': expected an integer in [1, inf]"},
      {"fields.maps=1", NULL, NULL, "[fields] maps given without a field grid"},
      {"fields.nx=3", "fields.ny=3", "fields.maps=0.125", "[fields] maps: 0.125 is not a field time"},
      {"fields.nx=3", "fields.ny=3", "fields.maps=5.07", "[fields] maps: 5.07 is not a field time"},
      {"fields.nx=3", "fields.ny=3", "fields.maps=-0.05", "'-0.05' is not a number in [0"},
      {"fields.nx=3", "fields.ny=3", "fields.maps=-0.05", "[fields] maps: '-0.05' is not a number in [0, inf]"},
      {"fields.nx=3", "fields.ny=3", "fields.maps=1, x", "[fields] maps: 'x' is not a number"},
      {"fields.nx=3", "fields.ny=3", "fields.maps=inf", "[fields] maps: 'inf' is not a number"},
      {"fields.nx=3", "fields.ny=3", "fields.maps=nan", "[fields] maps: 'nan' is not a number"},
      {"fields.nx=3", "fields.ny=3", "fields.maps=0 1 2 3 4 5 0 1 2 3 4 5 0 1 2 3 4", "(at most 16 values)"},
  };
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    const char *set[] = {bad[i][0], bad[i][1], bad[i][2], NULL};
    expect_error(test_base_case, set, bad[i][3]);
  }
  /* a map time within 1e-9 relative of a field time is one; further off it is not */
  const char *near[] = {"fields.nx=3", "fields.ny=3", "fields.maps=0.1000000000001", NULL};
  assert_int_equal(test_load(&c, test_base_case, near), 0);
  const char *off[] = {"fields.nx=3", "fields.ny=3", "fields.maps=0.100001", NULL};
  expect_error(test_base_case, off, "is not a field time");
}

static void test_expressions(void **state)
{
  (void)state;
  sph_expr *e = sph_expr_alloc("0.5*Y + sin(X)");
  assert_non_null(e);
  assert_true(fabs(sph_expr_eval(e, 0.3, 0.8) - (0.4 + sin(0.3))) < 1e-15);
  sph_expr_free(e);
}

int main(void)
{
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_valid_and_overrides), cmocka_unit_test(test_rectangle_grid),
      cmocka_unit_test(test_errors),              cmocka_unit_test(test_freefem_export),
      cmocka_unit_test(test_expressions),         cmocka_unit_test(test_harness_keys),
      cmocka_unit_test(test_committed_cases),     cmocka_unit_test(test_hostile_values),
      cmocka_unit_test(test_fields_keys),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
