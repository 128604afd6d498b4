/* The discrete operators: patch test, force = -dU/du, momentum and angular momentum. */
#include "test_util.h"

#include <math.h>

#include "sph_model.h"
#include "sph_rk3.h"

/* A free 16 x 11 rectangle (dx = 0.1) with the given kernel and hourglass mode. */
static sph_model *free_model(sph_case *c, const char *kernel, const char *hg)
{
  char k[64], h[64];
  snprintf(k, sizeof k, "sph.kernel=%s", kernel);
  snprintf(h, sizeof h, "sph.hourglass=%s", hg);
  const char *set[] = {"geometry.W=1.5", "geometry.clamped=none", "sph.particles=176", "probes.displacement=1.5,1",
                       k, h, NULL};
  assert_int_equal(test_load(c, test_base_case, set), 0);
  sph_model *m = test_model_alloc(c, 16, 11);
  assert_non_null(m);
  return m;
}

static const double A[4] = {0.1, 0.3, -0.2, 0.05};

static void affine(const sph_model *m, double *y, double rot)
{
  const int nb = m->nb;
  memset(y, 0, sph_model_state_size(m) * sizeof *y);
  for (int a = 0; a < nb; a++) {
    const double X = m->lat->X[2 * a], Y = m->lat->X[2 * a + 1];
    y[2 * a] = A[0] * X + A[1] * Y + 0.7;
    y[2 * a + 1] = A[2] * X + A[3] * Y - 0.2;
    /* a smooth non-affine part and a rigid rotation in the velocity */
    y[2 * a] += rot * 0.02 * sin(3 * X + 2 * Y);
    y[2 * a + 1] += rot * 0.03 * cos(2 * X - Y);
    y[2 * nb + 2 * a] = -rot * (Y - 0.5);
    y[2 * nb + 2 * a + 1] = rot * (X - 0.75) + rot * 0.1 * sin(M_PI * X);
  }
}

static void test_patch(void **state)
{
  (void)state;
  sph_case c;
  const char *kernels[] = {"corrected", "corrected-fd", "standard"};
  for (int k = 0; k < 3; k++) {
    sph_model *m = free_model(&c, kernels[k], "off");
    double *y = malloc(sph_model_state_size(m) * sizeof *y);
    affine(m, y, 0.0);
    sph_model_deformation(m, y);
    double e = 0;
    for (int a = 0; a < m->nb; a++)
      for (int i = 0; i < 4; i++)
        e = fmax(e, fabs(m->F[4 * a + i] - (A[i] + (i == 0 || i == 3))));
    /* corrected: linear completeness is exact, rounding of ~20 terms of size |u| |g| ~ 10: 1e-12;
     * corrected-fd: the gradient has an O(dh) = O(1e-6 h) error, times |u|/h: 1e-4;
     * standard: fails at the edges by O(|u|) */
    if (k == 0)
      assert_true(e <= 1e-12);
    else if (k == 1)
      assert_true(e <= 1e-4);
    else
      assert_true(e > 0.1);
    free(y);
    sph_model_free(m);
  }
}

static double energy(sph_model *m, const double *y)
{
  sph_diag d;
  assert_int_equal(sph_model_diagnose(m, y, &d), 0);
  return d.U + d.Uhg;
}

/* |f_j + dU/du_j| with dU/du_j by central differences (eps = 1e-6) at state y, dy = rhs(y) */
static double fd_force_mismatch(sph_model *m, double *y, const double *dy, int j)
{
  const double eps = 1e-6, u0 = y[j];
  y[j] = u0 + eps;
  const double Up = energy(m, y);
  y[j] = u0 - eps;
  const double Um = energy(m, y);
  y[j] = u0;
  return fabs(m->mass[j / 2] * dy[2 * m->nb + j] + (Up - Um) / (2 * eps));
}

