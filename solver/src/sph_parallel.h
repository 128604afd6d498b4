/* The threshold of the OpenMP particle loops. */
#ifndef SPH_PARALLEL_H
#define SPH_PARALLEL_H

/* Particle loops run in parallel only above this many particles (the integrator's vector updates,
 * memory-bound, only above 64 times as many): below it the threads' start-up and barriers cost
 * more than the loop, and far more on a loaded machine. */
#define SPH_OMP_MIN 2048

#endif
