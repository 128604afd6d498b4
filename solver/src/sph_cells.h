/* Cell list for fixed-radius neighbour search in 2D. */
#ifndef SPH_CELLS_H
#define SPH_CELLS_H

#include <stddef.h>

typedef struct sph_cells sph_cells;

/* Bins n points x[2i], x[2i+1] into square cells of side R. */
sph_cells *sph_cells_alloc(size_t n, const double *x, double R);
void sph_cells_free(sph_cells *c);
/* Indices of the points with |x_i - p| < R, at most max of them written to out;
 * returns their number (larger than max means out was too small). */
size_t sph_cells_query(const sph_cells *c, const double p[2], size_t max, int *out);

/* The same for the radius r <= R (a point's own search radius in a list built with the largest). */
size_t sph_cells_query_within(const sph_cells *c, const double p[2], double r, size_t max, int *out);

#endif
