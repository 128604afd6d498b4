/* The lattice stencil of the reference operator (SPEC section 2, eq. 8): on the uniform lattice every
 * body particle whose support holds only interior lattice points (volume dx dy, no edge, no layer) has
 * the same corrected gradients to the same relative neighbours, so one stencil serves all of them.
 * Two boxes of lattice indices: the stencil rows (F by the stencil) and, inside them by the stencil's
 * reach, the rows whose neighbours are all stencil rows (the adjoint force by the stencil too). Every
 * other row keeps its row of the general operator; where a band lattice row's or column's rows are one
 * row along it (the four bands away from the corners), it is swept by that row (band, fband, hband). */
#ifndef SPH_STENCIL_H
#define SPH_STENCIL_H

#include "sph_lattice.h"
#include "sph_operator.h"

/* Rows within this fraction of the largest entry are one stencil. The reference operator is built from
 * the lattice offsets (sph_lattice_offset), so its interior rows are equal bit for bit (deviation 0);
 * the tolerance only guards against a kernel evaluation that is not a function of the offsets alone. */
#define SPH_STENCIL_TOL 1e-10

/* The stencil sweeps run over blocks of this many consecutive particles of a lattice row, the stencil
 * entry outer and the particle inner (accumulators on the stack, 4 per particle: 2 KiB). */
#define SPH_STENCIL_BLOCK 64

/* The three sweeps of the lattice path: the force (stencil force rows, band), F and the hourglass pairs
 * (stencil rows; fband, hband). */
enum { SPH_STENCIL_FORCE, SPH_STENCIL_F, SPH_STENCIL_PAIRS };

/* A span of a lattice row's sweep: columns i0 <= i < i1 served by by, the stencil itself (the stencil
 * rows), a band row's, NULL (the particles' rows; consecutive ones one span), or, with side >= 0, a band
 * column's (one particle, side its place among the row's side columns: swept down its column before,
 * sph_stencil_block). */
typedef struct {
  int i0, i1, side;
  const struct sph_stencil *by;
} sph_stencil_span;

typedef struct sph_stencil {
  int K;       /* entries, neighbours b != a, in index order; even (the entries at off and -off) */
  int *off;    /* b - a as an index offset */
  double *g;   /* 2 K: V_b grad W~_b(X_a) */
  double *gT;  /* 2 K: the transposed entry, g of the entry at offset -off */
  double *dX;  /* 2 K: X_b - X_a (sph_lattice_offset), antisymmetric exactly */
  double *k;   /* K: the hourglass stiffness g E V_a V_b W_ab / |X_ab|^2, symmetric */
  double S[2]; /* S_a = sum of g */
  int nx;      /* lattice row length */
  int f0[2], f1[2]; /* stencil rows: f0[0] <= i <= f1[0], f0[1] <= j <= f1[1] */
  int d0[2], d1[2]; /* stencil force rows (their neighbours are all stencil rows) */
  double deviation; /* max over the stencil rows of |g_row - g| / max |g| (rounding of X_b - X_a) */
  /* The pairs by their lower index: entries off > 0 are the half stencil; every pair (a, a + d) of the
   * reference lists, d > 0, is half-stencil entry half[d - 1] of particle a (every row's offsets are
   * stencil offsets, checked). */
  int Kh;      /* half-stencil entries */
  int *up;     /* Kh: the stencil entry of each */
  int *q;      /* K: the half-stencil entry of the pair, from the lower index */
  int dmax;    /* the largest offset */
  int *half;   /* dmax: the half-stencil entry of offset d at half[d - 1], -1 if none */
  /* After sph_stencil_release, per entry e (pair a, b) of the rows kept: the pair's place in a per-pair
   * array, the plane of half[|b - a| - 1] at min(a, b) (sph_stencil_pair's layout); NULL before. */
  int *slot;
  size_t nslot; /* entries of slot */
  /* The band lines, by direction d: d = 0 the lattice rows j (along i), d = 1 the lattice columns i (along
   * j). A line outside the stencil rows' range across it, whose reference rows within that range along it
   * are one row (offsets, g_transposed and S equal bit for bit, no layer), is band[d][line], that row as a
   * stencil (K, off, gT, S, q; K may be odd): rows j outside [d0[1], d1[1]] at d0[0] <= i <= d1[0],
   * columns i outside [d0[0], d1[0]] at d0[1] <= j <= d1[1]; NULL where not. fband[d] likewise for F,
   * with f0, f1 for d0, d1 and g instead of gT; hband[d] there the pairs from the lower index (K, off, q
   * the pair's plane, dX, k; the stiffness equal bit for bit). Only the corner blocks are left to the
   * rows. Set by sph_stencil_release; nline[d] entries each (ny, nx), NULL before. */
  struct sph_stencil **band[2], **fband[2], **hband[2];
  int nline[2];
  /* The sweeps' spans by kind: lattice row j's at span[kind] + span_row[kind][j] up to span_row[kind][j + 1]
   * (sph_stencil_spans); set by sph_stencil_alloc (no bands) and again by sph_stencil_release. */
  sph_stencil_span *span[3];
  int *span_row[3];
  /* The band columns by kind, in column order: column[kind][c] column i0 (= i1 - 1), its stencil by and
   * its place side among the side columns; ncolumn[kind] of them. */
  sph_stencil_span *column[3];
  int ncolumn[3];
} sph_stencil;

