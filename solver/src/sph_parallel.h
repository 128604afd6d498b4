/* The threshold of the OpenMP particle loops; the lane loops' vectorisation. */
#ifndef SPH_PARALLEL_H
#define SPH_PARALLEL_H

#ifdef _OPENMP
#include <omp.h>
#endif

/* Particle loops run in parallel only above this many particles: below it the threads' start-up and
 * barriers cost more than the loop, and far more on a loaded machine. Measured on 2 idle cores (swing,
 * built with -DSPH_OMP_MIN=256, two threads against one): the lattice path 0.88x at 441, 0.95x at 625,
 * 1.01x at 729, 1.07x at 961, 1.27x at 1681; the general path 1.49x and the rate form 1.45x at 1089. */
#ifndef SPH_OMP_MIN /* -DSPH_OMP_MIN=N: another threshold, for measuring it */
#define SPH_OMP_MIN 1024
#endif

/* The integrator's vector updates (element-wise: any split gives the same numbers) run in parallel above
 * this many state entries, the state of SPH_OMP_MIN particles (u and v: 4 entries each): with the
 * particle loops, so a right-hand side in parallel is not followed by an update on one thread. */
#define SPH_OMP_MIN_VECTOR (4 * SPH_OMP_MIN)

/* Before a loop over independent lanes (no sum across them, so the same numbers either way): asks the
 * compiler to vectorise it (OpenMP simd), which gcc 12 does not do on its own where each lane updates
 * its own sums. Empty under clang's AddressSanitizer, whose instrumentation prevents it (a warning). */
#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SPH_LANES_NO_SIMD 1
#endif
#endif
#if defined(_OPENMP) && !defined(SPH_LANES_NO_SIMD)
#define SPH_SIMD _Pragma("omp simd")
#else
#define SPH_SIMD
#endif

/* Before a loop that sums over a row's entries: unrolled twice, so that the loop's own instructions count
 * half (the same operations in the same order, so the same numbers). */
#if defined(__GNUC__)
#define SPH_UNROLL2 _Pragma("GCC unroll 2")
#else
#define SPH_UNROLL2
#endif

/* The threads of a parallel region over n particles (`if (n >= SPH_OMP_MIN)`) outside any other, at most */
static inline int sph_parallel_threads(int n)
{
#ifdef _OPENMP
  return n >= SPH_OMP_MIN ? omp_get_max_threads() : 1;
#else
  (void)n;
  return 1;
#endif
}

/* The calling thread's share lo <= i < hi of n items in a parallel region (contiguous, in thread order;
 * all of them outside one); returns the thread's number. */
static inline int sph_parallel_range(int n, int *lo, int *hi)
{
#ifdef _OPENMP
  const int nt = omp_get_num_threads(), id = omp_get_thread_num();
#else
  const int nt = 1, id = 0;
#endif
  *lo = (int)((long)n * id / nt), *hi = (int)((long)n * (id + 1) / nt);
  return id;
}

/* The calling thread's share lo <= i < hi of n items in a parallel region, as an orphaned schedule(static)
 * loop without a barrier gives it (contiguous; none: lo = hi = n; all of them outside a parallel region).
 * OpenMP gives every static loop of the team of equal length the same split, so a sweep by these items
 * runs on each thread the items of such a loop, and sums its part of a reduction over the same items. */
static inline void sph_parallel_static(int n, int *lo, int *hi)
{
  int first = n, last = n;
#pragma omp for schedule(static) nowait
  for (int i = 0; i < n; i++) {
    first = i < first ? i : first;
    last = i + 1;
  }
  *lo = first;
  *hi = last;
}

/* A function the compiler is not to inline: a sweep whose loops vectorise better compiled on their own
 * than inlined into a larger caller. */
#if defined(__GNUC__)
#define SPH_NOINLINE __attribute__((noinline))
#else
#define SPH_NOINLINE
#endif

/* A function to inline at every call: the inner sums of a sweep, whose loops are specialised on its
 * compile-time flags at each call (gcc 12 keeps a function called from four places out of line). */
#if defined(__GNUC__)
#define SPH_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define SPH_ALWAYS_INLINE inline
#endif

#endif
