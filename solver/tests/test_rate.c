/* The rate form (eq. 9): closed-form exp against GSL, F along a prescribed affine motion at the
 * integration order, power balance, Verlet rebuilds, agreement with the referential form. */
#include "test_util.h"

#include <gsl/gsl_linalg.h>
#include <gsl/gsl_matrix.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sph_expm.h"
#include "sph_force.h"
#include "sph_model.h"
#include "sph_pair.h"
#include "sph_rk3.h"
#include "sph_run.h"
#include "sph_verlet.h"

static void test_expm(void **state)
{
  (void)state;
  /* real and complex eigenvalues, a nilpotent part, tiny and large arguments: GSL's Pade-based
   * exponential is accurate to ~1e-15; 1e-13 relative to |exp(A)| leaves room for both */
  const double As[][4] = {{0.1, 0.3, -0.2, 0.05}, {0, 1.5, -1.5, 0}, {0.3, 1, 0, 0.3}, {1e-9, 2e-9, -3e-9, 1e-9},
                          {2.0, -1.0, 0.5, -1.0}, {0, 0, 0, 0}, {-0.7, 0.002, 0.001, 0.4}};
  for (size_t k = 0; k < sizeof As / sizeof As[0]; k++) {
    double E[4];
    sph_expm2(As[k], E);
    gsl_matrix *A = gsl_matrix_alloc(2, 2), *G = gsl_matrix_alloc(2, 2);
    for (int i = 0; i < 4; i++)
      gsl_matrix_set(A, i / 2, i % 2, As[k][i]);
    gsl_linalg_exponential_ss(A, G, GSL_PREC_DOUBLE);
    double sc = 0;
    for (int i = 0; i < 4; i++)
      sc = fmax(sc, fabs(gsl_matrix_get(G, i / 2, i % 2)));
    for (int i = 0; i < 4; i++)
      assert_true(fabs(E[i] - gsl_matrix_get(G, i / 2, i % 2)) < 1e-13 * sc);
    gsl_matrix_free(A);
    gsl_matrix_free(G);
  }
}

/* The four overrides key[i]=value[i] of a configuration */
static void settings(char kv[4][64], const char *const key[4], const char *const value[4])
{
  for (int i = 0; i < 4; i++)
    snprintf(kv[i], sizeof kv[i], "%s=%s", key[i], value[i]);
}

/* A free square moving as x = F(t) X, v = F'(t) X with a non-polynomial F: the rate form's L is
 * exact (linear fields), so the error in F is the time integrator's alone. */
static void Fexact(double t, double F[4], double dF[4])
{
  F[0] = 1 + 0.2 * sin(t), F[1] = 0.3 * t, F[2] = -0.1 * t * t, F[3] = 1 + 0.1 * t;
  dF[0] = 0.2 * cos(t), dF[1] = 0.3, dF[2] = -0.2 * t, dF[3] = 0.1;
}
static sph_model *affine_model;

static void prescribe(double t, double *y)
{
  sph_model *m = affine_model;
  const int nb = m->nb;
  double F[4], dF[4];
  Fexact(t, F, dF);
  for (int a = 0; a < nb; a++) {
    const double X = m->lat->X[2 * a], Y = m->lat->X[2 * a + 1];
    y[2 * a] = F[0] * X + F[1] * Y - X;
    y[2 * a + 1] = F[2] * X + F[3] * Y - Y;
    y[2 * nb + 2 * a] = dF[0] * X + dF[1] * Y;
    y[2 * nb + 2 * a + 1] = dF[2] * X + dF[3] * Y;
  }
}

static int affine_rhs(double t, const double *y, double *dydt, void *params)
{
  sph_model *m = params;
  const size_t n = sph_model_state_size(m);
  double *z = malloc(n * sizeof *z);
  memcpy(z, y, n * sizeof *z);
  prescribe(t, z);
  int rc = sph_model_rhs(t, z, dydt, m);
  memset(dydt, 0, 4 * (size_t)m->nb * sizeof *dydt); /* u and v follow the prescription */
  free(z);
  return rc;
}

static double affine_error(const char *update, double dt)
{
  sph_case c;
  char up[64];
  snprintf(up, sizeof up, "sph.rate_update=%s", update);
  const char *set[] = {"geometry.clamped=none", "sph.deformation=rate", "sph.hourglass=off", "sph.particles=121", up, NULL};
  assert_int_equal(test_load(&c, test_base_case, set), 0);
  sph_model *m = test_model_alloc(&c, 11, 11);
  assert_non_null(m);
  affine_model = m;
  const size_t n = sph_model_state_size(m);
  double *y = calloc(n, sizeof *y);
  assert_int_equal(sph_run_initial_state(&c, m, NULL, y), 0);
  sph_rk3_workspace *w = sph_rk3_alloc(n);
  const double T = 1.0;
  const int steps = (int)lround(T / dt);
  for (int k = 0; k < steps; k++) {
    prescribe(k * dt, y);
    assert_int_equal(sph_rk3_step(w, affine_rhs, sph_model_euler(m), m, k * dt, dt, y), 0);
  }
  double e = 0, F[4], dF[4];
  Fexact(T, F, dF);
  for (int a = 0; a < m->nb; a++)
    for (int i = 0; i < 4; i++)
      e = fmax(e, fabs(y[4 * m->nb + 4 * a + i] - F[i]));
  sph_rk3_free(w);
  free(y);
  sph_model_free(m);
  return e;
}

static void test_affine_history(void **state)
{
  (void)state;
  /* dF/dt = L F inside the RK3: third order (ratio 8 when dt halves, accepted 7..9);
   * F <- exp(dt L) F in each Euler substep, as the SPEC literally says: the SSP combination of
   * exponential substeps matches exp(dt L) only to first order (the dt^2 term is 1, not 1/2),
   * so the ratio is 2 (accepted 1.8..2.2) */
  const double l1 = affine_error("linear", 0.1), l2 = affine_error("linear", 0.05);
  const double x1 = affine_error("exp", 0.1), x2 = affine_error("exp", 0.05);
  print_message("affine history: linear %.3e %.3e (%.2f), exp %.3e %.3e (%.2f)\n", l1, l2, l1 / l2, x1, x2, x1 / x2);
  assert_true(l1 / l2 > 7.0 && l1 / l2 < 9.0);
  assert_true(x1 / x2 > 1.8 && x1 / x2 < 2.2);
  assert_true(l2 < 1e-5);
}

/* A state of the rate form with F varying between particles, its displacement, velocity and F shifted by d */
static void shifted_state(const sph_model *m, double d, double *y)
{
  const int nb = m->nb;
  for (int a = 0; a < nb; a++) {
    const double X = m->lat->X[2 * a], Y = m->lat->X[2 * a + 1];
    y[2 * a] = 0.05 * sin(3 * X + Y) + d * X * Y;
    y[2 * a + 1] = 0.04 * cos(2 * X - Y) - d * X;
    y[2 * nb + 2 * a] = 0.3 * sin(2 * Y + X) + d * cos(5 * Y);
    y[2 * nb + 2 * a + 1] = 0.2 * cos(X * X) - d;
    double *F = y + 4 * nb + 4 * a;
    F[0] = 1.05 + 0.2 * sin(a) + d, F[1] = 0.1, F[2] = -0.03 + d * sin(a), F[3] = 0.97 + 0.1 * cos(a);
  }
}

/* The power of the internal force, pf = sum_a f_a . v_a, dU/dt = sum_a V0_a P_a : dF_a/dt and the scale
 * sum |f_a v_a| of the state y and its right-hand side dy */
static void rate_power(const sph_model *m, const double *y, const double *dy, double *pf, double *du, double *sc)
{
  const int nb = m->nb;
  double P[4];
  *pf = *du = *sc = 0;
  for (int a = 0; a < nb; a++) {
    const double fx = m->mass[a] * dy[2 * nb + 2 * a], fy = m->mass[a] * dy[2 * nb + 2 * a + 1];
    *pf += fx * y[2 * nb + 2 * a] + fy * y[2 * nb + 2 * a + 1];
    *sc += fabs(fx * y[2 * nb + 2 * a]) + fabs(fy * y[2 * nb + 2 * a + 1]);
    sph_material_piola(&m->p.mat, 1, y + 4 * nb + 4 * a, NULL, NULL, P, NULL);
    const double *dF = dy + 4 * nb + 4 * a;
    *du += m->lat->V[a] * (P[0] * dF[0] + P[1] * dF[1] + P[2] * dF[2] + P[3] * dF[3]);
  }
}

