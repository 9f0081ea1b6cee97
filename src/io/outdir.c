/* outdir.c: report folders written whole or not at all (outdir.h). */
#define _GNU_SOURCE /* renameat2, nftw */
#include "outdir.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <ftw.h>
#include <stdbool.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static int rm_entry(const char *path, const struct stat *sb, int flag, struct FTW *ftw)
{
	(void)sb;
	(void)flag;
	(void)ftw;
	return remove(path);
}

static int rm_tree(const char *dir)
{
	return nftw(dir, rm_entry, 16, FTW_DEPTH | FTW_PHYS);
}

/* Drop trailing slashes; refuse "", "/", "." and ".." as the last part. */
static enum rs_status normalise(const char *in, char *out, size_t n, struct rs_error *err)
{
	size_t len = strlen(in);
	if (len == 0)
		return rs_error_set(err, RS_EINVAL, NULL, 0, 0, "the report folder is empty");
	if (len >= n)
		return rs_error_set(err, RS_EINVAL, in, 0, 0, "report path too long");
	memcpy(out, in, len + 1);
	while (len > 1 && out[len - 1] == '/')
		out[--len] = '\0';
	const char *base = strrchr(out, '/');
	base = base ? base + 1 : out;
	if (!*base || !strcmp(base, ".") || !strcmp(base, ".."))
		return rs_error_set(err, RS_EINVAL, in, 0, 0,
				    "not a folder a report can be moved into (give a new or report folder's name)");
	return RS_OK;
}

/* A folder with the marker, an empty one, or one with only a report.md. */
static bool replaceable(const char *dir)
{
	DIR *dp = opendir(dir);
	bool marker = false, report_md = false;
	int n = 0;
	if (!dp)
		return false;
	for (struct dirent *e; (e = readdir(dp));) {
		if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, ".."))
			continue;
		n++;
		marker |= !strcmp(e->d_name, OUTDIR_MARKER);
		report_md |= !strcmp(e->d_name, "report.md");
	}
	closedir(dp);
	return marker || n == 0 || (n == 1 && report_md);
}

/* The place may be taken: it does not exist, or is a replaceable folder. */
static enum rs_status check_place(const char *dir, bool *exists, struct rs_error *err)
{
	struct stat sb;
	*exists = false;
	if (lstat(dir, &sb) != 0) {
		if (errno == ENOENT)
			return RS_OK;
		return rs_error_set(err, RS_EIO, dir, 0, 0, "cannot inspect: %s", strerror(errno));
	}
	*exists = true;
	if (S_ISLNK(sb.st_mode))
		return rs_error_set(err, RS_EIO, dir, 0, 0, "is a symbolic link: give the folder it points to");
	if (!S_ISDIR(sb.st_mode))
		return rs_error_set(err, RS_EIO, dir, 0, 0, "exists and is not a folder: not replaced");
	if (!replaceable(dir))
		return rs_error_set(err, RS_EIO, dir, 0, 0,
				    "exists and is not a rotorsizer report (no %s in it): not replaced",
				    OUTDIR_MARKER);
	return RS_OK;
}

/* Hold back the signals that interrupt a run, until release(). */
static void hold(struct outdir *o)
{
	sigset_t s;
	sigemptyset(&s);
	sigaddset(&s, SIGINT);
	sigaddset(&s, SIGTERM);
	sigaddset(&s, SIGHUP);
	sigaddset(&s, SIGQUIT);
	o->held = sigprocmask(SIG_BLOCK, &s, &o->saved) == 0;
}

/* The mask as it was: a signal that came meanwhile is delivered now. */
static void release(struct outdir *o)
{
	if (o->held)
		sigprocmask(SIG_SETMASK, &o->saved, NULL);
	o->held = false;
}

enum rs_status outdir_begin(struct outdir *o, const char *dir, struct rs_error *err)
{
	enum rs_status st;
	bool exists;
	char parent[PATH_MAX];
	o->tmp[0] = '\0';
	o->held = false;
	if ((st = normalise(dir, o->dir, sizeof o->dir, err)) != RS_OK ||
	    (st = check_place(o->dir, &exists, err)) != RS_OK)
		return st;
	snprintf(parent, sizeof parent, "%s", o->dir);
	char *slash = strrchr(parent, '/');
	if (slash && slash != parent) {
		*slash = '\0';
		if (mkdir(parent, 0777) != 0 && errno != EEXIST)
			return rs_error_set(err, RS_EIO, parent, 0, 0, "cannot create folder: %s", strerror(errno));
	}
	snprintf(o->tmp, sizeof o->tmp, "%s.tmp-XXXXXX", o->dir);
	hold(o);
	if (!mkdtemp(o->tmp)) {
		o->tmp[0] = '\0';
		release(o);
		return rs_error_set(err, RS_EIO, o->dir, 0, 0, "cannot create a temporary folder: %s", strerror(errno));
	}
	return RS_OK;
}

