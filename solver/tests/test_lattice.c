/* The lattice path of the referential form (sph_stencil.h), and the rate and updated forms' hourglass
 * force by the stencil, against the general CSR path: the same series on every output column, the
 * stencil equal to the operator's interior rows. */
#include "test_util.h"

#include <math.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "sph_kernel.h"
#include "sph_stencil.h"

static double col(const sph_series *s, int row, int c) { return s->rows[(size_t)row * SPH_NCOL + c]; }

/* the model of the case file at path with the overrides set (NULL-terminated) and the operator op, its
 * case in *c and its lattice in *nx, *ny */
static sph_model *model(const char *path, const char *const *set, const char *op, sph_case *c, int *nx, int *ny)
{
  const char *all[16];
  int n = 0;
  for (; set[n]; n++)
    all[n] = set[n];
  all[n++] = op;
  all[n] = NULL;
  if (sph_case_load(c, path, n, (char *const *)all))
    fail_msg("%s: %s", path, sph_error_message());
  assert_int_equal(sph_case_grid(c, c->particles[0], nx, ny), 0);
  sph_physics p;
  assert_int_equal(sph_run_physics(c, &p), 0);
  sph_model *m = sph_model_alloc(&p, *nx, *ny);
  assert_non_null(m);
  return m;
}

/* the case file path, its overrides and the operator (expect_stencil < 0: a form whose data is not the
 * referential form's) */
static void run(const char *path, const char *const *set, const char *op, int expect_stencil, sph_series *s)
{
  sph_case c;
  int nx, ny;
  sph_model *m = model(path, set, op, &c, &nx, &ny);
  /* the path taken: the model's form data is the stencil exactly when the lattice path runs */
  if (expect_stencil >= 0)
    assert_int_equal(m->form_data != NULL, expect_stencil);
  sph_model_free(m);
  const sph_run_opts o = {0};
  if (sph_run(&c, nx, ny, &o, s))
    fail_msg("%s: %s", path, sph_error_message());
}

/* max over columns of max_t |a - b| / max_t |b|, every column of the run's series */
static double series_difference(const sph_series *a, const sph_series *b, int *worst)
{
  assert_int_equal(a->nrows, b->nrows);
  assert_int_equal(a->ncol, b->ncol);
  double d = 0.0;
  *worst = 0;
  for (int j = 0; j < a->ncol; j++) {
    double scale = 0.0, diff = 0.0;
    for (int i = 0; i < a->nrows; i++) {
      scale = fmax(scale, fabs(col(b, i, j)));
      diff = fmax(diff, fabs(col(a, i, j) - col(b, i, j)));
    }
    const double r = scale > 0.0 ? diff / scale : diff;
    if (r > d)
      d = r, *worst = j;
  }
  return d;
}

/* sph.operator = auto against general; current: the rate or updated form, whose hourglass force alone
 * takes the stencil (sph_force_hourglass_lattice: the same sums in the same order) */
static void compare_paths(const char *what, const char *path, const char *const *set, int current)
{
  sph_series fast, general;
  run(path, set, "sph.operator=auto", current ? -1 : 1, &fast);
  run(path, set, "sph.operator=general", current ? -1 : 0, &general);
  if (current) { /* every right-hand side by the stencil, none on the general path */
    assert_true(fast.timers.rhs_calls > 0);
    assert_true(fast.timers.hg_stencil_calls == fast.timers.rhs_calls);
    assert_true(general.timers.hg_stencil_calls == 0);
  }
  int worst;
  const double d = series_difference(&fast, &general, &worst);
  print_message("%-46s %d rows: max relative difference %.3e%s%s\n", what, fast.nrows, d, d > 0 ? ", column " : "",
                d > 0 ? sph_col_names[worst] : "");
  /* The stencil is the operator's interior row bit for bit (test_stencil_rows) and every sum runs
   * in the general path's order, so the series are equal; 1e-12 of each column's largest value
   * would still admit a reordered sum (a few ulp per step, amplified by at most k / |sigma| ~ 1e3
   * in the stress columns), no difference of the method. */
  assert_true(d <= 1e-12);
  sph_series_free(&fast);
  sph_series_free(&general);
}

