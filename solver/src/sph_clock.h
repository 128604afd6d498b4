/* Monotonic wall clock in seconds. */
#ifndef SPH_CLOCK_H
#define SPH_CLOCK_H
#include <time.h>
static inline double sph_clock(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}
#endif
