/* Corrected kernels: reproducing conditions at interior, near-edge, edge and corner particles with
 * every kernel function; the standard kernel's edge defect; the forward-difference gradient
 * converging at O(dh). */
#include "test_util.h"

#include <math.h>

#include "sph_cells.h"
#include "sph_correct.h"
#include "sph_kernel.h"
#include "sph_lattice.h"

#define NBHD_MAX 128 /* neighbours: the quintic's support 3h at h = 1.7 dx holds ~82 lattice points */

typedef struct {
  size_t n;
  double xb[2 * NBHD_MAX], Vb[NBHD_MAX], Wt[NBHD_MAX], gW[2 * NBHD_MAX];
} nbhd;

/* The neighbours of lattice particle a within the support of kf and their kernel values at X_a. */
static void eval_at(const sph_lattice *l, int a, const sph_kernel_type *kf, double h, enum sph_kernel_mode mode,
                    double fd_dh, nbhd *s)
{
  sph_cells *c = sph_cells_alloc((size_t)l->n, l->X, kf->support * h);
  int idx[NBHD_MAX];
  s->n = sph_cells_query(c, l->X + 2 * a, NBHD_MAX, idx);
  assert_true(s->n <= NBHD_MAX);
  for (size_t i = 0; i < s->n; i++) {
    s->xb[2 * i] = l->X[2 * idx[i]];
    s->xb[2 * i + 1] = l->X[2 * idx[i] + 1];
    s->Vb[i] = l->V[idx[i]];
  }
  assert_int_equal(sph_correct_eval(mode, kf, h, fd_dh, l->X + 2 * a, s->n, s->xb, s->Vb, s->Wt, s->gW), 0);
  sph_cells_free(c);
}

/* The four reproducing conditions: the largest violation. */
static double reproduction_error(const nbhd *s, const double x[2])
{
  double pu = 0, lin[2] = {0, 0}, gs[2] = {0, 0}, G[4] = {0, 0, 0, 0};
  for (size_t b = 0; b < s->n; b++) {
    pu += s->Vb[b] * s->Wt[b];
    for (int i = 0; i < 2; i++) {
      lin[i] += s->Vb[b] * s->xb[2 * b + i] * s->Wt[b];
      gs[i] += s->Vb[b] * s->gW[2 * b + i];
      for (int j = 0; j < 2; j++)
        G[2 * i + j] += s->Vb[b] * (s->xb[2 * b + i] - x[i]) * s->gW[2 * b + j];
    }
  }
  double e = fabs(pu - 1.0);
  for (int i = 0; i < 2; i++) {
    e = fmax(e, fabs(lin[i] - x[i]));
    e = fmax(e, fabs(gs[i]));
    for (int j = 0; j < 2; j++)
      e = fmax(e, fabs(G[2 * i + j] - (i == j)));
  }
  return e;
}

static const int no_clamp[4] = {0, 0, 0, 0};

/* sample particles of an 11 x 11 lattice on [0,1]^2: interior, next to an edge, edge, corner */
static const int samples[][2] = {{5, 5}, {1, 5}, {0, 5}, {5, 10}, {0, 0}, {10, 10}, {1, 1}};

static void test_corrected_reproduction(void **state)
{
  (void)state;
  sph_lattice *l = sph_lattice_alloc(1, 1, 11, 11, no_clamp, 0);
  const double h = 1.3 * l->dx;
  /* conditions hold by construction up to the conditioning of the 2x2 moment solve: each sum has
   * 20 to 50 terms of size O(1) (gradients O(1/h) times V ~ h^2 times distances ~ h): 1e-12, for
   * every kernel function (the quintic's 3h support holds ~50 lattice points) */
  for (int k = 0; sph_kernel_types[k]; k++)
    for (size_t s = 0; s < sizeof samples / sizeof samples[0]; s++) {
      const int a = samples[s][1] * 11 + samples[s][0];
      nbhd nb;
      eval_at(l, a, sph_kernel_types[k], h, SPH_KERNEL_CORRECTED, 0, &nb);
      const double e = reproduction_error(&nb, l->X + 2 * a);
      if (e > 1e-12)
        fail_msg("%s at particle %d: reproducing conditions off by %.3e", sph_kernel_types[k]->name, a, e);
    }
  sph_lattice_free(l);
}

static void test_standard_edge_defect(void **state)
{
  (void)state;
  sph_lattice *l = sph_lattice_alloc(1, 1, 11, 11, no_clamp, 0);
  const double h = 1.3 * l->dx;
  nbhd nb;
  /* at an edge half the support is missing: partition of unity and gradient sums are off by O(1) */
  eval_at(l, 5, &sph_kernel_cubic, h, SPH_KERNEL_STANDARD, 0, &nb);
  assert_true(reproduction_error(&nb, l->X + 10) > 0.1);
  eval_at(l, 0, &sph_kernel_cubic, h, SPH_KERNEL_STANDARD, 0, &nb);
  assert_true(reproduction_error(&nb, l->X) > 0.1);
  sph_lattice_free(l);
}