static void compare(const char *what, const char *path, const char *const *set)
{
  compare_paths(what, path, set, 0);
}

static const char *case_file(const char *text)
{
  static char path[64];
  snprintf(path, sizeof path, "%s", test_write_file(text));
  return path;
}

static void test_swing(void **state)
{
  (void)state;
  const char *path = case_file(test_base_case);
  const char *force[] = {"time.end=0.5", "sph.hourglass=force", NULL};
  const char *off[] = {"time.end=0.5", "sph.hourglass=off", NULL};
  const char *maxwell[] = {"time.end=0.5", "material.model=maxwell", "material.eta=0.2", NULL};
  const char *maxwell_off[] = {"time.end=0.5", "material.model=maxwell", "material.eta=0.2", "sph.hourglass=off", NULL};
  const char *standard[] = {"time.end=0.5", "sph.kernel=standard", NULL};
  /* kh = 1.5: lattice points at exactly 2h = 3 dx, in or out of each row's cells by rounding; the
   * operator decides by the lattice offsets, so the rows stay one stencil */
  const char *wide[] = {"time.end=0.5", "sph.kh=1.5", NULL};
  /* the other kernel functions: the stencil of their support (the quintic's 3h: 44 offsets) */
  const char *wc2[] = {"time.end=0.5", "sph.kernel_function=wendland-c2", NULL};
  const char *quintic[] = {"time.end=0.5", "sph.kernel_function=quintic", NULL};
  compare("swing 441, neo-Hooke, hourglass force", path, force);
  compare("swing 441, neo-Hooke, hourglass off", path, off);
  compare("swing 441, Maxwell eta = 0.2, hourglass force", path, maxwell);
  compare("swing 441, Maxwell eta = 0.2, hourglass off", path, maxwell_off);
  compare("swing 441, standard kernel", path, standard);
  compare("swing 441, kh = 1.5", path, wide);
  compare("swing 441, Wendland C2", path, wc2);
  compare("swing 441, quintic spline", path, quintic);
  /* 81 x 81: stencil spans of 71 and 75 particles, longer than one sweep block (SPH_STENCIL_BLOCK) and
   * not a multiple of it */
  const char *large[] = {"time.end=0.1", "sph.particles=6561", NULL};
  compare("swing 6561, neo-Hooke, hourglass force", path, large);
  unlink(path);
}

static void test_mms(void **state)
{
  (void)state;
  const char *path = SPH_TEST_CASES_DIR "/mms.ini";
  const char *force[] = {"time.end=0.2", "sph.particles=441", NULL};
  const char *off[] = {"time.end=0.2", "sph.particles=441", "sph.hourglass=off", NULL};
  compare("mms 441, hourglass force", path, force);
  compare("mms 441, hourglass off", path, off);
}

static void test_rectangle(void **state)
{
  (void)state;
  const char *path = case_file(test_base_case);
  /* a 2 x 1 rectangle clamped on the left, pulled sideways: rows of unequal length, dy != dx */
  const char *base[] = {"geometry.W=2", "geometry.clamped=left", "initial.vx=0", "initial.vy=0.3*X", "time.end=0.5",
                        "sph.particles=496", "probes.displacement=2,1", "probes.stress=1,0.5", NULL};
  compare("rectangle 2 x 1 clamped left, neo-Hooke", path, base);
  const char *off[] = {"geometry.W=2", "geometry.clamped=left", "initial.vx=0", "initial.vy=0.3*X", "time.end=0.5",
                       "sph.particles=496", "probes.displacement=2,1", "probes.stress=1,0.5", "sph.hourglass=off",
                       NULL};
  compare("rectangle, hourglass off", path, off);
  const char *mx[] = {"geometry.W=2", "geometry.clamped=left", "initial.vx=0", "initial.vy=0.3*X", "time.end=0.5",
                      "sph.particles=496", "probes.displacement=2,1", "probes.stress=1,0.5",
                      "material.model=maxwell", "material.eta=0.2", "sph.clamp_layers=1", NULL};
  compare("rectangle, Maxwell, one clamp layer", path, mx);
  unlink(path);
}

