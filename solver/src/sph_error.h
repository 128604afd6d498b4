/* Error codes and the last error message of the library (GSL-style: functions return a code). */
#ifndef SPH_ERROR_H
#define SPH_ERROR_H

enum sph_status {
  SPH_OK = 0,
  SPH_EINVAL = 1, /* invalid input: a case key, a parameter, an argument */
  SPH_ENOMEM = 2,
  SPH_EIO = 3,    /* a file could not be read or written */
  SPH_ENAN = 4,   /* NaN or Inf in the solution */
  SPH_EJAC = 5,   /* J <= 0 at a particle */
  SPH_ESING = 6,  /* a singular moment matrix in the kernel correction */
  SPH_EFAIL = 7   /* the run broke down (any failure after the first step started) */
};

/* Records a printf-style message; returns code, so that `return sph_error(SPH_EINVAL, ...)` works. */
int sph_error(int code, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
const char *sph_error_message(void);
void sph_error_clear(void);

#endif
