#include "sph_error.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

static _Thread_local char sph_last_error[1024];

int sph_error(int code, const char *fmt, ...)
{
  char buf[sizeof sph_last_error]; /* the arguments may include the previous message */
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  memcpy(sph_last_error, buf, sizeof buf);
  return code;
}

const char *sph_error_message(void) { return sph_last_error; }

void sph_error_clear(void) { sph_last_error[0] = '\0'; }

const char *sph_error_name(int code)
{
  static const char *const names[] = {"ok",    "inval",  "nomem",  "io",   "nan",   "jac",   "sing", "fail",
                                      "empty", "format", "column", "time", "range", "math", "usage", "resource"};
  if (code < 0 || code >= (int)(sizeof names / sizeof names[0]))
    return "unknown";
  return names[code];
}