/* where the lattice path does not apply the general path runs: the penalty, the collocation force */
/* Two threads against one on the lattice path above SPH_OMP_MIN particles, where the RK3 step runs in one
 * parallel region (sph_rk3_split.team): every update is element-wise on the thread that computed it, so
 * the series are equal bit for bit but for dW_hg/dt, the sum of the threads' two partial sums instead of
 * one running sum: Whg and E (which contains it) within 1e-12 of their largest value (2304 terms of
 * one sign or both, a few hundred ulp at most, integrated over the steps). */
static void test_threads(void **state)
{
  (void)state;
#ifdef _OPENMP
  const char *path = case_file(test_base_case);
  const char *set[] = {"time.end=0.05", "time.output=0.01", "sph.particles=2304", NULL};
  sph_series one, two;
  const int threads = test_set_threads(1);
  run(path, set, "sph.operator=auto", 1, &one);
  test_set_threads(2);
  run(path, set, "sph.operator=auto", 1, &two);
  test_set_threads(threads);
  assert_int_equal(one.nrows, two.nrows);
  assert_true(one.nrows > 1);
  for (int j = 0; j < one.ncol; j++) {
    const int with_whg = !strcmp(sph_col_names[j], "Whg") || !strcmp(sph_col_names[j], "E");
    double scale = 0.0, diff = 0.0;
    for (int i = 0; i < one.nrows; i++) {
      scale = fmax(scale, fabs(col(&one, i, j)));
      diff = fmax(diff, fabs(col(&one, i, j) - col(&two, i, j)));
    }
    if (with_whg)
      assert_true(diff <= 1e-12 * scale);
    else if (diff != 0.0)
      fail_msg("column %s: two threads differ from one by %g", sph_col_names[j], diff);
  }
  sph_series_free(&one);
  sph_series_free(&two);
  unlink(path);
#else
  skip();
#endif
}

/* The rate and updated forms: the hourglass scalars and force by the stencil, the rest on the current
 * lists, against the hourglass on the reference lists; the release (sph_stencil_release) drops the stencil
 * rows' reference rows but those a band reads (a band of 2h stays in the edge rows, one of 0.4 of the side
 * reaches into the stencil rows, whose kept reference rows its F and stress then read). Two threads above
 * SPH_OMP_MIN split the sweeps by lattice rows (sph_parallel_static) and the force by particles: each side's
 * series on two threads too. */
static void test_current_forms(void **state)
{
  (void)state;
  const char *path = case_file(test_base_case);
  const char *rate[] = {"time.end=0.5", "sph.deformation=rate", NULL};
  const char *rate_exp[] = {"time.end=0.3", "sph.deformation=rate", "sph.rate_update=exp", NULL};
  const char *step[] = {"time.end=0.5", "sph.deformation=rate", "sph.rate_kernels=step", "sph.smoothing=volume", NULL};
  const char *band[] = {"time.end=0.5", "sph.deformation=rate", "sph.smoothing=volume", "sph.referential_band=2", NULL};
  const char *wide[] = {"time.end=0.5", "sph.deformation=rate", "sph.smoothing=volume", "sph.referential_band=0.4",
                        "sph.referential_band_unit=length", NULL};
  const char *colloc[] = {"time.end=0.3", "sph.deformation=rate", "sph.force=collocation", NULL};
  const char *maxwell[] = {"time.end=0.3", "sph.deformation=rate", "material.model=maxwell", "material.eta=0.2", NULL};
  const char *updated[] = {"time.end=0.5", "sph.deformation=updated", "sph.update_stretch=0.01", NULL};
  const char *large[] = {"time.end=0.05", "sph.particles=2304", "sph.deformation=rate", NULL};
  compare_paths("rate 441, hourglass force", path, rate, 1);
  compare_paths("rate-exp 441", path, rate_exp, 1);
  compare_paths("rate 441, kernels once a step, volume", path, step, 1);
  compare_paths("rate 441, volume, referential band 2h", path, band, 1);
  compare_paths("rate 441, volume, referential band 0.4 of the side", path, wide, 1);
  compare_paths("rate 441, collocation force", path, colloc, 1);
  compare_paths("rate 441, Maxwell eta = 0.2", path, maxwell, 1);
  compare_paths("updated 441, update_stretch 0.01", path, updated, 1);
  compare_paths("rate 2304", path, large, 1);
#ifdef _OPENMP
  const int threads = test_set_threads(2);
  compare_paths("rate 2304, two threads", path, large, 1);
  test_set_threads(threads);
#endif
  unlink(path);
}