static void test_fd_gradient_order(void **state)
{
  (void)state;
  sph_lattice *l = sph_lattice_alloc(1, 1, 11, 11, no_clamp, 0);
  const double h = 1.3 * l->dx;
  for (size_t s = 0; s < sizeof samples / sizeof samples[0]; s++) {
    const int a = samples[s][1] * 11 + samples[s][0];
    nbhd ex, f1, f2;
    eval_at(l, a, &sph_kernel_cubic, h, SPH_KERNEL_CORRECTED, 0, &ex);
    eval_at(l, a, &sph_kernel_cubic, h, SPH_KERNEL_CORRECTED_FD, 1e-4, &f1);
    eval_at(l, a, &sph_kernel_cubic, h, SPH_KERNEL_CORRECTED_FD, 0.5e-4, &f2);
    double e1 = 0, e2 = 0, g = 0;
    for (size_t i = 0; i < 2 * ex.n; i++) {
      e1 = fmax(e1, fabs(f1.gW[i] - ex.gW[i]));
      e2 = fmax(e2, fabs(f2.gW[i] - ex.gW[i]));
      g = fmax(g, fabs(ex.gW[i]));
    }
    /* forward differences are first order: halving dh halves the error (ratio 2 +- 10 %, the
     * O(dh^2) remainder at dh = 1e-4 h is ~1e-4 of the leading term); values agree exactly */
    assert_true(e1 < 1e-2 * g);
    assert_true(fabs(e1 / e2 - 2.0) < 0.2);
    for (size_t i = 0; i < ex.n; i++)
      assert_true(fabs(f1.Wt[i] - ex.Wt[i]) <= 1e-13 * fabs(ex.Wt[0]) + 1e-300);
  }
  sph_lattice_free(l);
}

static void test_analytic_gradient_fd(void **state)
{
  (void)state;
  /* analytic gradient against central differences of the corrected values (O(eps^2) ~ 1e-10),
   * every kernel function */
  sph_lattice *l = sph_lattice_alloc(1, 1, 11, 11, no_clamp, 0);
  const double h = 1.3 * l->dx, eps = 1e-5 * h;
  for (int kf = 0; sph_kernel_types[kf]; kf++)
  for (size_t s = 0; s < sizeof samples / sizeof samples[0]; s++) {
    const int a = samples[s][1] * 11 + samples[s][0];
    const sph_kernel_type *K = sph_kernel_types[kf];
    nbhd ex;
    eval_at(l, a, K, h, SPH_KERNEL_CORRECTED, 0, &ex);
    double gmax = 0;
    for (size_t i = 0; i < 2 * ex.n; i++)
      gmax = fmax(gmax, fabs(ex.gW[i]));
    for (int k = 0; k < 2; k++) {
      double xp[2] = {l->X[2 * a], l->X[2 * a + 1]}, xm[2] = {xp[0], xp[1]}, Wp[NBHD_MAX], Wm[NBHD_MAX], g[2 * NBHD_MAX];
      xp[k] += eps;
      xm[k] -= eps;
      sph_correct_eval(SPH_KERNEL_CORRECTED, K, h, 0, xp, ex.n, ex.xb, ex.Vb, Wp, g);
      sph_correct_eval(SPH_KERNEL_CORRECTED, K, h, 0, xm, ex.n, ex.xb, ex.Vb, Wm, g);
      for (size_t b = 0; b < ex.n; b++)
        assert_true(fabs((Wp[b] - Wm[b]) / (2 * eps) - ex.gW[2 * b + k]) < 1e-6 * gmax);
    }
  }
  sph_lattice_free(l);
}

static void test_singular(void **state)
{
  (void)state;
  /* two collinear neighbours: the moment matrix is singular, a clear error, not a NaN */
  const double x[2] = {0, 0}, xb[4] = {0, 0, 0.1, 0}, Vb[2] = {1, 1};
  double W[2], g[4];
  assert_int_equal(sph_correct_eval(SPH_KERNEL_CORRECTED, &sph_kernel_cubic, 0.1, 0, x, 2, xb, Vb, W, g), SPH_ESING);
}