/* The rate form's stress pass names the first particle with J <= 0 on one thread and on two (41 x 41, above
 * SPH_OMP_MIN: the pass runs by thread ranges): F inverted at particles 1500 and 300, then at 1500 alone
 * (the second thread's range on two); reuse: at a right-hand side on the kernels of the one before
 * (rate_kernels = step: a path of its own through the right-hand side) */
static void check_first_inverted(const char *const *set, int reuse)
{
  sph_case c;
  assert_int_equal(test_load(&c, test_base_case, set), 0);
  sph_model *m = test_model_alloc(&c, 41, 41);
  assert_non_null(m);
  const int nb = m->nb;
  assert_true(nb >= 1024);
  const size_t n = sph_model_state_size(m);
  double *y = calloc(n, sizeof *y), *dy = calloc(n, sizeof *dy);
  assert_non_null(y);
  assert_non_null(dy);
  const int threads = test_set_threads(1);
  for (int nt = 1; nt <= 2; nt++) {
    test_set_threads(nt);
    for (int k = 0; k < 2; k++) {
      assert_int_equal(sph_run_initial_state(&c, m, NULL, y), 0);
      if (reuse) /* the kernels built at the initial state */
        assert_int_equal(sph_model_rhs(0, y, dy, m), 0);
      const int inverted[2] = {1500, 300};
      for (int i = 0; i < 2 - k; i++) { /* F = diag(-1, 1): J = -1 */
        double *F = y + 4 * nb + 4 * inverted[i];
        F[0] = -1.0;
      }
      assert_int_equal(sph_model_rhs(0, y, dy, m), SPH_EJAC);
      char want[64];
      snprintf(want, sizeof want, "at particle %d,", k ? 1500 : 300);
      assert_non_null(strstr(sph_error_message(), want));
    }
  }
  test_set_threads(threads);
  free(y);
  free(dy);
  sph_model_free(m);
}

static void test_first_inverted(void **state)
{
  (void)state;
  const char *every[] = {"sph.deformation=rate", NULL};
  const char *step[] = {"sph.deformation=rate", "sph.rate_kernels=step", NULL};
  check_first_inverted(every, 0);
  check_first_inverted(step, 1);
}

static void test_power_balance(void **state)
{
  (void)state;
  /* the adjoint current-configuration force does work -dU/dt = -sum V0 P : (L F) at any state, to
   * rounding (1e-12 relative), with h fixed or adaptive (U depends on F alone, so h_a(F_a) adds no
   * grad-h term; J and lambda_max vary from particle to particle here, so the rows' h_a differ and
   * the pair lists must be symmetric for the force to be the adjoint), with every kernel function (the
   * Verlet radius their support S h_a); the collocation force does not */
  const char *cfg[][4] = {{"corrected", "adjoint", "fixed", "cubic"},      {"standard", "adjoint", "fixed", "cubic"},
                          {"corrected", "adjoint", "volume", "cubic"},     {"corrected", "adjoint", "stretch", "cubic"},
                          {"corrected", "adjoint", "stretch", "wendland-c2"}, {"corrected", "adjoint", "stretch", "wendland-c4"},
                          {"corrected", "adjoint", "stretch", "quintic"},  {"corrected", "collocation", "fixed", "cubic"}};
  const int ncfg = sizeof cfg / sizeof cfg[0];
  for (int k = 0; k < ncfg; k++) {
    sph_case c;
    char kv[4][64];
    settings(kv, (const char *[]){"sph.kernel", "sph.force", "sph.smoothing", "sph.kernel_function"}, cfg[k]);
    const char *set[] = {"geometry.clamped=none", "sph.deformation=rate", "sph.hourglass=off", "sph.particles=121",
                         kv[0], kv[1], kv[2], kv[3], NULL};
    assert_int_equal(test_load(&c, test_base_case, set), 0);
    sph_model *m = test_model_alloc(&c, 11, 11);
    const size_t n = sph_model_state_size(m);
    double *y = calloc(n, sizeof *y), *dy = calloc(n, sizeof *dy);
    assert_int_equal(sph_run_initial_state(&c, m, NULL, y), 0);
    shifted_state(m, 0.0, y);
    assert_int_equal(sph_model_rhs(0, y, dy, m), 0);
    double pf, du, sc;
    rate_power(m, y, dy, &pf, &du, &sc);
    print_message("rate form %s/%s/%s/%s: power %.6e, dU/dt %.6e\n", cfg[k][0], cfg[k][1], cfg[k][2], cfg[k][3], pf, du);
    if (k < ncfg - 1)
      assert_true(fabs(pf + du) < 1e-12 * sc);
    else
      assert_true(fabs(pf + du) > 1e-3 * sc);
    free(y);
    free(dy);
    sph_model_free(m);
  }
}

static void test_layers_power_balance(void **state)
{
  (void)state;
  /* fixed rows outside the clamped edge (clamp_layers): they are in the current lists (the kernel sums, S_a),
   * at rest and without stress, so the force over the body entries alone still does work -dU/dt to rounding
   * (1e-12 relative); the clamped particles at rest, so their forces do no work. With rate_kernels = step the
   * second right-hand side sums L in the force's pass over the same entries. With the lists in index order
   * the layers are each list's tail. */
  const char *cfg[][2] = {{"sph.smoothing=fixed", "sph.rate_kernels=rhs"},
                          {"sph.smoothing=volume", "sph.rate_kernels=step"}};
  for (int k = 0; k < 2; k++) {
    sph_case c;
    const char *set[] = {"geometry.clamped=bottom", "sph.clamp_layers=2", "sph.deformation=rate", "sph.hourglass=off",
                         "sph.particles=121", cfg[k][0], cfg[k][1], NULL};
    assert_int_equal(test_load(&c, test_base_case, set), 0);
    sph_model *m = test_model_alloc(&c, 11, 11);
    assert_non_null(m);
    const int nb = m->nb;
    assert_int_equal(m->lat->n, nb + 2 * 11);
    const size_t n = sph_model_state_size(m);
    double *y = calloc(n, sizeof *y), *dy = calloc(n, sizeof *dy);
    assert_int_equal(sph_run_initial_state(&c, m, NULL, y), 0);
    shifted_state(m, 0.0, y);
    for (int a = 0; a < nb; a++)
      if (m->lat->fixed[a])
        y[2 * a] = y[2 * a + 1] = y[2 * nb + 2 * a] = y[2 * nb + 2 * a + 1] = 0.0;
    for (int call = 0; call < 2; call++) {
      assert_int_equal(sph_model_rhs(0, y, dy, m), 0);
      double pf, du, sc;
      rate_power(m, y, dy, &pf, &du, &sc);
      print_message("rate form, two clamp layers, %s, %s, call %d: power %.6e, dU/dt %.6e\n", cfg[k][0], cfg[k][1],
                    call + 1, pf, du);
      assert_true(fabs(pf + du) < 1e-12 * sc);
    }
    free(y);
    free(dy);
    sph_model_free(m);
  }
}

