/* Output files written whole or not at all, shared by the solver and the harness: the data go to
 * PATH.tmp beside the target, which is flushed, synced and renamed to PATH when complete, so a
 * killed run never leaves a half file under the final name. Only a regular file (or nothing) is
 * ever replaced. */
#ifndef SPH_FILE_H
#define SPH_FILE_H

#include <stdio.h>

/* Opens PATH.tmp for writing; NULL with sph_error_message() set (SPH_EIO) when PATH exists and is
 * not a regular file, or PATH.tmp cannot be created. */
FILE *sph_file_open(const char *path);
/* Closes f; with ok, syncs it and renames PATH.tmp to PATH, else removes PATH.tmp.
 * SPH_OK, or SPH_EIO with the message set (PATH.tmp removed). */
int sph_file_commit(FILE *f, const char *path, int ok);
/* Removes PATH if it is a regular file (a stale output); anything else is left alone. */
void sph_file_remove(const char *path);
/* SPH_OK when PATH may be written: it is absent or a regular file, and its directory is writable. */
int sph_file_check(const char *path);

#endif
