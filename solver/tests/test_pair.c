/* The pair terms (sph_pair.h): the hourglass mismatch vanishes for affine motion, the Ganzenmueller
 * scalar is symmetric in the pair, the penalty's terms are the derivatives of its pair energy. */
#include "test_util.h"

#include <math.h>

#include "sph_pair.h"

static const double Fs[][4] = {{1.1, 0.3, -0.2, 0.95}, {0.8, -0.4, 0.25, 1.2}, {1.0, 0.0, 0.0, 1.0}};
static const double Xs[][2] = {{0.05, 0.0}, {-0.03, 0.04}, {0.0, -0.065}, {0.021, 0.037}};

static void test_mismatch_affine(void **state)
{
  (void)state;
  /* x = F X + c: e_ab = 0 up to the rounding of the positions, a few ulps of |x| <= 2: 1e-15 */
  const double c[2] = {0.3, -0.7}, Xa[2] = {0.4, 0.6};
  for (size_t f = 0; f < sizeof Fs / sizeof Fs[0]; f++)
    for (size_t k = 0; k < sizeof Xs / sizeof Xs[0]; k++) {
      const double *F = Fs[f], Xb[2] = {Xa[0] + Xs[k][0], Xa[1] + Xs[k][1]};
      const double xa[2] = {F[0] * Xa[0] + F[1] * Xa[1] + c[0], F[2] * Xa[0] + F[3] * Xa[1] + c[1]};
      const double xb[2] = {F[0] * Xb[0] + F[1] * Xb[1] + c[0], F[2] * Xb[0] + F[3] * Xb[1] + c[1]};
      double e[2];
      sph_pair_mismatch(F, F, Xb[0] - Xa[0], Xb[1] - Xa[1], xb[0] - xa[0], xb[1] - xa[1], e);
      assert_true(fabs(e[0]) < 1e-15 && fabs(e[1]) < 1e-15);
      /* and so the Ganzenmueller scalar: |s| <= k |e| / |x| with |x| >= 0.02 */
      const double s = sph_pair_hourglass_scalar(1.0, e, xb[0] - xa[0], xb[1] - xa[1]);
      assert_true(fabs(s) < 1e-13);
    }
}

static void test_scalar_symmetric(void **state)
{
  (void)state;
  /* s_ab = s_ba exactly: swapping the pair negates X_ab, x_ab and e_ab, and negation is exact */
  for (size_t f = 0; f < sizeof Fs / sizeof Fs[0]; f++)
    for (size_t k = 0; k < sizeof Xs / sizeof Xs[0]; k++) {
      const double *Fa = Fs[f], *Fb = Fs[(f + 1) % 3], *X = Xs[k];
      const double x[2] = {1.07 * X[0] - 0.01, 0.93 * X[1] + 0.004}; /* a non-affine pair */
      double eab[2], eba[2];
      sph_pair_mismatch(Fa, Fb, X[0], X[1], x[0], x[1], eab);
      sph_pair_mismatch(Fb, Fa, -X[0], -X[1], -x[0], -x[1], eba);
      assert_true(eab[0] == -eba[0] && eab[1] == -eba[1]);
      const double sab = sph_pair_hourglass_scalar(2.5, eab, x[0], x[1]);
      const double sba = sph_pair_hourglass_scalar(2.5, eba, -x[0], -x[1]);
      assert_true(sab == sba);
      assert_true(sab != 0.0);
    }
}

/* the pair energy 1/2 k |e_ab|^2 at (F_a, x_ab) */
static double pair_energy(double k, const double Fa[4], const double Fb[4], const double X[2], const double x[2])
{
  double e[2];
  sph_pair_mismatch(Fa, Fb, X[0], X[1], x[0], x[1], e);
  return 0.5 * k * (e[0] * e[0] + e[1] * e[1]);
}

