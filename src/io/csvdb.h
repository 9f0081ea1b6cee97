/* csvdb.h: typed reading of CSV files through libcsv.
 *
 * A table is read whole into memory (strings), its header mapped by name so
 * that columns may come in any order and extra columns are ignored. Typed
 * getters parse a field strictly (the whole field, finite, within a stated
 * range) and report failures as "file:line: column 'name': ...", where line
 * is the physical line in the file the record starts on.
 *
 * Handles: quoted fields (with embedded commas, quotes and newlines), CRLF or
 * LF line ends, a UTF-8 byte-order mark, blank lines (skipped), an empty file
 * or a header-only file (zero rows; an empty file is an error only when a
 * required column is asked for).
 *
 * Ownership: csvdb_read() returns a table the caller frees with csvdb_free().
 * Strings returned by csvdb_str() live as long as the table.
 */
#ifndef RS_CSVDB_H
#define RS_CSVDB_H

#include <stdbool.h>
#include <stddef.h>

#include "error.h"

struct csvdb;

struct csvdb *csvdb_read(const char *path, struct rs_error *err);
/* The same from len bytes in memory (buf need not be NUL-terminated); path
 * names the text in messages and csvdb_path(). The table copies what it keeps. */
struct csvdb *csvdb_parse(const char *path, const char *buf, size_t len, struct rs_error *err);
void csvdb_free(struct csvdb *t);

const char *csvdb_path(const struct csvdb *t);
size_t csvdb_rows(const struct csvdb *t);
size_t csvdb_ncols(const struct csvdb *t);
const char *csvdb_colname(const struct csvdb *t, int col);
/* The 1-based physical line a data row starts on (row 0 is the first data row). */
long csvdb_line(const struct csvdb *t, size_t row);

/* Index of a column by header name, or -1. With required=true a missing
 * column is an error ("file:1: missing required column 'name'"). */
int csvdb_col(const struct csvdb *t, const char *name, bool required,
	      struct rs_error *err);

/* The raw field (never NULL; "" when the row is short or col < 0). */
const char *csvdb_str(const struct csvdb *t, size_t row, int col);
bool csvdb_empty(const struct csvdb *t, size_t row, int col);

/* Parse a number. An empty field or col < 0: if required, an error;
 * otherwise *out = dflt and RS_OK. Values outside [lo, hi] are errors. */
enum rs_status csvdb_double(const struct csvdb *t, size_t row, int col,
			    bool required, double lo, double hi, double dflt,
			    double *out, struct rs_error *err);
enum rs_status csvdb_int(const struct csvdb *t, size_t row, int col,
			 bool required, long lo, long hi, long dflt,
			 long *out, struct rs_error *err);
/* A required non-empty string field, copied into buf (truncation is an error). */
enum rs_status csvdb_text(const struct csvdb *t, size_t row, int col,
			  bool required, char *buf, size_t bufsize,
			  struct rs_error *err);

/* Every non-empty value of column col must be unique; a repeat is an error
 * naming both lines ("file:9: column 'id': duplicate id \"x\" (first on line 3)"). */
enum rs_status csvdb_unique(const struct csvdb *t, int col, struct rs_error *err);

/* Strict number parsing shared with the CLI: the whole string, finite. */
/* The whole file, NUL-terminated (len excludes the NUL; the caller frees);
 * NULL with the error naming the file when it cannot be read. */
char *rs_read_file(const char *path, size_t *len, struct rs_error *err);
bool rs_parse_double(const char *s, double *out);
bool rs_parse_long(const char *s, long *out);

#endif
