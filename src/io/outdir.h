/* outdir.h: report folders that appear whole or not at all.
 *
 * A report is written into a temporary folder next to its place
 * (DIR.tmp-XXXXXX) and moved into place on commit: atomically exchanged
 * with an earlier report where the kernel can (renameat2 RENAME_EXCHANGE),
 * else the earlier one is moved aside, the new one in, and the old removed
 * (put back if the move fails). A committed folder holds a marker file,
 * OUTDIR_MARKER; only a folder with the marker, an empty folder or a folder
 * holding nothing but a report.md (a `point --report` summary of an earlier
 * version) is ever replaced, so that --out pointing at someone's folder
 * fails instead of deleting it. The place must not be a symbolic link, ".",
 * ".." or "/"; trailing slashes are dropped.
 *
 * Interruption: from outdir_begin() to the end of outdir_commit() or
 * outdir_abort() the signals that end a run from the terminal or a job
 * control (SIGINT, SIGTERM, SIGHUP, SIGQUIT) are held back, and arrive
 * once the report is in place or gone: Ctrl-C while a report is being
 * written leaves neither a half report nor the temporary folder. (Callers
 * compute first and write afterwards, so this is a fraction of a second.)
 * SIGKILL or a power cut can still leave a DIR.tmp-XXXXXX behind, never a
 * half report in DIR.
 *
 * Ownership: a struct outdir is a caller-owned value; every successful
 * outdir_begin() is followed by exactly one outdir_commit() or
 * outdir_abort(), which remove the temporary folder unless it was moved
 * into place.
 */
#ifndef RS_OUTDIR_H
#define RS_OUTDIR_H

#include <limits.h>
#include <signal.h>
#include <stdbool.h>

#include "error.h"

#define OUTDIR_MARKER ".rotorsizer-report"

struct outdir {
	char dir[PATH_MAX];      /* the place, normalised */
	char tmp[PATH_MAX + 16]; /* write the report here */
	sigset_t saved;          /* the signal mask before outdir_begin */
	bool held;               /* the interrupting signals are held back */
};

/* Check the place and create the temporary folder (and the place's parent
 * folder when missing). */
enum rs_status outdir_begin(struct outdir *o, const char *dir, struct rs_error *err);
/* Write the marker and move the temporary folder into place. */
enum rs_status outdir_commit(struct outdir *o, struct rs_error *err);
void outdir_abort(struct outdir *o);

#endif