static void test_general_only(void **state)
{
  (void)state;
  const char *path = case_file(test_base_case);
  const char *pen[] = {"time.end=0.05", "sph.hourglass=penalty", NULL};
  const char *col[] = {"time.end=0.05", "sph.force=collocation", NULL};
  sph_series s;
  run(path, pen, "sph.operator=auto", 0, &s);
  sph_series_free(&s);
  run(path, col, "sph.operator=auto", 0, &s);
  sph_series_free(&s);
  unlink(path);
}

/* model(), released as a run releases it (sph_stencil_release) */
static sph_model *band_model(const char *path, const char *const *set, const char *op)
{
  sph_case c;
  int nx, ny;
  sph_model *m = model(path, set, op, &c, &nx, &ny);
  assert_int_equal(m->p.form->release(m), SPH_OK);
  return m;
}

/* The band columns (sph_stencil.band[1], fband[1], hband[1]) against the general path: they serve every
 * particle of the side columns of their boxes, only the corner blocks left to the rows, and one right-hand
 * side of the lattice path (F, the hourglass pairs and the force, the band columns' particles by their
 * columns' stencils) at a displaced state equals the general CSR path's. */
static void test_band_columns(void **state)
{
  (void)state;
  const char *path = case_file(test_base_case);
  /* the cubic spline (reach 2: 5 side columns of the force a side) and the quintic (reach 4: 9); 81 x 81,
   * the force's band columns 71 rows long, more than one block of SPH_STENCIL_ROWS */
  const char *cubic[] = {NULL};
  const char *quintic[] = {"sph.kernel_function=quintic", NULL};
  const char *large[] = {"sph.particles=6561", NULL};
  const char *const *sets[3] = {cubic, quintic, large};
  const char *names[3] = {"cubic", "quintic", "cubic"};
  for (int t = 0; t < 3; t++) {
    sph_model *fast = band_model(path, sets[t], "sph.operator=auto");
    sph_model *general = band_model(path, sets[t], "sph.operator=general");
    const sph_stencil *st = fast->ref->stencil;
    assert_non_null(st);
    assert_null(general->form_data);
    const int nx = fast->lat->nx, ny = fast->lat->ny;
    int rows[3], cols[3];
    sph_stencil_band_count(st, 0, rows);
    sph_stencil_band_count(st, 1, cols);
    for (int kind = 0; kind < 3; kind++) {
      const int *lo, *hi;
      sph_stencil_box(st, kind, &lo, &hi);
      const int inner = (hi[0] - lo[0] + 1) * (hi[1] - lo[1] + 1);
      int csr = 0; /* the particles the sweep leaves to their rows */
      for (int j = 0; j < ny; j++) {
        const sph_stencil_span *sp, *end;
        for (sp = sph_stencil_spans(st, kind, j, &end); sp < end; sp++)
          csr += sp->by ? 0 : sp->i1 - sp->i0;
      }
      print_message("%d x %d, %s, sweep %d: stencil %d, band rows %d, band columns %d, rows %d\n", nx, ny,
                    names[t], kind, inner, rows[kind], cols[kind], csr);
      /* every side column of the box is one row along it (the lattice's rows are functions of the
       * lattice offsets), so the bands take all but the four corner blocks */
      assert_int_equal(cols[kind], 2 * lo[0] * (hi[1] - lo[1] + 1));
      assert_int_equal(rows[kind], 2 * lo[1] * (hi[0] - lo[0] + 1));
      assert_int_equal(csr, 4 * lo[0] * lo[1]);
      assert_int_equal(inner + rows[kind] + cols[kind] + csr, nx * ny);
    }
    /* a displaced, moving state: u of 1 % of dx, v of order 1 */
    const int nb = fast->nb;
    const size_t ns = sph_model_state_size(fast);
    assert_int_equal(ns, sph_model_state_size(general));
    double *y = malloc(ns * sizeof *y), *da = malloc(ns * sizeof *da), *db = malloc(ns * sizeof *db);
    assert_true(y && da && db);
    sph_model_init_state(fast, y);
    for (int a = 0; a < nb; a++)
      for (int d = 0; d < 2; d++) {
        y[2 * a + d] = fast->lat->fixed[a] ? 0.0 : 0.01 * fast->lat->dx * sin(1.7 * a + 2.3 * d);
        y[2 * nb + 2 * a + d] = fast->lat->fixed[a] ? 0.0 : cos(0.9 * a + 1.1 * d);
      }
    assert_int_equal(sph_model_rhs(0.0, y, da, fast), SPH_OK);
    assert_int_equal(sph_model_rhs(0.0, y, db, general), SPH_OK);
    assert_true(fast->timers.lattice_calls == 1 && general->timers.lattice_calls == 0);
    double scale = 0.0, diff = 0.0;
    for (size_t i = 2 * (size_t)nb; i < 4 * (size_t)nb; i++) /* the accelerations */
      scale = fmax(scale, fabs(db[i])), diff = fmax(diff, fabs(da[i] - db[i]));
    for (size_t i = 0; i < 2 * (size_t)nb; i++)
      assert_true(da[i] == db[i]); /* du/dt = v */
    print_message("  accelerations: max |lattice - general| %.3e of %.3e, dW_hg/dt %.17g, %.17g\n", diff, scale,
                  da[fast->whg_index], db[general->whg_index]);
    /* The same terms in the same order (sph_force.h, sph_hourglass.h), so equal bit for bit; 1e-13 of the
     * largest acceleration would still admit a reordered sum of the ~20-44 terms (a few ulp), while one
     * wrong entry, offset or S of a band column changes its particles' accelerations by O(1) of a term. */
    assert_true(diff <= 1e-13 * scale);
    assert_true(fabs(da[fast->whg_index] - db[general->whg_index]) <= 1e-13 * fabs(db[general->whg_index]));
    free(y), free(da), free(db);
    sph_model_free(fast);
    sph_model_free(general);
  }
  unlink(path);
}

