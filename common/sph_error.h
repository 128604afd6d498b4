/* Error codes and the last error message, shared by the solver and the harness (GSL-style:
 * functions return a code; the message of the last error is kept per thread). */
#ifndef SPH_ERROR_H
#define SPH_ERROR_H

enum sph_status {
  SPH_OK = 0,
  SPH_EINVAL = 1,   /* invalid input: a case key, a parameter, an argument */
  SPH_ENOMEM = 2,
  SPH_EIO = 3,      /* a file could not be read or written */
  SPH_ENAN = 4,     /* NaN or Inf in the solution or in a series */
  SPH_EJAC = 5,     /* J <= 0 at a particle */
  SPH_ESING = 6,    /* a singular moment matrix in the kernel correction */
  SPH_EFAIL = 7,    /* the run broke down (any failure after the first step started) */
  SPH_EEMPTY = 8,   /* a series without header or data rows */
  SPH_EFORMAT = 9,  /* a malformed row, field or key */
  SPH_ECOLUMN = 10, /* a required column missing or duplicated */
  SPH_ETIME = 11,   /* time not increasing, a missing output time, a wrong span */
  SPH_ERANGE = 12,  /* the time ranges of two series do not overlap */
  SPH_EMATH = 13,   /* a metric undefined (zero normalisation) or a GSL failure */
  SPH_EUSAGE = 14,  /* a bad command line */
  SPH_ERESOURCE = 15 /* a run that does not fit the machine (memory) or would not end (steps) */
};

/* Records a printf-style message; returns code, so that `return sph_error(SPH_EINVAL, ...)` works.
 * The arguments may include sph_error_message() itself (to prefix a context). */
int sph_error(int code, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
const char *sph_error_message(void);
void sph_error_clear(void);
/* A short name of a code ("io", "format", ...), for one-line messages. */
const char *sph_error_name(int code);

#endif
