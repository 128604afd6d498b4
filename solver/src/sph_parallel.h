/* The threshold of the OpenMP particle loops. */
#ifndef SPH_PARALLEL_H
#define SPH_PARALLEL_H

/* Particle loops run in parallel only above this many particles: below it the threads' start-up and
 * barriers cost more than the loop, and far more on a loaded machine. */
#define SPH_OMP_MIN 2048

/* The integrator's vector updates (element-wise: any split gives the same numbers) run in parallel above
 * this many state entries, the state of SPH_OMP_MIN particles (u and v: 4 entries each): with the
 * particle loops, so a right-hand side in parallel is not followed by an update on one thread. */
#define SPH_OMP_MIN_VECTOR (4 * SPH_OMP_MIN)

#endif