static void test_given_spline(void **state)
{
  (void)state;
  /* the correction of a spline the caller evaluated (any smoothing length) is the corrected mode's
   * own: the same operations on the same values, equal to the last bit; at another h the four
   * reproducing conditions hold as at the lattice's (1e-12, as test_corrected_reproduction) */
  sph_lattice *l = sph_lattice_alloc(1, 1, 11, 11, no_clamp, 0);
  const double hs[2] = {1.3 * l->dx, 1.7 * l->dx};
  for (int k = 0; sph_kernel_types[k]; k++)
  for (int i = 0; i < 2; i++)
    for (size_t s = 0; s < sizeof samples / sizeof samples[0]; s++) {
      const int a = samples[s][1] * 11 + samples[s][0];
      nbhd ex, given;
      eval_at(l, a, sph_kernel_types[k], hs[i], SPH_KERNEL_CORRECTED, 0, &ex);
      eval_at(l, a, sph_kernel_types[k], hs[i], SPH_KERNEL_STANDARD, 0, &given);
      assert_int_equal(sph_correct_given(l->X + 2 * a, given.n, given.xb, given.Vb, given.Wt, given.gW), 0);
      for (size_t b = 0; b < ex.n; b++)
        assert_true(given.Wt[b] == ex.Wt[b] && given.gW[2 * b] == ex.gW[2 * b] && given.gW[2 * b + 1] == ex.gW[2 * b + 1]);
      assert_true(reproduction_error(&given, l->X + 2 * a) <= 1e-12);
    }
  sph_lattice_free(l);
}

static void test_given_lanes(void **state)
{
  (void)state;
  /* four rows side by side (a corner, an edge and two interior particles: different neighbour counts,
   * the shorter padded with V = 0) give each row's sph_correct_given to the last bit: the same
   * operations on the same values in the same order, the padding adding exact zeros; rows < 4 leaves
   * the lanes after them unused */
  enum { L = SPH_CORRECT_LANES };
  sph_lattice *l = sph_lattice_alloc(1, 1, 11, 11, no_clamp, 0);
  const double h = 1.3 * l->dx;
  const int rows[L] = {0, 5, 60, 61};
  nbhd one[L];
  size_t K = 0;
  for (int r = 0; r < L; r++) {
    eval_at(l, rows[r], &sph_kernel_cubic, h, SPH_KERNEL_STANDARD, 0, &one[r]);
    K = one[r].n > K ? one[r].n : K;
  }
  assert_true(one[0].n < one[1].n && one[1].n < one[2].n);
  double x[2 * L], r0[L * NBHD_MAX], r1[L * NBHD_MAX], Vb[L * NBHD_MAX], Wt[L * NBHD_MAX], g0[L * NBHD_MAX],
      g1[L * NBHD_MAX];
  for (int used = 1; used <= L; used++) {
    for (int r = 0; r < L; r++) {
      x[2 * r] = l->X[2 * rows[r]], x[2 * r + 1] = l->X[2 * rows[r] + 1];
      for (size_t i = 0; i < K; i++) {
        const size_t m = L * i + (size_t)r;
        const int in = i < one[r].n && r < used;
        r0[m] = in ? x[2 * r] - one[r].xb[2 * i] : 0.0, r1[m] = in ? x[2 * r + 1] - one[r].xb[2 * i + 1] : 0.0;
        Vb[m] = in ? one[r].Vb[i] : 0.0, Wt[m] = in ? one[r].Wt[i] : 0.0;
        g0[m] = in ? one[r].gW[2 * i] : 0.0, g1[m] = in ? one[r].gW[2 * i + 1] : 0.0;
      }
    }
    int bad[L];
    assert_int_equal(sph_correct_given_lanes(used, x, K, r0, r1, Vb, Wt, g0, g1, bad), 0);
    for (int r = 0; r < used; r++) {
      nbhd ref = one[r];
      assert_int_equal(sph_correct_given(x + 2 * r, ref.n, ref.xb, ref.Vb, ref.Wt, ref.gW), 0);
      for (size_t i = 0; i < ref.n; i++) {
        const size_t m = L * i + (size_t)r;
        assert_true(Wt[m] == ref.Wt[i] && g0[m] == ref.gW[2 * i] && g1[m] == ref.gW[2 * i + 1]);
      }
    }
  }
  /* a lane with two collinear neighbours is singular: reported in bad, the others not */
  for (size_t i = 0; i < K; i++)
    for (int r = 0; r < L; r++)
      if (r == 2 && i >= 2)
        Vb[L * i + (size_t)r] = 0.0;
      else if (r == 2)
        r0[L * i + (size_t)r] = 0.1 * (double)i, r1[L * i + (size_t)r] = 0.0, Vb[L * i + (size_t)r] = 1.0;
  int bad[L];
  assert_int_equal(sph_correct_given_lanes(L, x, K, r0, r1, Vb, Wt, g0, g1, bad), SPH_ESING);
  assert_true(!bad[0] && !bad[1] && bad[2] && !bad[3]);
  sph_lattice_free(l);
}

int main(void)
{
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_given_spline),           cmocka_unit_test(test_given_lanes),
      cmocka_unit_test(test_corrected_reproduction), cmocka_unit_test(test_standard_edge_defect),
      cmocka_unit_test(test_fd_gradient_order),      cmocka_unit_test(test_analytic_gradient_fd),
      cmocka_unit_test(test_singular),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
