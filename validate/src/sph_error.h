#ifndef SPH_ERROR_H
#define SPH_ERROR_H

#include <stddef.h>

enum sph_status {
    SPH_OK = 0,
    SPH_EIO,      /* file cannot be opened or read */
    SPH_ENOMEM,   /* allocation failed */
    SPH_EEMPTY,   /* no header or no data rows */
    SPH_EFORMAT,  /* malformed row, field or key */
    SPH_ENAN,     /* NaN or infinite value */
    SPH_ECOLUMN,  /* required column missing or duplicated */
    SPH_ETIME,    /* time not increasing, missing output time, wrong span */
    SPH_ERANGE,   /* time ranges of two series do not overlap */
    SPH_EKEY,     /* unknown or invalid key in a case file */
    SPH_EMATH,    /* metric undefined (zero normalisation) or GSL failure */
    SPH_EUSAGE    /* bad command line */
};

typedef struct {
    int code;
    char msg[1024];
} sph_error;

#if defined(__GNUC__)
#define SPH_PRINTF(a, b) __attribute__((format(printf, a, b)))
#else
#define SPH_PRINTF(a, b)
#endif

int sph_error_set(sph_error *err, int code, const char *fmt, ...) SPH_PRINTF(3, 4);
void sph_error_clear(sph_error *err);
const char *sph_error_name(int code);
void sph_error_copy(char *dst, size_t cap, const char *src);

#endif