static void test_force_is_energy_gradient(void **state)
{
  (void)state;
  sph_case c;
  const char *cfg[][2] = {{"corrected", "off"}, {"standard", "off"}, {"corrected", "penalty"}, {"standard", "penalty"}};
  for (int k = 0; k < 4; k++) {
    sph_model *m = free_model(&c, cfg[k][0], cfg[k][1]);
    const size_t n = sph_model_state_size(m);
    double *y = malloc(n * sizeof *y), *dy = malloc(n * sizeof *dy);
    affine(m, y, 1.0);
    /* random-looking perturbation at the scale of dx/10 to excite zero-energy modes too */
    for (int a = 0; a < m->nb; a++) {
      y[2 * a] += 0.01 * sin(12.9898 * a);
      y[2 * a + 1] += 0.01 * cos(78.233 * a);
    }
    assert_int_equal(sph_model_rhs(0, y, dy, m), 0);
    double fmax_ = 0;
    for (int a = 0; a < m->nb; a++)
      fmax_ = fmax(fmax_, m->mass[a] * fmax(fabs(dy[2 * m->nb + 2 * a]), fabs(dy[2 * m->nb + 2 * a + 1])));
    /* interior, edge, corner and near-edge particles */
    const int probe[] = {5 * 16 + 7, 3, 0, 175, 16 + 1, 10 * 16 + 8};
    /* central differences: O(eps^2) truncation ~ 1e-12, rounding 1e-16 U / eps ~ 1e-13 against
     * forces ~ 1e-3: 1e-6 relative to the largest force is generous yet sharp (an error in one
     * pairing term is O(1) relative) */
    for (size_t p = 0; p < sizeof probe / sizeof probe[0]; p++)
      for (int i = 0; i < 2; i++)
        assert_true(fd_force_mismatch(m, y, dy, 2 * probe[p] + i) < 1e-6 * fmax_);
    free(y);
    free(dy);
    sph_model_free(m);
  }
}

static void test_clamp_layers(void **state)
{
  (void)state;
  /* bottom clamped with two fixed rows outside: the rows enter the kernel sums, not the energy.
   * For u = (a Y, b Y) above the clamp the fixed rows (u = 0) make a kink at Y = 0, so F is exact
   * only beyond their reach (Y >= 2h); the forces on free particles are still -dU/du */
  sph_case c;
  const char *set[] = {"geometry.W=1.5", "sph.particles=176", "probes.displacement=1.5,1", "sph.clamp_layers=2",
                       "sph.hourglass=penalty", NULL};
  assert_int_equal(test_load(&c, test_base_case, set), 0);
  sph_model *m = test_model_alloc(&c, 16, 11);
  assert_non_null(m);
  assert_int_equal(m->lat->n, 176 + 2 * 16);
  const size_t n = sph_model_state_size(m);
  double *y = calloc(n, sizeof *y), *dy = malloc(n * sizeof *dy);
  for (int a = 0; a < m->nb; a++) {
    y[2 * a] = 0.3 * m->lat->X[2 * a + 1];
    y[2 * a + 1] = -0.1 * m->lat->X[2 * a + 1];
  }
  sph_model_deformation(m, y);
  /* exact to rounding beyond 2h (see test_patch), visibly not within reach of the fixed rows */
  double near = 0;
  for (int a = 0; a < m->nb; a++) {
    const double e = fmax(fmax(fabs(m->F[4 * a] - 1.0), fabs(m->F[4 * a + 1] - 0.3)),
                          fmax(fabs(m->F[4 * a + 2]), fabs(m->F[4 * a + 3] - 0.9)));
    if (m->lat->X[2 * a + 1] >= 2 * m->h)
      assert_true(e < 1e-12);
    else if (!m->lat->fixed[a])
      near = fmax(near, e);
  }
  assert_true(near > 1e-3);
  for (int a = 16; a < m->nb; a++) {
    y[2 * a] += 0.01 * sin(12.9898 * a);
    y[2 * a + 1] += 0.01 * cos(78.233 * a);
  }
  assert_int_equal(sph_model_rhs(0, y, dy, m), 0);
  double fm = 0;
  for (int a = 0; a < m->nb; a++)
    fm = fmax(fm, m->mass[a] * fmax(fabs(dy[2 * m->nb + 2 * a]), fabs(dy[2 * m->nb + 2 * a + 1])));
  const int probe[] = {16 + 0, 16 + 7, 32 + 15, 5 * 16 + 3};
  for (size_t p = 0; p < sizeof probe / sizeof probe[0]; p++) /* tolerance as in test_force_is_energy_gradient */
    for (int i = 0; i < 2; i++)
      assert_true(fd_force_mismatch(m, y, dy, 2 * probe[p] + i) < 1e-6 * fm);
  /* clamped particles do not move */
  for (int a = 0; a < 16; a++)
    assert_true(dy[2 * a] == 0 && dy[2 * m->nb + 2 * a] == 0 && dy[2 * m->nb + 2 * a + 1] == 0);
  free(y);
  free(dy);
  sph_model_free(m);
}