static void test_kernels_per_step(void **state)
{
  (void)state;
  /* rate_kernels = step: a right-hand side after the step's first reuses that one's kernels, built at another
   * state; L and the force stay each other's adjoint, so the power balance holds to rounding (1e-12 relative, as
   * test_power_balance) there too, while the result differs from kernels rebuilt at that state (the reuse is
   * real: the two differ by more than 1e-6 of the largest); after the step hook the next right-hand side
   * rebuilds and equals rate_kernels = rhs to the last bit. h fixed and following J. The reused right-hand
   * sides sum G in the force's pass (sph_force_adjoint_gradient): G from the transposed entries fails here. */
  const char *sm[] = {"sph.smoothing=fixed", "sph.smoothing=volume"};
  for (int k = 0; k < 2; k++) {
    sph_model *ms = NULL, *mr = NULL;
    for (int mode = 0; mode < 2; mode++) {
      sph_case c;
      const char *set[] = {"geometry.clamped=none", "sph.deformation=rate", "sph.hourglass=off", "sph.particles=121",
                           sm[k], mode ? "sph.rate_kernels=step" : "sph.rate_kernels=rhs", NULL};
      assert_int_equal(test_load(&c, test_base_case, set), 0);
      *(mode ? &ms : &mr) = test_model_alloc(&c, 11, 11);
    }
    const int nb = ms->nb;
    const size_t n = sph_model_state_size(ms);
    double *y0 = calloc(n, sizeof *y0), *y1 = calloc(n, sizeof *y1), *ds = calloc(n, sizeof *ds),
           *dr = calloc(n, sizeof *dr);
    shifted_state(ms, 0.0, y0);
    shifted_state(ms, 0.02, y1);
    assert_int_equal(sph_model_rhs(0, y0, ds, ms), 0);
    assert_int_equal(sph_model_rhs(0, y1, ds, ms), 0);
    assert_int_equal(sph_model_rhs(0, y1, dr, mr), 0);
    double pf, du, sc, diff = 0, big = 0;
    rate_power(ms, y1, ds, &pf, &du, &sc);
    for (size_t i = 2 * (size_t)nb; i < 8 * (size_t)nb; i++)
      diff = fmax(diff, fabs(ds[i] - dr[i])), big = fmax(big, fabs(dr[i]));
    print_message("kernels per step (%s): power %.6e, dU/dt %.6e; reused against rebuilt %.3e of %.3e\n", sm[k], pf, du,
                  diff, big);
    assert_true(fabs(pf + du) < 1e-12 * sc);
    assert_true(diff > 1e-6 * big);
    assert_int_equal(ms->p.form->step(ms, y1), 0);
    assert_int_equal(sph_model_rhs(0, y1, ds, ms), 0);
    assert_memory_equal(ds, dr, n * sizeof *ds);
    free(y0);
    free(y1);
    free(ds);
    free(dr);
    sph_model_free(ms);
    sph_model_free(mr);
  }
}

/* U of the state y (sph_model_diagnose) */
static double stored_energy(sph_model *m, const double *y)
{
  sph_diag d;
  assert_int_equal(sph_model_diagnose(m, y, &d), 0);
  return d.U;
}

static void test_updated_power_balance(void **state)
{
  (void)state;
  /* the updated form's force is -dU/dx at any state after a move of the reference: sum f.v = -dU/dt,
   * dU/dt by central differences along v (step 1e-5: truncation ~1e-10, rounding ~1e-16 U / 1e-5 of
   * the scale; 1e-8 relative leaves room for both); h fixed or following J at the move */
  const char *sm[] = {"sph.smoothing=fixed", "sph.smoothing=volume", "sph.smoothing=stretch"};
  for (int k = 0; k < 3; k++) {
    sph_case c;
    const char *set[] = {"geometry.clamped=left", "sph.deformation=updated", "sph.hourglass=off", "sph.particles=121",
                         "sph.update_stretch=1e-9", sm[k], NULL};
    assert_int_equal(test_load(&c, test_base_case, set), 0);
    sph_model *m = test_model_alloc(&c, 11, 11);
    const int nb = m->nb;
    const size_t n = sph_model_state_size(m);
    double *y = calloc(n, sizeof *y), *dy = calloc(n, sizeof *dy), *z = calloc(n, sizeof *z);
    assert_int_equal(sph_run_initial_state(&c, m, NULL, y), 0);
    for (int pass = 0; pass < 2; pass++) /* a deformed reference, then a further deformation of it */
      for (int a = 0; a < nb; a++) {
        if (m->lat->fixed[a])
          continue;
        const double X = m->lat->X[2 * a], Y = m->lat->X[2 * a + 1];
        y[2 * a] += (pass ? 0.02 : 0.05) * sin(3 * X + Y + pass);
        y[2 * a + 1] += (pass ? 0.03 : 0.04) * cos(2 * X - Y + pass) * X;
        y[2 * nb + 2 * a] = 0.3 * sin(2 * Y + X);
        y[2 * nb + 2 * a + 1] = 0.2 * cos(X * X);
        if (pass == 0 && a == nb - 1) {
          double dD;
          assert_int_equal(sph_model_update_state(m, y, 1e-3, &dD), 0); /* moves the reference here */
        }
      }
    assert_int_equal(sph_model_rhs(0, y, dy, m), 0);
    double pf = 0, sc = 0;
    for (int a = 0; a < nb; a++)
      for (int i = 0; i < 2; i++) {
        const double f = m->mass[a] * dy[2 * nb + 2 * a + i], v = y[2 * nb + 2 * a + i];
        pf += f * v;
        sc += fabs(f * v);
      }
    const double eps = 1e-5;
    memcpy(z, y, n * sizeof *z);
    for (int i = 0; i < 2 * nb; i++)
      z[i] = y[i] + eps * y[2 * nb + i];
    const double up = stored_energy(m, z);
    for (int i = 0; i < 2 * nb; i++)
      z[i] = y[i] - eps * y[2 * nb + i];
    const double du = (up - stored_energy(m, z)) / (2 * eps);
    print_message("updated form %s: power %.9e, dU/dt %.9e, reference moves %ld\n", sm[k], pf, du,
                  m->timers.reference_updates);
    assert_true(m->timers.reference_updates == 1);
    assert_true(fabs(pf + du) < 1e-8 * sc);
    free(y);
    free(dy);
    free(z);
    sph_model_free(m);
  }
}

static void run(const char *const *set, sph_series *s)
{
  sph_case c;
  assert_int_equal(test_load(&c, test_base_case, set), 0);
  const sph_run_opts o = {0};
  if (sph_run(&c, 21, 21, &o, s))
    fail_msg("%s", sph_error_message());
}

static double col(const sph_series *s, int r, int c) { return s->rows[(size_t)r * SPH_NCOL + c]; }

/* The amplitudes of u and sigma in a and the largest differences of b from a */
static void series_difference(const sph_series *a, const sph_series *b, double *au, double *as, double *du, double *ds)
{
  *au = *as = *du = *ds = 0.0;
  for (int i = 0; i < a->nrows; i++) {
    for (int j = SPH_UX; j <= SPH_UY; j++) {
      *au = fmax(*au, fabs(col(a, i, j)));
      *du = fmax(*du, fabs(col(a, i, j) - col(b, i, j)));
    }
    for (int j = SPH_SXX; j <= SPH_SZZ; j++) {
      *as = fmax(*as, fabs(col(a, i, j)));
      *ds = fmax(*ds, fabs(col(a, i, j) - col(b, i, j)));
    }
  }
}

static void test_swing_rate_vs_referential(void **state)
{
  (void)state;
  /* swing at 441 particles to T = 1: the two forms are different semi-discretisations (current vs
   * reference kernels), so their difference tends, as dt -> 0, to a spatial discretisation error,
   * not to zero. Asserted: (1) the corner trajectories agree to 3 % of the amplitude, below the
   * spatial error of either form at 441 particles (about 5 % against FEM); (2) that
   * difference is independent of dt to 1e-4 of the amplitude (it is not an integration error);
   * (3) the rate form's energy drift falls at third order with dt (ratio 8, accepted 6.5..9.5) */
  const char *ref[] = {"time.end=1", "sph.hourglass=off", "time.dt=0.0015", NULL};
  const char *r1[] = {"time.end=1", "sph.hourglass=off", "time.dt=0.0015", "sph.deformation=rate", NULL};
  const char *r2[] = {"time.end=1", "sph.hourglass=off", "time.dt=0.00075", "sph.deformation=rate", NULL};
  const char *ref2[] = {"time.end=1", "sph.hourglass=off", "time.dt=0.00075", NULL};
  sph_series a, b, c2, a2;
  run(ref, &a);
  run(r1, &b);
  run(r2, &c2);
  run(ref2, &a2);
  double amp = 0, d1 = 0, d2 = 0, e1 = 0, e2 = 0;
  const double E0 = col(&b, 0, SPH_E);
  for (int i = 0; i < a.nrows; i++) {
    amp = fmax(amp, hypot(col(&a, i, SPH_UX), col(&a, i, SPH_UY)));
    const double da = hypot(col(&a, i, SPH_UX) - col(&b, i, SPH_UX), col(&a, i, SPH_UY) - col(&b, i, SPH_UY));
    const double db = hypot(col(&a2, i, SPH_UX) - col(&c2, i, SPH_UX), col(&a2, i, SPH_UY) - col(&c2, i, SPH_UY));
    d1 = fmax(d1, da);
    d2 = fmax(d2, fabs(da - db));
    e1 = fmax(e1, fabs(col(&b, i, SPH_E) - E0) / E0);
    e2 = fmax(e2, fabs(col(&c2, i, SPH_E) - E0) / E0);
  }
  print_message("rate vs referential: max diff %.3e of amplitude %.3f, dt dependence %.3e, drift %.2e -> %.2e; "
                "rebuilds %ld\n", d1, amp, d2, e1, e2, b.rebuilds);
  assert_true(d1 < 0.03 * amp);
  assert_true(d2 < 1e-4 * amp);
  assert_true(e1 / e2 > 6.5 && e1 / e2 < 9.5);
  sph_series_free(&a);
  sph_series_free(&b);
  sph_series_free(&c2);
  sph_series_free(&a2);
}

