/* The internal force of the semi-discrete system and the accelerations it gives (SPEC section 2):
 * the adjoint of the gradient operator (eq. 5), or the collocation form V_c Div(stress) at x_c,
 * plus the hourglass forces; the same loops serve the referential and the rate form. */
#ifndef SPH_FORCE_H
#define SPH_FORCE_H

#include "sph_lattice.h"
#include "sph_operator.h"
#include "sph_stencil.h"

typedef struct {
  int nb;                     /* body particles */
  const sph_operator *op;     /* the operator the stress acts through */
  const double *T;            /* per particle: the stress times the volume (V0 P or V sigma), 4 each */
  const double *V;            /* collocation: per lattice point the volume T is a density of */
  const sph_operator *ref;    /* the reference lists of the hourglass scalars */
  const double *hg_scalar;    /* per reference entry: the Ganzenmueller scalar; NULL: no such force */
  const double *hg_force;     /* per particle: the Ganzenmueller force, 2 each, summed before
                               * (sph_force_hourglass_lattice); NULL: from hg_scalar */
  const unsigned char *rows;  /* sph_force_adjoint_mixed's ref: per particle, 0 where T is 0 at the particle
                               * and at every entry of its row; NULL: every row */
  const double *penalty;      /* per particle: the penalty's direct force, 2 each; NULL: none */
  const double *x;            /* current positions, 2 per particle */
  const double *mass;
  const unsigned char *fixed; /* fixed particles get no acceleration */
  /* sph_force_lattice only: */
  const double *hg_half;      /* the Ganzenmueller scalars by half-stencil entry (sph_hourglass.h); NULL: none */
  const double *T_planes;     /* T in 4 planes of nb: component q of particle a at q nb + a */
  const double *x_planes;     /* x in 2 planes of nb, likewise */
} sph_force_terms;

/* f_c = -sum_a T_a g_ac + T_c S_c (eq. 5) plus the hourglass forces; writes du/dt = v and
 * dv/dt = f / m into dydt (state [u, v, ...]) and returns dW_hg/dt = -sum v . f_hg. */
double sph_force_adjoint(const sph_force_terms *t, const double *v, double *dydt);
/* sph_force_adjoint, and in the same pass over each row c of t->op G_c = sum_a v_a (x) g_ca over its body
 * entries (4 per particle, sph_pair_gradient in row order): the rate form's velocity-gradient sum on a
 * step whose kernels are built (sph_verlet_gradient's G, whose layer entries add exact zeros). */
double sph_force_adjoint_gradient(const sph_force_terms *t, const double *v, double *dydt, double *G);

/* sph_force_adjoint on the lattice with the referential operator (t->op = t->ref): the stencil force
 * rows' sums by the stencil st (the stress and x from t->T_planes, t->x_planes), the others by their rows,
 * the Ganzenmueller scalars from t->hg_half.
 * The same sums in the same order as sph_force_adjoint: equal to it bit for bit on one thread.
 * Called by every thread of a parallel region, an orphaned schedule(static) loop over the lattice rows
 * without a barrier at its end, each thread's part of dW_hg/dt returned on it (outside a parallel
 * region: all rows, the whole sum). */
double sph_force_lattice(const sph_force_terms *t, const sph_stencil *st, int nx, int ny, const double *v,
                         double *dydt);

/* The Ganzenmueller force alone, h_c = sum_a s_ca (x_a - x_c) over the reference lists t->ref (t->op is
 * not read), into hg_force (2 per particle): the stencil force rows' sums by the stencil st (x from
 * t->x_planes), the others by their rows, the scalars from t->hg_half. The same sums in the same order as
 * the hourglass force of sph_force_adjoint, so equal to it bit for bit; threads as sph_force_lattice. */
void sph_force_hourglass_lattice(const sph_force_terms *t, const sph_stencil *st, int nx, int ny, double *hg_force);

