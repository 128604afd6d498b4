/* The particle lattice of a W x H rectangle (SPEC section 2): nodal grid including the boundary,
 * trapezoid-rule volumes, clamped edges, and optional fixed rows continuing the lattice outside
 * clamped edges (they enter kernel sums, not the body's mass or energy). */
#ifndef SPH_LATTICE_H
#define SPH_LATTICE_H

typedef struct {
  int n;      /* all particles: body first, then the fixed layers */
  int n_body; /* nx * ny */
  int nx, ny;
  double dx, dy;
  double *X;            /* reference positions, 2 n */
  int *I;               /* lattice indices (i, j), 2 n: X = (i dx, j dy), the last column at W, row at H */
  double *V;            /* volumes, n (layers: dx^2) */
  unsigned char *fixed; /* 1: clamped or layer */
} sph_lattice;

/* clamped[4] indexed bottom, right, top, left; layers rows outside each clamped edge. */
sph_lattice *sph_lattice_alloc(double W, double H, int nx, int ny, const int clamped[4], int layers);
void sph_lattice_free(sph_lattice *l);
/* X_b - X_a as the lattice's multiples ((i_b - i_a) dx, (j_b - j_a) dy): the same numbers for every pair
 * with the same index offset, so the operator's rows are translation invariant bit for bit (the
 * difference of the positions differs by rounding, and the last column at W by its rounding). */
static inline void sph_lattice_offset(const sph_lattice *l, int a, int b, double d[2])
{
  d[0] = (l->I[2 * b] - l->I[2 * a]) * l->dx;
  d[1] = (l->I[2 * b + 1] - l->I[2 * a + 1]) * l->dy;
}

/* The body particle at reference point p (within 1e-9 dx), or -1. */
int sph_lattice_find(const sph_lattice *l, const double p[2]);

#endif