/* Whether body particle a is in the band of d h around the clamped particles (corners 0) or the
 * clamped-free corners of the unit square clamped at the bottom (corners 1): the rule of the solver,
 * restated */
static int in_band(const sph_model *m, int a, double d, int corners)
{
  const double *X = m->lat->X, R = d * m->h + 1e-9 * m->lat->dx;
  if (corners)
    return hypot(X[2 * a], X[2 * a + 1]) <= R || hypot(X[2 * a] - 1.0, X[2 * a + 1]) <= R;
  for (int b = 0; b < m->nb; b++)
    if (m->lat->fixed[b] && hypot(X[2 * a] - X[2 * b], X[2 * a + 1] - X[2 * b + 1]) <= R)
      return 1;
  return 0;
}

static void test_band_power_balance(void **state)
{
  (void)state;
  /* the referential band: each row the adjoint pair of its own gradient, so the force does work
   * -dU/dt = -(sum_band V0 P : dF0/dt + sum_rest V0 P : L F) at any state, to rounding (1e-12 relative,
   * as for the rate form alone), dF0/dt = sum_b v_b (x) g0_ab - v_a (x) S0_a the time derivative of eq. 8
   * at the band's rows (their F by eq. 8 from u: m->F after the right-hand side), with h fixed or
   * adaptive, the band around the clamped particles or the corners, with the hourglass force (its own
   * power is dW_hg/dt) or without */
  const char *cfg[][4] = {{"fixed", "clamped", "2", "off"},   {"volume", "clamped", "2", "off"},
                          {"volume", "corners", "2.5", "off"}, {"stretch", "clamped", "1", "off"},
                          {"volume", "clamped", "2", "force"}};
  const double width[] = {2, 2, 2.5, 1, 2}; /* the bands of cfg */
  for (size_t k = 0; k < sizeof cfg / sizeof cfg[0]; k++) {
    sph_case c;
    char kv[4][64];
    settings(kv, (const char *[]){"sph.smoothing", "sph.referential_band_set", "sph.referential_band", "sph.hourglass"},
             cfg[k]);
    const char *set[] = {"geometry.clamped=bottom", "sph.deformation=rate", "sph.particles=121", kv[0], kv[1], kv[2], kv[3],
                         NULL};
    assert_int_equal(test_load(&c, test_base_case, set), 0);
    sph_model *m = test_model_alloc(&c, 11, 11);
    assert_non_null(m);
    const int nb = m->nb;
    const size_t n = sph_model_state_size(m);
    double *y = calloc(n, sizeof *y), *dy = calloc(n, sizeof *dy);
    assert_int_equal(sph_run_initial_state(&c, m, NULL, y), 0);
    int nband = 0;
    for (int a = 0; a < nb; a++) {
      const double X = m->lat->X[2 * a], Y = m->lat->X[2 * a + 1], q = m->lat->fixed[a] ? 0.0 : 1.0;
      y[2 * a] = q * 0.05 * Y * sin(3 * X + Y);
      y[2 * a + 1] = q * 0.04 * Y * cos(2 * X - Y);
      y[2 * nb + 2 * a] = q * 0.3 * sin(2 * Y + X);
      y[2 * nb + 2 * a + 1] = q * 0.2 * cos(X * X);
      double *F = y + 4 * nb + 4 * a;
      F[0] = 1.05 + 0.2 * sin(a), F[1] = 0.1, F[2] = -0.03, F[3] = 0.97 + 0.1 * cos(a);
      nband += in_band(m, a, width[k], cfg[k][1][1] == 'o');
    }
    assert_int_equal(sph_model_rhs(0, y, dy, m), 0);
    const double *v = y + 2 * nb;
    double pf = 0, du = 0, sc = 0, P[4];
    for (int a = 0; a < nb; a++) {
      const double fx = m->mass[a] * dy[2 * nb + 2 * a], fy = m->mass[a] * dy[2 * nb + 2 * a + 1];
      pf += fx * v[2 * a] + fy * v[2 * a + 1];
      sc += fabs(fx * v[2 * a]) + fabs(fy * v[2 * a + 1]);
      sph_material_piola(&m->p.mat, 1, m->F + 4 * a, NULL, NULL, P, NULL);
      double dF[4] = {0, 0, 0, 0};
      if (in_band(m, a, width[k], cfg[k][1][1] == 'o')) {
        const sph_operator *op = m->ref;
        for (int e = op->start[a]; e < op->start[a + 1]; e++)
          sph_pair_gradient(v[2 * op->idx[e]], v[2 * op->idx[e] + 1], op->g[2 * e], op->g[2 * e + 1], dF);
        dF[0] -= v[2 * a] * op->S[2 * a], dF[1] -= v[2 * a] * op->S[2 * a + 1];
        dF[2] -= v[2 * a + 1] * op->S[2 * a], dF[3] -= v[2 * a + 1] * op->S[2 * a + 1];
        for (int q = 0; q < 4; q++) /* the state's F of a band row stays */
          assert_true(dy[4 * nb + 4 * a + q] == 0.0);
      } else
        memcpy(dF, dy + 4 * nb + 4 * a, sizeof dF);
      du += m->lat->V[a] * (P[0] * dF[0] + P[1] * dF[1] + P[2] * dF[2] + P[3] * dF[3]);
    }
    const double whg = dy[m->whg_index]; /* dW_hg/dt = -sum v . f_hg: the stress part of the power is pf + whg */
    print_message("band %s/%s/%s/hg %s: %d band rows of %d, power %.6e, dU/dt %.6e, dW_hg/dt %.6e\n", cfg[k][0],
                  cfg[k][1], cfg[k][2], cfg[k][3], nband, nb, pf, du, whg);
    assert_true(nband > 0 && nband < nb);
    assert_true(fabs(pf + whg + du) < 1e-12 * sc);
    free(y);
    free(dy);
    sph_model_free(m);
  }
}

static void test_band_limits(void **state)
{
  (void)state;
  /* (1) a band covering every particle is the referential form: the same F by eq. 8 in the same order,
   * the same stress and the same adjoint sums (the current rows add exact zeros), so swing at 441 to
   * T = 1 agrees to the last bit on one thread (measured 0); asserted to 1e-13 of the amplitudes, room
   * for the threads' reduction of W_hg (a difference of the operators would be O(h^2) = 1e-3).
   * (2) an empty band (no clamped particle) adds exact zeros to the rate form's sums: band 0 and the
   * empty band agree to the last bit (up to the sign of zeros) */
  const char *ref[] = {"time.end=1", NULL};
  const char *full[] = {"time.end=1", "sph.deformation=rate", "sph.smoothing=volume", "sph.referential_band=100", NULL};
  const char *off[] = {"time.end=0.5", "geometry.clamped=none", "sph.deformation=rate", "sph.smoothing=volume", NULL};
  const char *empty[] = {"time.end=0.5", "geometry.clamped=none", "sph.deformation=rate", "sph.smoothing=volume",
                         "sph.referential_band=3", NULL};
  sph_series a, b, c2, d;
  run(ref, &a);
  run(full, &b);
  run(off, &c2);
  run(empty, &d);
  assert_int_equal(a.nrows, b.nrows);
  assert_int_equal(c2.nrows, d.nrows);
  double au, as, du, ds;
  series_difference(&a, &b, &au, &as, &du, &ds);
  print_message("full band vs referential: u %.3e of %.3f, sigma %.3e of %.3f\n", du, au, ds, as);
  assert_true(du <= 1e-13 * au && ds <= 1e-13 * as);
  for (int i = 0; i < c2.nrows; i++)
    for (int j = SPH_UX; j <= SPH_E; j++)
      assert_true(col(&c2, i, j) == col(&d, i, j));
  sph_series_free(&a);
  sph_series_free(&b);
  sph_series_free(&c2);
  sph_series_free(&d);
}

