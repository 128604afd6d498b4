/* The case as a FreeFEM include (reference/ reads it): parameters, initial data and, for an
 * exact case, the manufactured solution's macros. */
#ifndef SPH_FREEFEM_H
#define SPH_FREEFEM_H

#include "sph_case.h"

int sph_case_write_freefem(const sph_case *c, void *file);

#endif
