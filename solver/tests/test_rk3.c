/* The SSP-RK3 integrator (sph_rk3.h) on linear systems, where its step is known in closed form. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include <cmocka.h>

#include "sph_rk3.h"

/* y' = A y, A the 3 x 3 matrix of the parameters, on every consecutive triple of the state */
static int linear_rhs(double t, const double *y, double *dydt, void *params)
{
  (void)t;
  const double *A = params;
  for (int b = 0; b < 4; b++)
    for (int i = 0; i < 3; i++)
      dydt[3 * b + i] = A[3 * i] * y[3 * b] + A[3 * i + 1] * y[3 * b + 1] + A[3 * i + 2] * y[3 * b + 2];
  return 0;
}

/* The forward-Euler substep given explicitly: the same numbers as without it */
static void linear_euler(double dt, const double *y, const double *k, double *out, void *params)
{
  (void)params;
  for (int i = 0; i < 12; i++)
    out[i] = 1.0 * y[i] + dt * k[i];
}

/* A f(t, y) that fails at its second call */
static int failing_rhs(double t, const double *y, double *dydt, void *params)
{
  int *calls = params;
  return ++*calls == 2 ? 7 : linear_rhs(t, y, dydt, (double[9]){0.1, 0, 0, 0, 0.1, 0, 0, 0, 0.1});
}

static void test_linear_step(void **state)
{
  (void)state;
  /* On y' = A y, SSP-RK3 (three stages, order 3) is exactly y <- (1 + h A + h^2 A^2 / 2 + h^3 A^3 / 6) y,
   * whatever the stage arrangement: with |h A| <= 0.5 and |y| ~ 1 the two differ by rounding only, a few
   * eps times the terms: 1e-14 relative. With the Euler function, with the state split in segments (the
   * vector updates by segment), and with the step in one parallel region (one thread: the test's
   * OMP_NUM_THREADS), the same numbers bit for bit. */
  const double A[9] = {-0.3, 1.1, 0.2, -1.0, -0.1, 0.4, 0.05, -0.6, -0.2}, h = 0.4;
  double y0[12], want[12];
  for (int i = 0; i < 12; i++)
    y0[i] = cos(1.0 + 2.0 * i);
  for (int b = 0; b < 4; b++) { /* the Taylor polynomial by Horner: p = y + hA (y + hA/2 (y + hA/3 y)) */
    double p[3], q[3];
    for (int i = 0; i < 3; i++)
      p[i] = y0[3 * b + i];
    for (int m = 3; m >= 1; m--) {
      for (int i = 0; i < 3; i++)
        q[i] = y0[3 * b + i] + h / m * (A[3 * i] * p[0] + A[3 * i + 1] * p[1] + A[3 * i + 2] * p[2]);
      for (int i = 0; i < 3; i++)
        p[i] = q[i];
    }
    for (int i = 0; i < 3; i++)
      want[3 * b + i] = p[i];
  }
  double first[12];
  for (int variant = 0; variant < 4; variant++) {
    sph_rk3_workspace *w = sph_rk3_alloc(12);
    assert_non_null(w);
    if (variant >= 2) { /* two segments of 2 x 2 x 1 and 2 x 2 x 2 entries, no scalars; 3: in one parallel region */
      const sph_rk3_split s = {.units = 2, .per_unit = 2, .nseg = 2, .width = {1, 2}, .team = variant == 3};
      assert_int_equal(sph_rk3_split_set(w, &s), 0);
    }
    double y[12];
    for (int i = 0; i < 12; i++)
      y[i] = y0[i];
    assert_int_equal(sph_rk3_step(w, linear_rhs, variant == 1 ? linear_euler : NULL, (void *)A, 0.0, h, y), 0);
    for (int i = 0; i < 12; i++)
      assert_true(fabs(y[i] - want[i]) <= 1e-14 * (fabs(want[i]) + 1.0));
    if (variant == 0)
      for (int i = 0; i < 12; i++)
        first[i] = y[i];
    else
      assert_memory_equal(y, first, sizeof y);
    sph_rk3_free(w);
  }
}

static void test_split_errors(void **state)
{
  (void)state;
  /* a split whose segments do not fit in the state, or with no segment, is refused; f's error is returned */
  sph_rk3_workspace *w = sph_rk3_alloc(12);
  const sph_rk3_split too_long = {.units = 3, .per_unit = 2, .nseg = 1, .width = {3}};
  const sph_rk3_split none = {.units = 3, .per_unit = 2, .nseg = 0};
  assert_int_not_equal(sph_rk3_split_set(w, &too_long), 0);
  assert_int_not_equal(sph_rk3_split_set(w, &none), 0);
  double y[12] = {0};
  int calls = 0;
  assert_int_equal(sph_rk3_step(w, failing_rhs, NULL, &calls, 0.0, 0.1, y), 7);
  assert_int_equal(calls, 2);
  sph_rk3_free(w);
}

int main(void)
{
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_linear_step), cmocka_unit_test(test_split_errors)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