static void test_band_unit(void **state)
{
  (void)state;
  /* referential_band_unit = length: the band d is a reference distance, so d = k h in length and k in
   * units of h select the same rows and give the same right-hand side bit for bit (441: h = 0.065) */
  const char *pairs[][2] = {{"0.13", "2"}, {"0.2", "3.0769230769230771"}};
  for (size_t k = 0; k < sizeof pairs / sizeof pairs[0]; k++) {
    double *dy[2] = {NULL, NULL};
    size_t n = 0;
    for (int unit = 0; unit < 2; unit++) {
      char band[64];
      snprintf(band, sizeof band, "sph.referential_band=%s", pairs[k][unit]);
      const char *set[] = {"sph.deformation=rate", "sph.smoothing=volume", band,
                           unit ? "sph.referential_band_unit=h" : "sph.referential_band_unit=length", NULL};
      sph_case c;
      assert_int_equal(test_load(&c, test_base_case, set), 0);
      sph_model *m = test_model_alloc(&c, 21, 21);
      assert_non_null(m);
      n = sph_model_state_size(m);
      double *y = calloc(n, sizeof *y);
      dy[unit] = calloc(n, sizeof *dy[unit]);
      assert_int_equal(sph_run_initial_state(&c, m, NULL, y), 0);
      for (int a = 0; a < m->nb; a++) /* a deformed state, so that the band's rows differ from the others */
        y[2 * a] = m->lat->fixed[a] ? 0.0 : 0.05 * m->lat->X[2 * a + 1] * m->lat->X[2 * a + 1];
      assert_int_equal(sph_model_rhs(0, y, dy[unit], m), 0);
      free(y);
      sph_model_free(m);
    }
    assert_memory_equal(dy[0], dy[1], n * sizeof *dy[0]);
    free(dy[0]);
    free(dy[1]);
  }
}

static void test_rebuilds(void **state)
{
  (void)state;
  /* the Verlet list holds every pair within 2 max(h_a, h_b) + skin and is rebuilt before
   * 2 (displacement + growth of h_a) exceeds the skin: a larger skin rebuilds less often and
   * changes nothing (the kernel sums see the same pairs within 2 h_a, in the same order):
   * identical to the last bit, with h fixed and with h_a following J_a or lambda_max */
  const char *sm[] = {"sph.smoothing=fixed", "sph.smoothing=volume", "sph.smoothing=stretch"};
  for (int k = 0; k < 3; k++) {
    const char *s1[] = {"time.end=0.5", "sph.deformation=rate", "sph.skin=0.1", sm[k], NULL};
    const char *s2[] = {"time.end=0.5", "sph.deformation=rate", "sph.skin=0.6", sm[k], NULL};
    sph_series a, b;
    run(s1, &a);
    run(s2, &b);
    print_message("rebuilds (%s): skin 0.1 h: %ld, skin 0.6 h: %ld\n", sm[k], a.rebuilds, b.rebuilds);
    assert_true(a.rebuilds > b.rebuilds && b.rebuilds >= 1 && a.rebuilds > 2);
    for (int i = 0; i < a.nrows; i++)
      for (int j = SPH_UX; j <= SPH_E; j++)
        assert_true(col(&a, i, j) == col(&b, i, j));
    sph_series_free(&a);
    sph_series_free(&b);
  }
}

static void test_updated_move(void **state)
{
  (void)state;
  /* a move of the reference sets Xr = x and F_0 = F, so w = x - Xr = 0 and F_r = 1 exactly: F, and
   * with it U and the stress, are the same to the last bit before and after */
  sph_case c;
  const char *set[] = {"geometry.clamped=bottom", "sph.deformation=updated", "sph.particles=121", "sph.smoothing=volume",
                       "sph.update_stretch=1e-9", NULL};
  assert_int_equal(test_load(&c, test_base_case, set), 0);
  sph_model *m = test_model_alloc(&c, 11, 11);
  const int nb = m->nb;
  const size_t n = sph_model_state_size(m);
  double *y = calloc(n, sizeof *y), *F = malloc(4 * (size_t)nb * sizeof *F);
  assert_int_equal(sph_run_initial_state(&c, m, NULL, y), 0);
  for (int round = 0; round < 3; round++) {
    for (int a = 0; a < nb; a++)
      if (!m->lat->fixed[a]) {
        const double X = m->lat->X[2 * a], Y = m->lat->X[2 * a + 1];
        y[2 * a] += 0.04 * Y * sin(2 * X + round);
        y[2 * a + 1] += -0.03 * Y * Y * cos(X - round);
      }
    sph_model_deformation(m, y);
    memcpy(F, m->F, 4 * (size_t)nb * sizeof *F);
    double dD;
    assert_int_equal(sph_model_update_state(m, y, 1e-3, &dD), 0);
    assert_int_equal(m->timers.reference_updates, round + 1);
    sph_model_deformation(m, y);
    for (int i = 0; i < 4 * nb; i++)
      assert_true(m->F[i] == F[i]);
  }
  free(y);
  free(F);
  sph_model_free(m);
}

static void test_updated_without_moves(void **state)
{
  (void)state;
  /* with no move the updated form is the referential form: the same operator built from positions
   * (X_b - X_a) instead of lattice offsets, equal to rounding; swing at 441 to T = 1 with the
   * hourglass force: measured 2e-15 (u) and 6e-13 (sigma) of the amplitudes, the rounding of g grown
   * by the dynamics; asserted 1e-11 (a discrepancy of the operators would be O(h^2) = 1e-3) */
  const char *ref[] = {"time.end=1", "sph.operator=general", NULL};
  const char *upd[] = {"time.end=1", "sph.deformation=updated", "sph.update_stretch=1", NULL};
  sph_series a, b;
  run(ref, &a);
  run(upd, &b);
  assert_int_equal(a.nrows, b.nrows);
  double au, as, du, ds;
  series_difference(&a, &b, &au, &as, &du, &ds);
  print_message("updated form without moves: u %.3e of %.3f, sigma %.3e of %.3f, moves %ld\n", du, au, ds, as,
                b.reference_updates);
  assert_int_equal(b.reference_updates, 0);
  assert_true(du <= 1e-11 * au && ds <= 1e-11 * as);
  sph_series_free(&a);
  sph_series_free(&b);
}

/* The Verlet list of a moved 41 x 41 lattice (above SPH_OMP_MIN) with h per row, built on one thread and on
 * two (each thread its rows' lists): row a holds exactly the points within S max(h_a, h_b) + skin (by all
 * pairs), in index order, and the two builds agree entry for entry, with the same reverse entries and g */
static void test_verlet_threads(void **state)
{
  (void)state;
  const int clamp[4] = {0, 0, 0, 1};
  sph_lattice *l = sph_lattice_alloc(1, 1, 41, 41, clamp, 2);
  const int nb = l->n_body, n = l->n;
  assert_true(nb >= 1024);
  const double h0 = 1.3 * l->dx, S = sph_kernel_cubic.support, skin = 0.3 * h0;
  double *pos = malloc(2 * (size_t)n * sizeof *pos), *V = malloc((size_t)n * sizeof *V);
  double *hs = malloc((size_t)nb * sizeof *hs);
  for (int a = 0; a < n; a++) {
    const double X = l->X[2 * a], Y = l->X[2 * a + 1], q = a < nb ? 1.0 : 0.0;
    pos[2 * a] = X + q * 0.05 * Y * Y, pos[2 * a + 1] = Y + q * 0.02 * sin(3 * X);
    V[a] = l->V[a];
  }
  for (int a = 0; a < nb; a++)
    hs[a] = h0 * (1.0 + 0.1 * l->X[2 * a]);
  sph_verlet *v[2];
  const int threads = test_set_threads(1);
  for (int t = 0; t < 2; t++) {
    test_set_threads(t + 1);
    v[t] = sph_verlet_alloc(l, SPH_KERNEL_CORRECTED, &sph_kernel_cubic, h0, 0, skin);
    assert_int_equal(sph_verlet_update(v[t], pos, V, hs, NULL, NULL), 0);
  }
  test_set_threads(threads);
  const sph_operator *o1 = sph_verlet_operator(v[0]), *o2 = sph_verlet_operator(v[1]);
  for (int a = 0; a < nb; a++) {
    int e = o1->start[a];
    for (int j = 0; j < n; j++) { /* every point within the pair's radius, in index order, and no other */
      const double d0 = pos[2 * j] - pos[2 * a], d1 = pos[2 * j + 1] - pos[2 * a + 1];
      const double r = S * (j < nb ? fmax(hs[a], hs[j]) : hs[a]) + skin;
      if (d0 * d0 + d1 * d1 < r * r) {
        assert_true(e < o1->start[a + 1]);
        assert_int_equal(o1->idx[e++], j);
      }
    }
    assert_int_equal(e, o1->start[a + 1]);
  }
  assert_int_equal(o2->start[nb], o1->start[nb]);
  for (int a = 0; a <= nb; a++)
    assert_int_equal(o2->start[a], o1->start[a]);
  for (int e = 0; e < o1->start[nb]; e++) {
    assert_int_equal(o2->idx[e], o1->idx[e]);
    assert_int_equal(o2->reverse[e], o1->reverse[e]);
    assert_true(o2->g[2 * e] == o1->g[2 * e] && o2->g[2 * e + 1] == o1->g[2 * e + 1]);
  }
  sph_verlet_free(v[0]);
  sph_verlet_free(v[1]);
  free(pos);
  free(V);
  free(hs);
  sph_lattice_free(l);
}

