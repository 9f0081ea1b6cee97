/* outfile.c: write to a temporary name, rename into place. */
#include "outfile.h"

#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

bool outfile_is_special(const char *path)
{
	struct stat st;
	return stat(path, &st) == 0 && !S_ISREG(st.st_mode);
}

enum rs_status outfile_open(struct outfile *o, const char *path, const char *mode, struct rs_error *err)
{
	struct stat st;
	memset(o, 0, sizeof *o);
	if (snprintf(o->path, sizeof o->path, "%s", path) >= (int)sizeof o->path)
		return rs_error_set(err, RS_EINVAL, path, 0, 0, "path too long");
	if (stat(path, &st) == 0 && !S_ISREG(st.st_mode)) {
		if (!(o->f = fopen(path, mode)))
			return rs_error_set(err, RS_EIO, path, 0, 0, "cannot write: %s", strerror(errno));
		return RS_OK;
	}
	snprintf(o->tmp, sizeof o->tmp, "%s.tmp-XXXXXX", path);
	int fd = mkstemp(o->tmp);
	if (fd < 0) {
		int e = errno;
		o->tmp[0] = '\0';
		return rs_error_set(err, RS_EIO, path, 0, 0, "cannot write: %s", strerror(e));
	}
	/* mkstemp makes 0600; an output file gets the usual permissions */
	mode_t um = umask(0);
	umask(um);
	if (fchmod(fd, 0666 & ~um) != 0 || !(o->f = fdopen(fd, mode))) {
		int e = errno;
		close(fd);
		unlink(o->tmp);
		o->tmp[0] = '\0';
		return rs_error_set(err, RS_EIO, path, 0, 0, "cannot write: %s", strerror(e));
	}
	return RS_OK;
}

enum rs_status outfile_commit(struct outfile *o, struct rs_error *err)
{
	int e = 0;
	if (fflush(o->f) != 0 || ferror(o->f))
		e = errno ? errno : EIO;
	if (!e && o->tmp[0] && fsync(fileno(o->f)) != 0)
		e = errno;
	if (fclose(o->f) != 0 && !e)
		e = errno ? errno : EIO;
	o->f = NULL;
	if (!e && o->tmp[0] && rename(o->tmp, o->path) != 0)
		e = errno;
	if (e) {
		if (o->tmp[0])
			unlink(o->tmp);
		o->tmp[0] = '\0';
		return rs_error_set(err, RS_EIO, o->path, 0, 0, "cannot write: %s", strerror(e));
	}
	o->tmp[0] = '\0';
	return RS_OK;
}

void outfile_abort(struct outfile *o)
{
	if (o->f)
		fclose(o->f);
	o->f = NULL;
	if (o->tmp[0])
		unlink(o->tmp);
	o->tmp[0] = '\0';
}
