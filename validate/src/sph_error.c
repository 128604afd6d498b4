#include "sph_error.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

int sph_error_set(sph_error *err, int code, const char *fmt, ...)
{
    if (err) {
        va_list ap;
        va_start(ap, fmt);
        err->code = code;
        vsnprintf(err->msg, sizeof err->msg, fmt, ap);
        va_end(ap);
    }
    return code;
}

void sph_error_clear(sph_error *err)
{
    if (err) {
        err->code = SPH_OK;
        err->msg[0] = '\0';
    }
}

const char *sph_error_name(int code)
{
    static const char *names[] = {"ok", "io", "nomem", "empty", "format", "nan",
                                  "column", "time", "range", "key", "math", "usage"};
    if (code < 0 || code >= (int)(sizeof names / sizeof names[0]))
        return "unknown";
    return names[code];
}

void sph_error_copy(char *dst, size_t cap, const char *src)
{
    size_t n = strlen(src);
    if (cap == 0)
        return;
    if (n >= cap)
        n = cap - 1;
    memcpy(dst, src, n);
    dst[n] = '\0';
}