/* The number of rows of op missing a point within S max(h_a, h_b) of pos (h_b = h_a for a layer point): 0 while
 * the list is up to date */
static int verlet_missing(const sph_lattice *l, const sph_operator *op, const double *pos, const double *hs, double h0)
{
  const int nb = l->n_body, n = l->n;
  const double S = sph_kernel_cubic.support;
  int missing = 0;
  for (int a = 0; a < nb; a++) {
    int e = op->start[a], all = 1;
    for (int j = 0; j < n; j++) {
      const double ha = hs ? hs[a] : h0, r = S * (j < nb && hs ? fmax(ha, hs[j]) : ha);
      const double d0 = pos[2 * j] - pos[2 * a], d1 = pos[2 * j + 1] - pos[2 * a + 1];
      while (e < op->start[a + 1] && op->idx[e] < j)
        e++;
      if (d0 * d0 + d1 * d1 < r * r && !(e < op->start[a + 1] && op->idx[e] == j))
        all = 0;
    }
    missing += !all;
  }
  return missing;
}

static void test_verlet_stale(void **state)
{
  (void)state;
  /* The staleness test of a 41 x 41 lattice with two layers at rest below it: after every one of 100 small
   * updates of a motion the lists hold every point within S max(h_a, h_b) (by all pairs), and they are
   * rebuilt no more often than the bound of each motion says.
   * - A translation of the body by 5 skins over the layers: the layers' d = 0, so the body's rows next to them
   *   see it whole, and the lists must be rebuilt at least once a skin: 5 <= builds - 1.
   * - A vertical compression d = (0, -g Y), g to 0.1: the pairs one list radius R apart approach by g R, the
   *   case a looser bound would miss first.
   * - A shear d = (g Y, 0), g to 0.2: in neighbouring cells of side D = 2 R, |d_a - d_b| <= rho_k + rho_k' +
   *   |c_k - c_k'| <= 2 g' D (g' since the build), so at most 1 + 0.2 (2 D) / skin + 1 builds, 8 here, where
   *   2 max |d - c| (g' H, H = 1) would rebuild every 0.3 h / H in g, 20 times by that formula, and 2 max |d|
   *   41 times.
   * - A slip along the grid's line Y = y0 + 3 D (y0 the lowest lattice point, D = 2 R with h fixed): the body
   *   above it moves by s, s to 3 skins: the cells on either side move rigidly (rho = 0), and only the centres'
   *   distance |c_k - c_k'| bounds |d_a - d_b| = s across; h fixed (the line moves with h_max).
   * - A contact: the body's upper half, lifted at the start so that its lowest row lies just inside the second
   *   cell row above the lower half's highest (the two halves' nearest points between D and 2 D apart, in cells
   *   that do not neighbour), comes down rigidly until it closes. Each half moves rigidly (rho = 0, equal
   *   centres), so only the far pairs' bound 2 max |d - c| + S h_max <= D can call for a build before the
   *   halves come within S h: at least 2 builds; without that bound, or with 2 D in its place, rows fall short.
   * Each with h fixed and with h_a per row (growing by 1 % of h over the motion). */
  const int clamp[4] = {1, 0, 0, 0};
  sph_lattice *l = sph_lattice_alloc(1, 1, 41, 41, clamp, 2);
  const int nb = l->n_body, n = l->n;
  const double h0 = 1.3 * l->dx, skin = 0.3 * h0, S = sph_kernel_cubic.support, D = 2.0 * (S * h0 + skin);
  double *pos = malloc(2 * (size_t)n * sizeof *pos), *hs = malloc((size_t)nb * sizeof *hs);
  double y0 = HUGE_VAL;
  for (int a = 0; a < n; a++)
    y0 = fmin(y0, l->X[2 * a + 1]);
  const double top = 0.5, gap = y0 + (floor((top - y0) / D) + 2.0) * D + 0.01 * l->dx - (top + l->dx);
  for (int motion = 0; motion < 5; motion++)
    for (int adaptive = 0; adaptive < 2 - (motion == 3); adaptive++) {
      sph_verlet *v = sph_verlet_alloc(l, SPH_KERNEL_CORRECTED, &sph_kernel_cubic, h0, 0, skin);
      int missing = 0;
      for (int t = 0; t <= 100; t++) {
        const double s = t / 100.0;
        for (int a = 0; a < n; a++) {
          const double X = l->X[2 * a], Y = l->X[2 * a + 1], q = a < nb ? 1.0 : 0.0;
          const double slip = Y > y0 + 3.0 * D ? 3.0 * skin * s : 0.0;
          const double d0 = motion == 0 ? 5.0 * skin * s : motion == 2 ? 0.2 * s * Y : motion == 3 ? slip : 0.0;
          const double lift = Y > top + 0.5 * l->dx ? gap * (1.0 - s) : 0.0;
          const double d1 = motion == 1 ? -0.1 * s * Y : motion == 4 ? lift : 0.0;
          pos[2 * a] = X + q * d0, pos[2 * a + 1] = Y + q * d1;
        }
        for (int a = 0; a < nb; a++)
          hs[a] = h0 * (1.0 + 0.01 * s * l->X[2 * a]);
        assert_int_equal(sph_verlet_update(v, pos, l->V, adaptive ? hs : NULL, NULL, NULL), 0);
        missing += verlet_missing(l, sph_verlet_operator(v), pos, adaptive ? hs : NULL, h0);
      }
      const long builds = sph_verlet_builds(v);
      print_message("motion %d, h %s: %ld builds, %d rows short\n", motion, adaptive ? "per row" : "fixed", builds,
                    missing);
      assert_int_equal(missing, 0);
      if (motion == 0)
        assert_true(builds >= 6);
      if (motion == 2)
        assert_true(builds <= 1 + (long)(0.2 * 2.0 * D / skin) + 1 && builds >= 2);
      if (motion == 3)
        assert_true(builds >= 3);
      if (motion == 4)
        assert_true(builds >= 2);
      sph_verlet_free(v);
    }
  free(pos);
  free(hs);
  sph_lattice_free(l);
}

static void test_verlet_nan(void **state)
{
  (void)state;
  /* A NaN position reaches a build of the list in a row the kernels skip (a band row's own row is not
   * evaluated, and its neighbours take r = NaN as beyond the support): the build says so, SPH_ENAN naming the
   * particle, first at the list's first build and then at a rebuild, instead of placing the point in no cell of
   * the staleness grid. */
  const int clamp[4] = {1, 0, 0, 0};
  sph_lattice *l = sph_lattice_alloc(1, 1, 11, 11, clamp, 2);
  const int nb = l->n_body, n = l->n, k = nb / 2;
  double *pos = malloc(2 * (size_t)n * sizeof *pos);
  unsigned char *skip = calloc((size_t)nb, 1);
  skip[k] = 1;
  for (int rebuild = 0; rebuild < 2; rebuild++) {
    sph_verlet *v = sph_verlet_alloc(l, SPH_KERNEL_CORRECTED, &sph_kernel_cubic, 1.3 * l->dx, 0, 0.1 * l->dx);
    sph_verlet_skip(v, skip);
    memcpy(pos, l->X, 2 * (size_t)n * sizeof *pos);
    if (rebuild) { /* a first build, then the body moved by 2 skins (a rebuild) with the NaN */
      assert_int_equal(sph_verlet_update(v, pos, l->V, NULL, NULL, NULL), 0);
      for (int a = 0; a < nb; a++)
        pos[2 * a] += 0.2 * l->dx;
    }
    pos[2 * k + 1] = NAN;
    assert_int_equal(sph_verlet_update(v, pos, l->V, NULL, NULL, NULL), SPH_ENAN);
    char want[64];
    snprintf(want, sizeof want, "current position of particle %d", k);
    assert_non_null(strstr(sph_error_message(), want));
    sph_verlet_free(v);
  }
  free(skip);
  free(pos);
  sph_lattice_free(l);
}