/* The stencil against the reference operator: every stencil row has the stencil's neighbours and
 * entries bit for bit (the operator is built from the lattice offsets), on a square and a rectangle. */
static void test_stencil_rows(void **state)
{
  (void)state;
  const int no_clamp[4] = {0, 0, 0, 0}, left[4] = {0, 0, 0, 1};
  const int dims[2][2] = {{31, 31}, {41, 17}};
  for (int t = 0; t < 2; t++) {
    const int nx = dims[t][0], ny = dims[t][1];
    sph_lattice *l = sph_lattice_alloc(t ? 2.5 : 1.0, 1.0, nx, ny, t ? left : no_clamp, t);
    assert_non_null(l);
    const double h = 1.3 * l->dx;
    sph_operator *op = sph_operator_reference_alloc(l, SPH_KERNEL_CORRECTED, &sph_kernel_cubic, h, 0.0, 1);
    assert_non_null(op);
    int applies;
    sph_stencil *st = sph_stencil_alloc(l, op, NULL, sph_kernel_cubic.support * h, &applies);
    assert_non_null(st);
    assert_int_equal(applies, 1);
    assert_int_equal(st->K, 20); /* lattice points within 2.6 dx, the particle itself excluded */
    assert_true(st->deviation == 0.0);
    int rows = 0;
    for (int j = 0; j < ny; j++)
      for (int i = 0; i < nx; i++) {
        if (!sph_stencil_row(st, i, j))
          continue;
        const int a = j * nx + i;
        assert_int_equal(op->start[a + 1] - op->start[a], st->K);
        for (int k = 0; k < st->K; k++) {
          const int e = op->start[a] + k;
          assert_int_equal(op->idx[e] - a, st->off[k]);
          assert_true(op->g[2 * e] == st->g[2 * k] && op->g[2 * e + 1] == st->g[2 * k + 1]);
          if (i >= st->d0[0] && i <= st->d1[0] && j >= st->d0[1] && j <= st->d1[1]) /* a stencil force row */
            assert_true(op->g_transposed[2 * e] == st->gT[2 * k] && op->g_transposed[2 * e + 1] == st->gT[2 * k + 1]);
        }
        rows++;
      }
    print_message("%d x %d lattice: %d stencil rows of %d\n", nx, ny, rows, nx * ny);
    assert_true(rows > 0);
    /* released: the stencil force rows empty; each kept entry's slot is the pair's place of
     * sph_stencil_pair (the stencil entry at its offset, seen from the row) */
    assert_null(st->slot);
    assert_int_equal(sph_stencil_release(st, op, NULL, NULL), SPH_OK);
    assert_non_null(st->slot);
    assert_true(st->nslot >= (size_t)op->start[op->rows]);
    for (int a = 0; a < op->rows; a++) {
      if (sph_stencil_force_row(st, a % nx, a / nx))
        assert_int_equal(op->start[a + 1], op->start[a]);
      for (int e = op->start[a]; e < op->start[a + 1]; e++) {
        int k = 0;
        while (k < st->K && st->off[k] != op->idx[e] - a)
          k++;
        assert_true(k < st->K);
        assert_int_equal(st->slot[e], (int)sph_stencil_pair(st, op->rows, a, k));
      }
    }
    sph_stencil_free(st);
    /* a lattice too small for a stencil force row: no stencil, no error */
    sph_operator_free(op);
    sph_lattice_free(l);
  }
  sph_lattice *l = sph_lattice_alloc(1.0, 1.0, 9, 9, no_clamp, 0);
  sph_operator *op = sph_operator_reference_alloc(l, SPH_KERNEL_CORRECTED, &sph_kernel_cubic, 1.3 * l->dx, 0.0, 1);
  int applies = -1;
  assert_null(sph_stencil_alloc(l, op, NULL, sph_kernel_cubic.support * 1.3 * l->dx, &applies));
  assert_int_equal(applies, 0);
  sph_operator_free(op);
  sph_lattice_free(l);
}