/* The stencil of the reference operator ref on lattice l (stiffness: per ref entry, NULL: none), with
 * support radius rmax; NULL with *applies = 0 when the lattice has no stencil force rows or a row of
 * the box differs from the stencil by more than SPH_STENCIL_TOL of its largest entry (then the general rows
 * serve); NULL with *applies = 1 and the message set when out of memory. */
sph_stencil *sph_stencil_alloc(const sph_lattice *l, const sph_operator *ref, const double *stiffness, double rmax,
                               int *applies);
void sph_stencil_free(sph_stencil *s);

/* Whether body particle a = j nx + i is a stencil row / a stencil force row. */
static inline int sph_stencil_row(const sph_stencil *s, int i, int j)
{
  return i >= s->f0[0] && i <= s->f1[0] && j >= s->f0[1] && j <= s->f1[1];
}
static inline int sph_stencil_force_row(const sph_stencil *s, int i, int j)
{
  return i >= s->d0[0] && i <= s->d1[0] && j >= s->d0[1] && j <= s->d1[1];
}

/* The pair of particle c and its stencil entry k in a per-pair array of Kh planes of nb (sph_hourglass.h):
 * the plane of the half-stencil entry q[k], at the pair's lower index c + min(off[k], 0). */
static inline size_t sph_stencil_pair(const sph_stencil *s, int nb, int c, int k)
{
  return (size_t)s->q[k] * (size_t)nb + (size_t)(c + (s->off[k] < 0 ? s->off[k] : 0));
}

/* Releases the rows of ref that the lattice path never reads, the stencil force rows (their sums, F,
 * force and hourglass scalars, all by the stencil) but those with keep[a] (keep NULL: none): their
 * entries, and theirs in *stiffness (per entry, NULL: none), go; ref->reverse goes; ref->stencil = s marks
 * the stencil force rows, empty unless kept; s->slot is filled for the rows kept. For a run whose loads
 * have read the operator already. SPH_OK, or SPH_ENOMEM with ref unchanged. */
int sph_stencil_release(sph_stencil *s, sph_operator *ref, double **stiffness, const unsigned char *keep);

/* The box of lattice indices a sweep of kind serves by the stencil: lo[d] <= index d <= hi[d] (the stencil
 * force rows d0, d1 for the force, the stencil rows f0, f1 for F and the hourglass pairs). */
static inline void sph_stencil_box(const sph_stencil *s, int kind, const int **lo, const int **hi)
{
  *lo = kind == SPH_STENCIL_FORCE ? s->d0 : s->f0;
  *hi = kind == SPH_STENCIL_FORCE ? s->d1 : s->f1;
}

/* Lattice row j's spans for kind, in order, covering the row: from the first to *end (exclusive). */
static inline const sph_stencil_span *sph_stencil_spans(const sph_stencil *s, int kind, int j,
                                                        const sph_stencil_span **end)
{
  *end = s->span[kind] + s->span_row[kind][j + 1];
  return s->span[kind] + s->span_row[kind][j];
}

/* The band columns are swept down each column, SPH_STENCIL_ROWS lattice rows at a time, before those
 * rows (stride nx, the particle inner), so that the rows are still in cache when they are swept: at 6561
 * particles on two threads 16 rows ran 1.16e7 particle-steps/s and 64 rows 1.00e7 (64 took 1.4 % fewer
 * instructions, 3.657e9 against 3.709e9 for swing's sph_bench --budget 2e6, and one thread ran 1-2 %
 * faster). The block of a thread's rows
 * j1 > jb from jb: returns its end, and in [*r0, *r1) its rows that the band columns of kind serve (none:
 * r0 >= r1), their columns at column[kind], ncolumn[kind] of them. */
#define SPH_STENCIL_ROWS 16
static inline int sph_stencil_block(const sph_stencil *s, int kind, int jb, int j1, int *r0, int *r1)
{
  const int *lo, *hi;
  sph_stencil_box(s, kind, &lo, &hi);
  const int je = jb + SPH_STENCIL_ROWS < j1 ? jb + SPH_STENCIL_ROWS : j1;
  *r0 = jb > lo[1] ? jb : lo[1];
  *r1 = je < hi[1] + 1 ? je : hi[1] + 1;
  return je;
}

/* The force keeps a block's band column sums until its rows are swept (the order of dW_hg/dt; on the
 * stack, 4 per particle: 12 KiB): at most this many side columns take band columns (else the side
 * columns keep their rows). */
#define SPH_STENCIL_SIDES 24

/* The particles the band lines of direction d serve (sph_stencil.band), n[kind] per kind; 0 before
 * sph_stencil_release. */
void sph_stencil_band_count(const sph_stencil *s, int d, int n[3]);

#endif