static void test_rows_pipeline(void **state)
{
  (void)state;
  /* The rate form's adjoint force two ways: gathered by rows, a right-hand side that builds the kernels
   * evaluating each row's force as soon as the rows it reads are evaluated (rate_rows_force), and by the rows
   * that hold its terms (rate_scatter_force: each thread its range in index order, the terms to the rows near
   * another range set aside and taken after a barrier; rate_scatter_min 0 forces it). A 41 x 41 body (above
   * SPH_OMP_MIN) on 1, 2 and 3 threads (the middle one on 3 has neighbours on both sides) and on 10 (ranges
   * shorter than twice the reach of 84 rows: all rows first, then the forces, or the terms on one thread),
   * with rate_kernels = rhs (every right-hand side builds) and step (the second right-hand side on the
   * first's kernels): du/dt, dv/dt and dF/dt the same to the last bit as the gathered force's on one thread
   * at the second of two states (a force read before its rows would see the first state's), dW_hg/dt to
   * rounding: the threads' partial sums regroup the same nb terms, nb eps = 2e-13 of their absolute sum,
   * asserted 1e-12 of the value (measured 1.4e-15 of it; on one thread the same bit for bit), with the band
   * (the mixed force), the hourglass force by the stencil, by the reference lists, and none. */
  const char *cfg[][3] = {{"sph.referential_band=0.13", "sph.referential_band_unit=length", "sph.hourglass=force"},
                          {"sph.referential_band=0", "sph.operator=auto", "sph.hourglass=force"},
                          {"sph.referential_band=0", "sph.operator=general", "sph.hourglass=force"},
                          {"sph.referential_band=0", "sph.operator=auto", "sph.hourglass=off"}};
  const char *kernels[] = {"sph.rate_kernels=rhs", "sph.rate_kernels=step"};
  const int threads[] = {1, 2, 3, 10}, before = test_set_threads(1);
  for (int k = 0; k < 8; k++) {
    double *d1 = NULL;
    size_t n = 0, iw = 0;
    for (int scatter = 0; scatter < 2; scatter++)
      for (int t = 0; t < 4; t++) {
        test_set_threads(threads[t]);
        sph_case c;
        const char *set[] = {"sph.deformation=rate", "sph.smoothing=volume", "sph.particles=1681", cfg[k / 2][0],
                             cfg[k / 2][1], cfg[k / 2][2], kernels[k % 2], NULL};
        assert_int_equal(test_load(&c, test_base_case, set), 0);
        sph_physics p;
        assert_int_equal(sph_run_physics(&c, &p), 0);
        p.rate_scatter_min = scatter ? 0 : INT_MAX;
        sph_model *m = sph_model_alloc(&p, 41, 41);
        assert_non_null(m);
        n = sph_model_state_size(m), iw = m->whg_index;
        double *y = calloc(n, sizeof *y), *dy = calloc(n, sizeof *dy);
        shifted_state(m, 0.0, y);
        assert_int_equal(sph_model_rhs(0, y, dy, m), 0);
        shifted_state(m, 0.02, y);
        assert_int_equal(sph_model_rhs(0, y, dy, m), 0);
        if (!d1)
          d1 = dy;
        else {
          print_message("%s, %s, %s, %d threads: dW_hg/dt %.17g against %.17g\n", cfg[k / 2][2], kernels[k % 2],
                        scatter ? "scattered" : "gathered", threads[t], dy[iw], d1[iw]);
          assert_memory_equal(dy, d1, iw * sizeof *dy);
          assert_true(fabs(dy[iw] - d1[iw]) <= 1e-12 * fabs(d1[iw]));
          if (threads[t] == 1)
            assert_true(dy[iw] == d1[iw]);
          free(dy);
        }
        free(y);
        sph_model_free(m);
      }
    free(d1);
  }
  test_set_threads(before);
}

static void test_verlet_rows(void **state)
{
  (void)state;
  /* the current operator, four rows side by side with every entry of the lists (verlet_rows), against
   * each row's pairs within S h_a corrected one row at a time (sph_correct_given), on a moved lattice
   * with h fixed and per row: the same numbers to the last bit (the same operations in the same order;
   * the pairs beyond S h_a and the padding add exact zeros); S, G = sum w_b (x) g_ab and the transposed
   * entries likewise */
  const int clamp[4] = {0, 0, 1, 0};
  sph_lattice *l = sph_lattice_alloc(1, 1, 13, 11, clamp, 2);
  const int nb = l->n_body, n = l->n;
  const double h0 = 1.3 * l->dx, S = sph_kernel_cubic.support;
  double *pos = malloc(2 * (size_t)n * sizeof *pos), *V = malloc((size_t)n * sizeof *V);
  double *hs = malloc((size_t)nb * sizeof *hs), *w = malloc(2 * (size_t)nb * sizeof *w);
  double *G = malloc(4 * (size_t)nb * sizeof *G);
  for (int a = 0; a < n; a++) { /* a smooth shear and swelling of the body, the layers at rest */
    const double X = l->X[2 * a], Y = l->X[2 * a + 1], q = a < nb ? 1.0 : 0.0;
    pos[2 * a] = X + q * 0.05 * Y * Y, pos[2 * a + 1] = Y + q * 0.02 * sin(3 * X);
    V[a] = l->V[a] * (1.0 + q * 0.1 * X);
  }
  for (int a = 0; a < nb; a++)
    hs[a] = h0 * (1.0 + 0.1 * l->X[2 * a]), w[2 * a] = cos(a), w[2 * a + 1] = sin(2.0 * a);
  for (int adaptive = 0; adaptive < 2; adaptive++) {
    sph_verlet *v = sph_verlet_alloc(l, SPH_KERNEL_CORRECTED, &sph_kernel_cubic, h0, 0, 0.3 * h0);
    const double *h = adaptive ? hs : NULL;
    assert_int_equal(sph_verlet_update(v, pos, V, h, w, G), 0);
    const sph_operator *op = sph_verlet_operator(v);
    for (int a = 0; a < nb; a++) {
      const double ha = h ? h[a] : h0, R2 = S * S * ha * ha, hinv = 1.0 / ha;
      double xb[2 * 64], Vb[64], Wt[64], gW[2 * 64], s0 = 0, s1 = 0, Ga[4] = {0, 0, 0, 0};
      int map[64], k = 0;
      for (int e = op->start[a]; e < op->start[a + 1]; e++) {
        const int j = op->idx[e];
        const double d0 = pos[2 * a] - pos[2 * j], d1 = pos[2 * a + 1] - pos[2 * j + 1], d2 = d0 * d0 + d1 * d1;
        if (d2 >= R2)
          continue;
        assert_true(k < 64);
        double dwr;
        sph_kernel_w_dwr(&sph_kernel_cubic, hinv, sqrt(d2), &Wt[k], &dwr);
        xb[2 * k] = pos[2 * j], xb[2 * k + 1] = pos[2 * j + 1], Vb[k] = V[j];
        gW[2 * k] = dwr * d0, gW[2 * k + 1] = dwr * d1;
        map[k++] = e;
      }
      assert_int_equal(sph_correct_given(pos + 2 * a, (size_t)k, xb, Vb, Wt, gW), 0);
      int i = 0;
      for (int e = op->start[a]; e < op->start[a + 1]; e++) {
        const int j = op->idx[e], within = i < k && map[i] == e;
        const double g0 = within && j != a ? Vb[i] * gW[2 * i] : 0.0, g1 = within && j != a ? Vb[i] * gW[2 * i + 1] : 0.0;
        i += within;
        assert_true(op->g[2 * e] == g0 && op->g[2 * e + 1] == g1);
        if (within && j != a)
          s0 += g0, s1 += g1;
        if (j < nb) {
          Ga[0] += w[2 * j] * op->g[2 * e], Ga[1] += w[2 * j] * op->g[2 * e + 1];
          Ga[2] += w[2 * j + 1] * op->g[2 * e], Ga[3] += w[2 * j + 1] * op->g[2 * e + 1];
        }
        const int f = op->reverse[e];
        assert_true(op->g_transposed[2 * e] == (f >= 0 ? op->g[2 * f] : 0.0));
        assert_true(op->g_transposed[2 * e + 1] == (f >= 0 ? op->g[2 * f + 1] : 0.0));
      }
      assert_true(op->S[2 * a] == s0 && op->S[2 * a + 1] == s1);
      for (int q = 0; q < 4; q++)
        assert_true(G[4 * a + q] == Ga[q]);
    }
    sph_verlet_free(v);
  }
  free(pos), free(V), free(hs), free(w), free(G);
  sph_lattice_free(l);
}

