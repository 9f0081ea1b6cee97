/* outfile.h: output files that appear whole or not at all.
 *
 * A regular file (or a new one) is written under a temporary name in the
 * same folder and renamed into place on commit, so that a failed or
 * interrupted run leaves the old file (or nothing) behind. A target that
 * exists and is not a regular file (a device such as /dev/full or
 * /dev/stdout, a pipe) is written directly: renaming over it would replace
 * the device node, which root is allowed to do.
 *
 * Ownership: a struct outfile is a caller-owned value; every successful
 * outfile_open() is followed by exactly one outfile_commit() or
 * outfile_abort(), which close the stream.
 */
#ifndef RS_OUTFILE_H
#define RS_OUTFILE_H

#include <stdbool.h>
#include <stdio.h>

#include "error.h"

struct outfile {
	FILE *f;              /* write here */
	char path[4096];
	char tmp[4200];       /* "" when writing directly */
};

/* True when path exists and is not a regular file (written directly). */
bool outfile_is_special(const char *path);

/* mode: "w" or "wb". */
enum rs_status outfile_open(struct outfile *o, const char *path, const char *mode, struct rs_error *err);
/* Flush, sync, close and rename into place; on any failure the temporary
 * file is removed and the error names the path and the cause. */
enum rs_status outfile_commit(struct outfile *o, struct rs_error *err);
/* Close and remove the temporary file (nothing is left behind). */
void outfile_abort(struct outfile *o);

#endif