static void test_collocation_not_conservative(void **state)
{
  (void)state;
  /* the paper's literal reading of eq. (5), f_a = V_a Div P(X_a), is not the gradient of U: at the
   * perturbed state of test_force_is_energy_gradient it misses -dU/du by O(1) of the largest force */
  sph_case c;
  const char *set[] = {"geometry.W=1.5", "geometry.clamped=none", "sph.particles=176", "probes.displacement=1.5,1",
                       "sph.hourglass=off", "sph.force=collocation", NULL};
  assert_int_equal(test_load(&c, test_base_case, set), 0);
  sph_model *m = test_model_alloc(&c, 16, 11);
  const size_t n = sph_model_state_size(m);
  double *y = malloc(n * sizeof *y), *dy = malloc(n * sizeof *dy);
  affine(m, y, 1.0);
  for (int a = 0; a < m->nb; a++) {
    y[2 * a] += 0.01 * sin(12.9898 * a);
    y[2 * a + 1] += 0.01 * cos(78.233 * a);
  }
  assert_int_equal(sph_model_rhs(0, y, dy, m), 0);
  double worst = 0, fm = 0;
  for (int j = 0; j < 2 * m->nb; j++) {
    worst = fmax(worst, fd_force_mismatch(m, y, dy, j));
    fm = fmax(fm, fabs(m->mass[j / 2] * dy[2 * m->nb + j]));
  }
  assert_true(worst > 0.1 * fm);
  free(y);
  free(dy);
  sph_model_free(m);
}

static void totals(const sph_model *m, const double *y, const double *dy, double *fx, double *fy, double *mz,
                   double *fabs_sum)
{
  *fx = *fy = *mz = *fabs_sum = 0;
  for (int a = 0; a < m->nb; a++) {
    const double f0 = m->mass[a] * dy[2 * m->nb + 2 * a], f1 = m->mass[a] * dy[2 * m->nb + 2 * a + 1];
    const double x0 = m->lat->X[2 * a] + y[2 * a], x1 = m->lat->X[2 * a + 1] + y[2 * a + 1];
    *fx += f0;
    *fy += f1;
    *mz += x0 * f1 - x1 * f0;
    *fabs_sum += fabs(f0) + fabs(f1);
  }
}