/* The adjoint force of an operator whose row a is row a of cur->op or of the reference operator ref->op
 * (= ref->ref), the stress of each row in the T of its own operator and 0 in the other's:
 * f_c = -sum_a cur.T_a g_ac + cur.T_c S_c - sum_a ref.T_a g0_ac + ref.T_c S0_c (eq. 5 of each) plus ref's
 * hourglass force (from ref.hg_scalar, or ref.hg_force); outputs as sph_force_adjoint. ref.T = 0:
 * sph_force_adjoint on cur (hourglass on ref's lists) bit for bit up to the sign of zeros; cur.T = 0:
 * sph_force_adjoint on ref likewise. Without ref's scalars, ref's rows flagged 0 by ref.rows are not
 * summed (their sums are exact zeros). With G, also G_c = sum_a v_a (x) g_ca over the body entries of
 * row c of cur.op, as sph_force_adjoint_gradient. */
double sph_force_adjoint_mixed(const sph_force_terms *cur, const sph_force_terms *ref, const double *v, double *dydt,
                               double *G);

/* sph_force_adjoint_mixed (ref given) or sph_force_adjoint (ref NULL; cur->op not the reference lists) on the
 * rows c0 <= c < c1 alone, on the calling thread, inside a parallel region or not: the same numbers in those
 * rows; returns whg with their part of dW_hg/dt added in row order (so that rows taken in order from 0
 * sum as sph_force_adjoint does on one thread). */
double sph_force_adjoint_rows(const sph_force_terms *cur, const sph_force_terms *ref, const double *v, double *dydt,
                              int c0, int c1, double whg);
/* Terms of sph_force_scatter_rows set aside: term i to target c[i], its components term[2 i], term[2 i + 1]
 * (T_a g_ac), in the order met; n counts them all, those beyond the room cap unstored */
typedef struct {
  int *c;
  double *term;
  size_t n, cap;
} sph_force_aside;
/* Room for cap terms, none held; SPH_ENOMEM (no message set) */
int sph_force_aside_reserve(sph_force_aside *s, size_t cap);
void sph_force_aside_free(sph_force_aside *s);

/* The adjoint force's stress sums by the rows that hold the terms, so that g_transposed is not read: for the rows
 * a0 <= a < a1 of op and their body entries c with lo <= c < hi, acc_c -= T_a g_ac (4 lanes per body particle,
 * {f0, f0, f1, f1}: sph_pair_lanes); the terms to c < lo appended to below, to c >= hi to above (NULL: no such
 * target may occur). The rows of a term's target c taken in index order from acc_c = 0 give
 * sph_force_adjoint's sum over row c term by term in its order (the lists are symmetric and in index order),
 * so the same numbers bit for bit; a term set aside and replayed (sph_force_scatter_replay) in that order
 * likewise. With G (w: 2 per body particle), also G_a = sum_c w_c (x) g_ac over each row's body entries, as
 * sph_force_adjoint_gradient. On the calling thread. */
void sph_force_scatter_rows(const sph_operator *op, const double *T, int nb, int a0, int a1, int lo, int hi,
                            double *acc, const double *w, double *G, sph_force_aside *below, sph_force_aside *above);
/* acc_c -= each term of s in its order (s->n <= s->cap) */
void sph_force_scatter_replay(const sph_force_aside *s, double *acc);
/* Rows c0 <= c < c1 from their complete sums acc (sph_force_scatter_rows): f_c = acc_c + cur.T_c S_c, then, as
 * sph_force_adjoint_mixed, ref's part (mixed, ref given) or cur's hourglass force, and the accelerations into
 * dydt; v . f_hg of row c into vhg[c] (dW_hg/dt = -sum_c vhg[c]). The numbers of sph_force_adjoint(_mixed) at those rows. */
void sph_force_scatter_finish(const sph_force_terms *cur, const sph_force_terms *ref, const double *acc,
                              const double *v, double *dydt, int c0, int c1, double *vhg);
/* f_c = V_c sum_a (T_a / V_a - T_c / V_c) g_ca over body neighbours (V_c Div at x_c), plus the
 * hourglass forces; same outputs. ratio_in_sum: the referential form's association,
 * sum_a (V_c / V_a) T_a g_ca - T_c sum_a g_ca; else the rate form's, V_c sum_a T_a g_ca / V_a - T_c sum_a g_ca. */
double sph_force_collocation(const sph_force_terms *t, int ratio_in_sum, const double *v, double *dydt);

#endif