static void test_penalty_derivatives(void **state)
{
  (void)state;
  /* Q = dU/dF_a, f = -dU/dx_a (x_ab = x_b - x_a), u = U/2 per ordered pair; U is quadratic, so the
   * central difference is exact up to rounding: 1e-16 |U| / eps with eps = 1e-6 and |U| < 1e-3
   * gives 1e-13, so 1e-9 of the largest term leaves a wide margin */
  const double k = 3.0, eps = 1e-6;
  for (size_t f = 0; f < sizeof Fs / sizeof Fs[0]; f++)
    for (size_t j = 0; j < sizeof Xs / sizeof Xs[0]; j++) {
      const double *Fa = Fs[f], *Fb = Fs[(f + 2) % 3], *X = Xs[j];
      const double x[2] = {1.05 * X[0] + 0.002, 0.97 * X[1] - 0.003};
      double e[2], Q[4] = {0, 0, 0, 0}, fo[2] = {0, 0}, u = 0;
      sph_pair_mismatch(Fa, Fb, X[0], X[1], x[0], x[1], e);
      sph_pair_penalty(k, e, X[0], X[1], Q, fo, &u);
      const double U = pair_energy(k, Fa, Fb, X, x);
      assert_true(fabs(2 * u - U) <= 1e-15 * U);
      double sc = fmax(fmax(fabs(Q[0]), fabs(Q[3])), fmax(fabs(fo[0]), fabs(fo[1])));
      for (int i = 0; i < 4; i++) {
        double Fp[4], Fm[4];
        memcpy(Fp, Fa, sizeof Fp);
        memcpy(Fm, Fa, sizeof Fm);
        Fp[i] += eps;
        Fm[i] -= eps;
        const double d = (pair_energy(k, Fp, Fb, X, x) - pair_energy(k, Fm, Fb, X, x)) / (2 * eps);
        assert_true(fabs(d - Q[i]) < 1e-9 * sc);
      }
      for (int i = 0; i < 2; i++) { /* x_a + eps moves x_ab by -eps */
        double xp[2] = {x[0], x[1]}, xm[2] = {x[0], x[1]};
        xp[i] -= eps;
        xm[i] += eps;
        const double d = (pair_energy(k, Fa, Fb, X, xp) - pair_energy(k, Fa, Fb, X, xm)) / (2 * eps);
        assert_true(fabs(-d - fo[i]) < 1e-9 * sc);
      }
    }
}

static void test_gradient_and_force(void **state)
{
  (void)state;
  /* the outer product and T g, written out: exact in binary for these small integers */
  double G[4] = {1, 2, 3, 4}, f[2] = {10, 20};
  sph_pair_gradient(2, -3, 5, 7, G);
  assert_true(G[0] == 11 && G[1] == 16 && G[2] == -12 && G[3] == -17);
  const double T[4] = {1, 2, 3, 4};
  sph_pair_force(T, 5, 6, f);
  assert_true(f[0] == 10 - 17 && f[1] == 20 - 39);
}

/* the four-lane accumulators give sph_pair_force's and sph_pair_gradient's numbers bit for bit: a sum of
 * 200 terms of mixed signs and magnitudes (every rounding differs with the order, so a reordering shows) */
static void test_lanes_bitwise(void **state)
{
  (void)state;
  double f[2] = {0.1, -0.3}, G[4] = {0, 0, 0, 0};
  sph_pair_lanes fl = sph_pair_lanes_set(f[0], f[0], f[1], f[1]), Gl = sph_pair_lanes_set(0, 0, 0, 0);
  unsigned long seed = 12345;
  for (int k = 0; k < 200; k++) {
    double x[8];
    for (int i = 0; i < 8; i++) { /* an LCG's numbers in (-1, 1) scaled over 1e-3 .. 1e3 */
      seed = seed * 6364136223846793005UL + 1442695040888963407UL;
      x[i] = ((double)(seed >> 11) / 9007199254740992.0 * 2.0 - 1.0) * pow(10.0, (double)((k + i) % 7 - 3));
    }
    const double T[4] = {x[0], x[1], x[2], x[3]}, g[2] = {x[4], x[5]}, w[2] = {x[6], x[7]};
    sph_pair_force(T, g[0], g[1], f);
    sph_pair_gradient(w[0], w[1], g[0], g[1], G);
    fl = sph_pair_lanes_force(fl, T, g);
    Gl = sph_pair_lanes_gradient(Gl, w, g);
  }
  assert_true(sph_pair_lanes_get(fl, 0) == f[0] && sph_pair_lanes_get(fl, 1) == f[0]);
  assert_true(sph_pair_lanes_get(fl, 2) == f[1] && sph_pair_lanes_get(fl, 3) == f[1]);
  for (int k = 0; k < 4; k++)
    assert_true(sph_pair_lanes_get(Gl, k) == G[k]);
}

int main(void)
{
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_mismatch_affine),
      cmocka_unit_test(test_scalar_symmetric),
      cmocka_unit_test(test_penalty_derivatives),
      cmocka_unit_test(test_gradient_and_force),
      cmocka_unit_test(test_lanes_bitwise),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
