/* libFuzzer target: the case parser on arbitrary bytes (with one arbitrary --set override taken
 * from the input's last line). It must return a code and a message, never crash, hang or leak. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sph_case.h"
#include "sph_error.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  char *text = malloc(size + 1);
  if (!text)
    return 0;
  memcpy(text, data, size);
  text[size] = '\0';
  char *last = strrchr(text, '\n'), *set[1] = {last && strchr(last, '=') ? last + 1 : NULL};
  FILE *f = fmemopen(text, size, "r");
  if (f) {
    sph_case *c = malloc(sizeof *c);
    if (c) {
      const int rc = sph_case_load_stream(c, f, "fuzz.ini", set[0] ? 1 : 0, set);
      if (rc && !*sph_error_message())
        abort(); /* every error names its cause */
      free(c);
    }
    fclose(f);
  }
  free(text);
  return 0;
}
