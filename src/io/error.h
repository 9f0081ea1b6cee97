/* error.h: the one status enum and the error record every module fills.
 *
 * Ownership: struct rs_error is a plain value owned by the caller; functions
 * that can fail take a `struct rs_error *err` (may be NULL) and fill it at the
 * point of failure with the file, line and column where the bad input is.
 *
 * API: stable (kept across versions; examples/hover.c uses it through the
 * installed include/rotorsizer/ and rotorsizer.pc). Other installed headers
 * may change between versions (doc/architecture.md).
 */
#ifndef RS_ERROR_H
#define RS_ERROR_H

#include <stddef.h>

enum rs_status {
	RS_OK = 0,
	RS_EINVAL = -1,    /* bad input value or syntax */
	RS_EIO = -2,       /* file cannot be read or written */
	RS_ENOMEM = -3,    /* out of memory */
	RS_ENOTFOUND = -4, /* unknown id or missing column */
	RS_ESOLVE = -5,    /* a solver did not converge or has no solution */
	RS_ERANGE = -6     /* outside the physical or modelled range */
};

struct rs_error {
	enum rs_status status;
	char file[512]; /* input file, or "" when not from a file */
	long line;      /* 1-based line in file, 0 when unknown */
	long column;    /* 1-based column (field) number, 0 when unknown */
	char msg[1024]; /* full message, "file:line: column 'name': ..." */
};

const char *rs_status_str(enum rs_status s);

/* Fill err (if non-NULL) and return status. The message is prefixed with
 * "file:line: " when file is non-NULL and line > 0, or "file: " when line is 0. */
enum rs_status rs_error_set(struct rs_error *err, enum rs_status status,
			    const char *file, long line, long column,
			    const char *fmt, ...)
	__attribute__((format(printf, 6, 7)));

void rs_error_clear(struct rs_error *err);

#endif
