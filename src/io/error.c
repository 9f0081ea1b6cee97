/* error.c: status strings and the error record. */
#include "error.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

const char *rs_status_str(enum rs_status s)
{
	switch (s) {
	case RS_OK: return "ok";
	case RS_EINVAL: return "invalid input";
	case RS_EIO: return "input/output error";
	case RS_ENOMEM: return "out of memory";
	case RS_ENOTFOUND: return "not found";
	case RS_ESOLVE: return "no solution";
	case RS_ERANGE: return "out of range";
	}
	return "unknown status";
}

void rs_error_clear(struct rs_error *err)
{
	if (err)
		memset(err, 0, sizeof *err);
}

enum rs_status rs_error_set(struct rs_error *err, enum rs_status status,
			    const char *file, long line, long column,
			    const char *fmt, ...)
{
	if (!err)
		return status;
	err->status = status;
	err->line = line;
	err->column = column;
	snprintf(err->file, sizeof err->file, "%s", file ? file : "");
	size_t n = 0;
	if (file && *file) {
		int k = line > 0 && column > 0 ? snprintf(err->msg, sizeof err->msg, "%s:%ld:%ld: ", file, line, column)
			: line > 0		  ? snprintf(err->msg, sizeof err->msg, "%s:%ld: ", file, line)
						  : snprintf(err->msg, sizeof err->msg, "%s: ", file);
		n = k > 0 ? (size_t)k : 0;
		if (n >= sizeof err->msg)
			n = sizeof err->msg - 1;
	}
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(err->msg + n, sizeof err->msg - n, fmt, ap);
	va_end(ap);
	return status;
}