/* The adjoint force by the rows that hold its terms (sph_force_scatter_rows, sph_force_scatter_finish) against
 * the force gathered over each row with g_transposed (sph_force_adjoint_gradient, sph_force_adjoint_mixed), on a
 * moved 13 x 11 lattice with two layers, h per row and three rows skipped (the band's zeros): du/dt, dv/dt, G
 * and each row's v . f_hg the same to the last bit (the same terms in the same order), with the hourglass
 * force given, with the reference lists' stress (mixed) beside it, and with the terms to the rows below 70, or
 * to those from 70 on, set aside (exactly those: their count) and replayed after the others (sph_force_aside,
 * as rate_scatter_force does at the ranges' ends). dW_hg/dt: the
 * gather's sum of the rows in order, the same bit for bit. */
static void test_scatter_force(void **state)
{
  (void)state;
  const int clamp[4] = {1, 0, 0, 0};
  sph_lattice *l = sph_lattice_alloc(1, 1, 13, 11, clamp, 2);
  const int nb = l->n_body, n = l->n, split = 70;
  const double h0 = 1.3 * l->dx;
  sph_operator *ref = sph_operator_reference_alloc(l, SPH_KERNEL_CORRECTED, &sph_kernel_cubic, h0, 0, 1);
  assert_non_null(ref);
  double *pos = malloc(2 * (size_t)n * sizeof *pos), *V = malloc((size_t)n * sizeof *V);
  double *hs = malloc((size_t)nb * sizeof *hs), *w = malloc(2 * (size_t)nb * sizeof *w);
  double *T = malloc(4 * (size_t)nb * sizeof *T), *Tref = malloc(4 * (size_t)nb * sizeof *Tref);
  double *hg = malloc(2 * (size_t)nb * sizeof *hg), *mass = malloc((size_t)nb * sizeof *mass);
  double *G1 = malloc(4 * (size_t)nb * sizeof *G1), *G2 = malloc(4 * (size_t)nb * sizeof *G2);
  double *acc = malloc(4 * (size_t)nb * sizeof *acc), *vhg = malloc((size_t)nb * sizeof *vhg);
  double *dy1 = calloc(4 * (size_t)nb + 1, sizeof *dy1), *dy2 = calloc(4 * (size_t)nb + 1, sizeof *dy2);
  unsigned char *skip = calloc((size_t)nb, 1);
  skip[5] = skip[6] = skip[40] = 1;
  for (int a = 0; a < n; a++) {
    const double X = l->X[2 * a], Y = l->X[2 * a + 1], q = a < nb ? 1.0 : 0.0;
    pos[2 * a] = X + q * 0.05 * Y * Y, pos[2 * a + 1] = Y + q * 0.02 * sin(3 * X);
    V[a] = l->V[a] * (1.0 + q * 0.1 * X);
  }
  for (int a = 0; a < nb; a++) {
    hs[a] = h0 * (1.0 + 0.1 * l->X[2 * a]), w[2 * a] = cos(a), w[2 * a + 1] = sin(2.0 * a);
    hg[2 * a] = 0.01 * cos(3.0 * a), hg[2 * a + 1] = 0.01 * sin(5.0 * a), mass[a] = 1.0 + 0.01 * a;
    for (int q = 0; q < 4; q++)
      T[4 * a + q] = skip[a] ? 0.0 : sin(1.0 + a + 7.0 * q), Tref[4 * a + q] = skip[a] ? cos(a + 3.0 * q) : 0.0;
  }
  sph_verlet *v = sph_verlet_alloc(l, SPH_KERNEL_CORRECTED, &sph_kernel_cubic, h0, 0, 0.3 * h0);
  sph_verlet_skip(v, skip);
  assert_int_equal(sph_verlet_update(v, pos, V, hs, NULL, NULL), 0);
  const sph_operator *op = sph_verlet_operator(v);
  const sph_force_terms cur = {.nb = nb, .op = op, .T = T, .V = V, .ref = ref, .hg_force = hg, .x = pos,
                               .mass = mass, .fixed = l->fixed};
  sph_force_terms band = cur;
  band.op = ref, band.T = Tref;
  sph_force_aside aside = {0};
  size_t n_below = 0, n_above = 0; /* the body entries of all rows whose target is below split, and the others */
  for (int a = 0; a < nb; a++)
    for (const int *e = op->idx + op->start[a], *end = sph_operator_body_end(op, a, nb); e < end; e++)
      *e < split ? n_below++ : n_above++;
  for (int mixed = 0; mixed < 2; mixed++)
    for (int passes = 1; passes <= 3; passes++) {
      const double whg = mixed ? sph_force_adjoint_mixed(&cur, &band, w, dy1, G1) : sph_force_adjoint_gradient(&cur, w, dy1, G1);
      memset(acc, 0, 4 * (size_t)nb * sizeof *acc);
      if (passes == 1)
        sph_force_scatter_rows(op, T, nb, 0, nb, 0, nb, acc, w, G2, NULL, NULL);
      else { /* the terms to the rows below split (2) or from split on (3) set aside, exactly those, then replayed */
        assert_int_equal(sph_force_aside_reserve(&aside, (size_t)op->start[nb]), 0);
        if (passes == 2)
          sph_force_scatter_rows(op, T, nb, 0, nb, split, nb, acc, w, G2, &aside, NULL);
        else
          sph_force_scatter_rows(op, T, nb, 0, nb, 0, split, acc, w, G2, NULL, &aside);
        assert_int_equal(aside.n, passes == 2 ? n_below : n_above);
        sph_force_scatter_replay(&aside, acc);
      }
      sph_force_scatter_finish(&cur, mixed ? &band : NULL, acc, w, dy2, 0, nb, vhg);
      double whg2 = 0.0;
      for (int c = 0; c < nb; c++)
        whg2 -= vhg[c];
      assert_memory_equal(dy1, dy2, 4 * (size_t)nb * sizeof *dy1);
      assert_memory_equal(G1, G2, 4 * (size_t)nb * sizeof *G1);
      assert_true(whg2 == whg);
    }
  sph_force_aside_free(&aside);
  sph_verlet_free(v);
  sph_operator_free(ref);
  free(pos), free(V), free(hs), free(w), free(T), free(Tref), free(hg), free(mass), free(G1), free(G2), free(acc);
  free(vhg), free(dy1), free(dy2), free(skip);
  sph_lattice_free(l);
}

int main(void)
{
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_expm),         cmocka_unit_test(test_affine_history),
      cmocka_unit_test(test_power_balance), cmocka_unit_test(test_layers_power_balance),
      cmocka_unit_test(test_kernels_per_step),
      cmocka_unit_test(test_first_inverted),
      cmocka_unit_test(test_swing_rate_vs_referential),
      cmocka_unit_test(test_rebuilds),      cmocka_unit_test(test_updated_power_balance),
      cmocka_unit_test(test_updated_move),  cmocka_unit_test(test_updated_without_moves),
      cmocka_unit_test(test_verlet_rows),  cmocka_unit_test(test_scatter_force), cmocka_unit_test(test_verlet_threads),  cmocka_unit_test(test_verlet_stale),
      cmocka_unit_test(test_verlet_nan),    cmocka_unit_test(test_rows_pipeline),  cmocka_unit_test(test_band_power_balance),
      cmocka_unit_test(test_band_limits),    cmocka_unit_test(test_band_unit),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