/* The reference operator without its stored transposed entries (the lattice path's, until it releases
 * its stencil rows): every entry read from g and reverse, and every stored one of the operator built with
 * them, is the g of the entry b->a found by a search of row b, bit for bit; sph_operator_transpose stores
 * the same array (a clamped 2 x 1 rectangle) */
static void test_deferred_transpose(void **state)
{
  (void)state;
  const int clamp[4] = {0, 0, 0, 1};
  sph_lattice *l = sph_lattice_alloc(2.0, 1.0, 21, 11, clamp, 2);
  const double h = 1.3 * l->dx;
  sph_operator *full = sph_operator_reference_alloc(l, SPH_KERNEL_CORRECTED, &sph_kernel_cubic, h, 0.0, 1);
  sph_operator *late = sph_operator_reference_alloc(l, SPH_KERNEL_CORRECTED, &sph_kernel_cubic, h, 0.0, 0);
  assert_non_null(full);
  assert_non_null(late);
  assert_null(late->g_transposed);
  const int ne = full->start[full->rows];
  assert_int_equal(late->start[late->rows], ne);
  for (int a = 0; a < full->rows; a++)
    for (int e = full->start[a]; e < full->start[a + 1]; e++) {
      const int b = full->idx[e];
      int f = -1; /* the entry b->a, by a search of row b */
      for (int q = full->start[b]; q < full->start[b + 1]; q++)
        f = full->idx[q] == a ? q : f;
      assert_true(f >= 0);
      for (int k = 0; k < 2; k++) {
        const double x = sph_operator_transposed(late, e, k);
        assert_memory_equal(&x, &full->g[2 * f + k], sizeof x);
        assert_memory_equal(&full->g_transposed[2 * e + k], &full->g[2 * f + k], sizeof x);
      }
    }
  assert_int_equal(sph_operator_transpose(late), 0);
  assert_memory_equal(late->g_transposed, full->g_transposed, 2 * (size_t)ne * sizeof *full->g_transposed);
  sph_operator_free(full);
  sph_operator_free(late);
  sph_lattice_free(l);
}

int main(void)
{
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_stencil_rows), cmocka_unit_test(test_band_columns),
                                     cmocka_unit_test(test_swing),
                                     cmocka_unit_test(test_mms), cmocka_unit_test(test_rectangle),
                                     cmocka_unit_test(test_general_only), cmocka_unit_test(test_threads),
                                     cmocka_unit_test(test_current_forms), cmocka_unit_test(test_deferred_transpose)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
