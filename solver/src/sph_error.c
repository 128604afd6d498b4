#include "sph_error.h"

#include <stdarg.h>
#include <stdio.h>

static _Thread_local char sph_last_error[1024];

int sph_error(int code, const char *fmt, ...)
{
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(sph_last_error, sizeof sph_last_error, fmt, ap);
  va_end(ap);
  return code;
}

const char *sph_error_message(void) { return sph_last_error; }

void sph_error_clear(void) { sph_last_error[0] = '\0'; }
