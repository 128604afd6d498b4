#include "sph_file.h"

#include <errno.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "sph_error.h"

static int tmp_name(char *buf, size_t len, const char *path)
{
  const int n = snprintf(buf, len, "%s.tmp", path);
  return n < 0 || (size_t)n >= len ? sph_error(SPH_EIO, "%s: path too long", path) : SPH_OK;
}

static int regular_or_absent(const char *path)
{
  struct stat st;
  if (lstat(path, &st) == 0 && !S_ISREG(st.st_mode))
    return sph_error(SPH_EIO, "%s: exists and is not a regular file; refusing to replace it", path);
  return SPH_OK;
}

void sph_file_remove(const char *path)
{
  struct stat st;
  if (lstat(path, &st) == 0 && S_ISREG(st.st_mode))
    remove(path);
}

int sph_file_check(const char *path)
{
  if (regular_or_absent(path))
    return SPH_EIO;
  char dir[4096];
  const char *slash = strrchr(path, '/');
  if (!slash)
    snprintf(dir, sizeof dir, ".");
  else if (slash == path)
    snprintf(dir, sizeof dir, "/");
  else if (snprintf(dir, sizeof dir, "%.*s", (int)(slash - path), path) >= (int)sizeof dir)
    return sph_error(SPH_EIO, "%s: path too long", path);
  struct stat st;
  if (stat(dir, &st) || !S_ISDIR(st.st_mode))
    return sph_error(SPH_EIO, "%s: directory %s does not exist", path, dir);
  if (access(dir, W_OK | X_OK))
    return sph_error(SPH_EIO, "%s: directory %s is not writable: %s", path, dir, strerror(errno));
  return SPH_OK;
}

FILE *sph_file_open(const char *path)
{
  char tmp[4096];
  if (tmp_name(tmp, sizeof tmp, path) || regular_or_absent(path) || regular_or_absent(tmp))
    return NULL;
  FILE *f = fopen(tmp, "w");
  if (!f)
    sph_error(SPH_EIO, "%s: cannot write: %s", tmp, strerror(errno));
  return f;
}

int sph_file_commit(FILE *f, const char *path, int ok)
{
  char tmp[4096];
  if (tmp_name(tmp, sizeof tmp, path)) {
    fclose(f);
    return SPH_EIO;
  }
  const int werr = ferror(f) || fflush(f) || (ok && fsync(fileno(f)));
  if (fclose(f) || werr) {
    remove(tmp);
    return sph_error(SPH_EIO, "%s: write error", tmp);
  }
  if (!ok) {
    remove(tmp);
    return SPH_OK;
  }
  if (regular_or_absent(path)) {
    remove(tmp);
    return SPH_EIO;
  }
  if (rename(tmp, path)) {
    const int e = errno;
    remove(tmp);
    return sph_error(SPH_EIO, "%s: cannot rename to %s: %s", tmp, path, strerror(e));
  }
  return SPH_OK;
}