static void test_free_body_forces_balance(void **state)
{
  (void)state;
  sph_case c;
  const char *cfg[][2] = {{"corrected", "off"}, {"corrected", "force"}, {"corrected", "penalty"}, {"corrected-fd", "force"},
                          {"standard", "off"}};
  for (int k = 0; k < 5; k++) {
    sph_model *m = free_model(&c, cfg[k][0], cfg[k][1]);
    const size_t n = sph_model_state_size(m);
    double *y = malloc(n * sizeof *y), *dy = malloc(n * sizeof *dy);
    affine(m, y, 1.0);
    /* a rigid rotation by 0.8 rad on top */
    for (int a = 0; a < m->nb; a++) {
      const double x0 = m->lat->X[2 * a] + y[2 * a], x1 = m->lat->X[2 * a + 1] + y[2 * a + 1];
      y[2 * a] = cos(0.8) * x0 - sin(0.8) * x1 - m->lat->X[2 * a];
      y[2 * a + 1] = sin(0.8) * x0 + cos(0.8) * x1 - m->lat->X[2 * a + 1];
    }
    assert_int_equal(sph_model_rhs(0, y, dy, m), 0);
    double fx, fy, mz, fs;
    totals(m, y, dy, &fx, &fy, &mz, &fs);
    /* sum of forces: the operator's rows and columns cancel exactly in exact arithmetic, for any
     * kernel: rounding of 176 x 20 terms, 1e-13 relative to sum |f| */
    assert_true(fabs(fx) < 1e-13 * fs && fabs(fy) < 1e-13 * fs);
    /* moment: zero for linearly complete kernels (symmetric Kirchhoff stress; pair forces along
     * x_ab; objective penalty), to rounding with lever arms ~1: 1e-12; the forward-difference
     * gradient is complete only to O(dh) = 1e-6 h: 1e-5 relative; standard: not zero */
    if (k < 3)
      assert_true(fabs(mz) < 1e-12 * fs);
    else if (k == 3)
      assert_true(fabs(mz) < 1e-5 * fs);
    else
      assert_true(fabs(mz) > 1e-4 * fs);
    free(y);
    free(dy);
    sph_model_free(m);
  }
}

/* Runs the spinning free body to T with fixed dt; returns the changes of P and L. */
static void spin_run(double dt, double T, double *dP, double *dL, double *Pscale)
{
  sph_case c;
  sph_model *m = free_model(&c, "corrected", "force");
  const size_t n = sph_model_state_size(m);
  double *y = malloc(n * sizeof *y);
  sph_rk3_workspace *w = sph_rk3_alloc(n);
  affine(m, y, 1.0);
  sph_diag d0, d1;
  assert_int_equal(sph_model_diagnose(m, y, &d0), 0);
  const int steps = (int)lround(T / dt);
  double ps = 0;
  for (int a = 0; a < m->nb; a++)
    ps += m->mass[a] * hypot(y[2 * m->nb + 2 * a], y[2 * m->nb + 2 * a + 1]);
  *dP = *dL = 0;
  for (int s = 0; s < steps; s++) {
    assert_int_equal(sph_rk3_step(w, sph_model_rhs, sph_model_euler(m), m, s * dt, dt, y), 0);
    assert_int_equal(sph_model_diagnose(m, y, &d1), 0);
    *dP = fmax(*dP, hypot(d1.Px - d0.Px, d1.Py - d0.Py));
    *dL = fmax(*dL, fabs(d1.Lz - d0.Lz) / fabs(d0.Lz)); /* max over the run: the drift can change sign */
  }
  *Pscale = ps;
  sph_rk3_free(w);
  free(y);
  sph_model_free(m);
}

static void test_free_body_momentum(void **state)
{
  (void)state;
  double dP1, dL1, dP2, dL2, ps;
  spin_run(0.001, 0.4, &dP1, &dL1, &ps);
  spin_run(0.0005, 0.4, &dP2, &dL2, &ps);
  /* linear momentum: RK3 preserves linear invariants, forces sum to zero: rounding, 1e-13 */
  assert_true(dP1 < 1e-13 * ps && dP2 < 1e-13 * ps);
  /* angular momentum is quadratic: RK3 changes it at O(dt^3); halving dt divides the drift by 8
   * (accepted 6..10: higher-order terms at these CFL numbers), and the drift is above rounding */
  print_message("angular momentum drift %.3e at dt = 0.001, %.3e at 0.0005, ratio %.2f\n", dL1, dL2, dL1 / dL2);
  assert_true(dL1 > 1e-12);
  assert_true(dL1 / dL2 > 6.0 && dL1 / dL2 < 10.0);
}

int main(void)
{
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_patch),
      cmocka_unit_test(test_force_is_energy_gradient),
      cmocka_unit_test(test_free_body_forces_balance),
      cmocka_unit_test(test_free_body_momentum),
      cmocka_unit_test(test_clamp_layers),
      cmocka_unit_test(test_collocation_not_conservative),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
