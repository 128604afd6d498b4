/* The field file of a run (SPEC section 7, field errors): the particle fields u = x - X, v and the
 * Cauchy stress at the points of the case's [fields] grid, X_i = i W/(nx-1), Y_j = j H/(ny-1), at
 * every [fields] every-th output time. The sample particles are chosen once, at the first output
 * time (before the first step); the file is written through sph_file (PATH.tmp, renamed when the
 * run has completed). */
#ifndef SPH_FIELDS_H
#define SPH_FIELDS_H

#include "sph_case.h"
#include "sph_lattice.h"
#include "sph_model.h"

/* The header row of a field file. */
#define SPH_FIELDS_HEADER "t,X,Y,ux,uy,vx,vy,sxx,syy,sxy,szz"

/* idx[i + j nx] = the body particle whose reference position is grid point (X_i, Y_j) of c's [fields]
 * grid, within 1e-9 max(W, H); SPH_EINVAL naming the lattice, the grid and the [fields] key when a
 * grid point is no particle. */
int sph_fields_select(const sph_case *c, const sph_lattice *l, int *idx);

typedef struct sph_fields sph_fields;

/* *out: the writer of c's field file at path for a run on the nx x ny lattice (c and cmdline are read
 * until sph_fields_close). SPH_EINVAL when c has no [fields] grid or one with more points in a row or
 * column than the lattice, SPH_ENOMEM. Opens nothing yet. */
int sph_fields_alloc(const sph_case *c, int nx, int ny, const char *path, const char *cmdline, sph_fields **out);
/* The sph_run_snapshot_fn of the field file (ctx: the sph_fields), called at output time number k
 * with m->F and the state of y: at k = 0 it chooses the particles and opens the file with its
 * metadata and header; the rows of (X, Y) at every k that is a multiple of [fields] every. */
int sph_fields_snapshot(void *ctx, int k, const sph_model *m, const double *y, double t);
/* With ok, completes the file (PATH.tmp renamed to PATH); else removes PATH.tmp. Frees f. */
int sph_fields_close(sph_fields *f, int ok);

#endif