static enum rs_status write_marker(const struct outdir *o, struct rs_error *err)
{
	char path[PATH_MAX + 64];
	snprintf(path, sizeof path, "%s/%s", o->tmp, OUTDIR_MARKER);
	FILE *f = fopen(path, "w");
	if (!f)
		return rs_error_set(err, RS_EIO, path, 0, 0, "cannot write: %s", strerror(errno));
	fputs("rotorsizer report folder, format 1: replaced whole by the next report written here\n", f);
	if (ferror(f) | (fclose(f) != 0))
		return rs_error_set(err, RS_EIO, path, 0, 0, "cannot write: %s", strerror(errno));
	/* the permissions of a folder made the usual way (mkdtemp gives 0700) */
	mode_t mask = umask(0);
	umask(mask);
	if (chmod(o->tmp, 0777 & ~mask) != 0)
		return rs_error_set(err, RS_EIO, o->tmp, 0, 0, "cannot set permissions: %s", strerror(errno));
	return RS_OK;
}

/* Without RENAME_EXCHANGE: the old aside, the new in (the old put back on failure), the old removed. */
static enum rs_status replace_by_steps(struct outdir *o, struct rs_error *err)
{
	char old[PATH_MAX + 16];
	snprintf(old, sizeof old, "%s.old-XXXXXX", o->dir);
	if (!mkdtemp(old) || rmdir(old) != 0)
		return rs_error_set(err, RS_EIO, o->dir, 0, 0, "cannot name a place for the earlier report: %s",
				    strerror(errno));
	if (rename(o->dir, old) != 0)
		return rs_error_set(err, RS_EIO, o->dir, 0, 0, "cannot move the earlier report aside: %s",
				    strerror(errno));
	if (rename(o->tmp, o->dir) != 0) {
		int e = errno;
		if (rename(old, o->dir) != 0)
			return rs_error_set(err, RS_EIO, o->dir, 0, 0,
					    "cannot move the report into place (%s), and the earlier report is left at %s",
					    strerror(e), old);
		return rs_error_set(err, RS_EIO, o->dir, 0, 0, "cannot move the report into place: %s", strerror(e));
	}
	o->tmp[0] = '\0';
	if (rm_tree(old) != 0)
		return rs_error_set(err, RS_EIO, old, 0, 0,
				    "the report is in place, but the earlier one could not be removed from here: %s",
				    strerror(errno));
	return RS_OK;
}

/* Move the report into place; the caller removes what is left in tmp. */
static enum rs_status commit(struct outdir *o, struct rs_error *err)
{
	enum rs_status st;
	bool exists;
	if ((st = write_marker(o, err)) != RS_OK || (st = check_place(o->dir, &exists, err)) != RS_OK)
		return st;
	if (!exists) {
		if (rename(o->tmp, o->dir) != 0)
			return rs_error_set(err, RS_EIO, o->dir, 0, 0, "cannot move the report into place: %s",
					    strerror(errno));
		o->tmp[0] = '\0';
		return RS_OK;
	}
	/* the new report and the old swap places at once; the old is then in tmp */
	if (renameat2(AT_FDCWD, o->tmp, AT_FDCWD, o->dir, RENAME_EXCHANGE) == 0) {
		if (rm_tree(o->tmp) != 0)
			st = rs_error_set(err, RS_EIO, o->tmp, 0, 0,
					  "the report is in place, but the earlier one could not be removed from here: %s",
					  strerror(errno));
		o->tmp[0] = '\0';
		return st;
	}
	return replace_by_steps(o, err);
}

enum rs_status outdir_commit(struct outdir *o, struct rs_error *err)
{
	enum rs_status st = commit(o, err);
	outdir_abort(o);
	return st;
}

void outdir_abort(struct outdir *o)
{
	if (o->tmp[0])
		rm_tree(o->tmp);
	o->tmp[0] = '\0';
	release(o);
}
