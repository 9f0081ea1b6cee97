/* csvdb.c: CSV tables through libcsv, with strict typed field access. */
#include "csvdb.h"

#include <csv.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

struct csvdb {
	char *path;
	char **fields;     /* all fields of all records, header first (into text) */
	size_t nfields, capfields;
	char *text;        /* every field, NUL-terminated, one after another: one
			    * allocation for the table, not one per field */
	size_t ntext, captext;
	size_t *off;       /* while parsing: each field's offset in text (which moves) */
	size_t *rec_start; /* index into fields of each record's first field */
	size_t *rec_len;   /* fields in each record */
	long *rec_line;    /* physical line each record starts on */
	size_t nrec, caprec;
	/* parse state */
	long cur_line;
	size_t cur_nf;
	bool oom;
};

static bool grow(void **p, size_t *cap, size_t need, size_t elem)
{
	if (need <= *cap)
		return true;
	size_t ncap = *cap ? *cap * 2 : 64;
	while (ncap < need)
		ncap *= 2;
	void *q = realloc(*p, ncap * elem);
	if (!q)
		return false;
	*p = q;
	*cap = ncap;
	return true;
}

static bool begin_record(struct csvdb *t, long line)
{
	size_t c = t->caprec;
	if (!grow((void **)&t->rec_start, &c, t->nrec + 1, sizeof *t->rec_start))
		return false;
	c = t->caprec;
	if (!grow((void **)&t->rec_len, &c, t->nrec + 1, sizeof *t->rec_len))
		return false;
	c = t->caprec;
	if (!grow((void **)&t->rec_line, &c, t->nrec + 1, sizeof *t->rec_line))
		return false;
	t->caprec = c;
	t->rec_start[t->nrec] = t->nfields;
	t->rec_len[t->nrec] = 0;
	t->rec_line[t->nrec] = line;
	t->nrec++;
	return true;
}

static void on_field(void *s, size_t len, void *data)
{
	struct csvdb *t = data;
	if (t->oom)
		return;
	if (t->cur_nf == 0) {
		long nl = 0;
		for (size_t i = 0; i < len; i++)
			nl += ((const char *)s)[i] == '\n';
		if (!begin_record(t, t->cur_line - nl)) {
			t->oom = true;
			return;
		}
	}
	if (!grow((void **)&t->text, &t->captext, t->ntext + len + 1, 1) ||
	    !grow((void **)&t->off, &t->capfields, t->nfields + 1, sizeof *t->off)) {
		t->oom = true;
		return;
	}
	if (len)
		memcpy(t->text + t->ntext, s, len);
	t->text[t->ntext + len] = '\0';
	t->off[t->nfields++] = t->ntext;
	t->ntext += len + 1;
	t->rec_len[t->nrec - 1]++;
	t->cur_nf++;
}

static void on_record(int c, void *data)
{
	(void)c;
	struct csvdb *t = data;
	t->cur_nf = 0;
}

void csvdb_free(struct csvdb *t)
{
	if (!t)
		return;
	free(t->fields);
	free(t->text);
	free(t->off);
	free(t->rec_start);
	free(t->rec_len);
	free(t->rec_line);
	free(t->path);
	free(t);
}

char *rs_read_file(const char *path, size_t *len, struct rs_error *err)
{
	/* POSIX read(2), not stdio: no FILE and no second buffer per file */
	int fd = open(path, O_RDONLY);
	char *buf = NULL;
	size_t n = 0, cap = 0, room = 4096;
	struct stat st;
	if (fd < 0) {
		rs_error_set(err, RS_EIO, path, 0, 0, "cannot open: %s", strerror(errno));
		return NULL;
	}
	/* A regular file's size, plus one byte to see the end and one for the
	 * NUL, is read in one call; other files grow by doubling. */
	if (fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size >= 0)
		room = (size_t)st.st_size + 2;
	for (;;) {
		if (!grow((void **)&buf, &cap, n + room, 1)) {
			rs_error_set(err, RS_ENOMEM, path, 0, 0, "out of memory");
			goto fail;
		}
		ssize_t k = read(fd, buf + n, cap - n - 1); /* room for the NUL */
		if (k < 0 && errno == EINTR)
			continue;
		if (k < 0) {
			rs_error_set(err, RS_EIO, path, 0, 0, "read error: %s", strerror(errno));
			goto fail;
		}
		if (k == 0)
			break;
		n += (size_t)k;
		room = n + 1 < cap ? 1 : 4096; /* the size was right: one more read sees the end */
	}
	close(fd);
	buf[n] = '\0';
	*len = n;
	return buf;
fail:
	free(buf);
	close(fd);
	return NULL;
}

struct csvdb *csvdb_read(const char *path, struct rs_error *err)
{
	size_t len = 0;
	char *buf = rs_read_file(path, &len, err);
	if (!buf)
		return NULL;
	struct csvdb *t = csvdb_parse(path, buf, len, err);
	free(buf);
	return t;
}

struct csvdb *csvdb_parse(const char *path, const char *buf, size_t len, struct rs_error *err)
{
	struct csv_parser p;
	bool parser_ready = false;
	struct csvdb *t = calloc(1, sizeof *t);
	if (!t || !(t->path = strdup(path))) {
		rs_error_set(err, RS_ENOMEM, path, 0, 0, "out of memory");
		goto fail;
	}
	if (memchr(buf, '\0', len)) {
		rs_error_set(err, RS_EINVAL, path, 0, 0, "not a text file (contains a NUL byte)");
		goto fail;
	}
	if (csv_init(&p, CSV_STRICT | CSV_STRICT_FINI) != 0) {
		rs_error_set(err, RS_ENOMEM, path, 0, 0, "cannot initialise the CSV parser");
		goto fail;
	}
	parser_ready = true;
	size_t pos = 0;
	if (len >= 3 && memcmp(buf, "\xEF\xBB\xBF", 3) == 0)
		pos = 3; /* UTF-8 byte-order mark */
	t->cur_line = 1;
	/* Feed one physical line at a time so that records know their line. */
	while (pos < len) {
		const char *nl = memchr(buf + pos, '\n', len - pos);
		size_t chunk = nl ? (size_t)(nl - (buf + pos)) + 1 : len - pos;
		if (csv_parse(&p, buf + pos, chunk, on_field, on_record, t) != chunk) {
			rs_error_set(err, RS_EINVAL, path, t->cur_line, 0,
				     "malformed CSV: %s", csv_strerror(csv_error(&p)));
			goto fail;
		}
		if (t->oom)
			break;
		pos += chunk;
		if (nl)
			t->cur_line++;
	}
	if (!t->oom && csv_fini(&p, on_field, on_record, t) != 0) {
		/* the last line of the file (cur_line is past a final newline) */
		rs_error_set(err, RS_EINVAL, path, len && buf[len - 1] == '\n' ? t->cur_line - 1 : t->cur_line, 0,
			     "malformed CSV at end of file: %s (an unterminated quote?)",
			     csv_strerror(csv_error(&p)));
		goto fail;
	}
	if (t->oom) {
		rs_error_set(err, RS_ENOMEM, path, 0, 0, "out of memory");
		goto fail;
	}
	/* Offsets into text become pointers once it no longer moves. */
	if (t->nfields && !(t->fields = malloc(t->nfields * sizeof *t->fields))) {
		rs_error_set(err, RS_ENOMEM, path, 0, 0, "out of memory");
		goto fail;
	}
	for (size_t i = 0; i < t->nfields; i++)
		t->fields[i] = t->text + t->off[i];
	free(t->off);
	t->off = NULL;
	/* The header's names must be unique and non-empty. */
	for (size_t i = 0; t->nrec > 0 && i < t->rec_len[0]; i++) {
		const char *a = t->fields[i];
		if (!*a) {
			rs_error_set(err, RS_EINVAL, path, t->rec_line[0], (long)i + 1,
				     "header: column %zu has no name", i + 1);
			goto fail;
		}
		for (size_t j = 0; j < i; j++)
			if (strcmp(a, t->fields[j]) == 0) {
				rs_error_set(err, RS_EINVAL, path, t->rec_line[0], (long)i + 1,
					     "header: column '%s' appears twice", a);
				goto fail;
			}
	}
	/* Every record has the header's number of fields: a short row would
	 * quietly take defaults for what it lacks, a long one hide a shift. */
	for (size_t r = 1; r < t->nrec; r++)
		if (t->rec_len[r] != t->rec_len[0]) {
			rs_error_set(err, RS_EINVAL, path, t->rec_line[r], 0,
				     "expected %zu fields as in the header, got %zu", t->rec_len[0], t->rec_len[r]);
			goto fail;
		}
	csv_free(&p);
	return t;
fail:
	if (parser_ready)
		csv_free(&p);
	csvdb_free(t);
	return NULL;
}

const char *csvdb_path(const struct csvdb *t) { return t->path; }
size_t csvdb_rows(const struct csvdb *t) { return t->nrec ? t->nrec - 1 : 0; }
size_t csvdb_ncols(const struct csvdb *t) { return t->nrec ? t->rec_len[0] : 0; }
long csvdb_line(const struct csvdb *t, size_t row) { return t->rec_line[row + 1]; }

const char *csvdb_colname(const struct csvdb *t, int col)
{
	if (col < 0 || (size_t)col >= csvdb_ncols(t))
		return "";
	return t->fields[col];
}

int csvdb_col(const struct csvdb *t, const char *name, bool required,
	      struct rs_error *err)
{
	for (size_t i = 0; i < csvdb_ncols(t); i++)
		if (strcmp(t->fields[i], name) == 0)
			return (int)i;
	if (required)
		rs_error_set(err, RS_ENOTFOUND, t->path, 1, 0,
			     t->nrec ? "missing required column '%s'"
				     : "empty file: no header (missing required column '%s')",
			     name);
	return -1;
}

const char *csvdb_str(const struct csvdb *t, size_t row, int col)
{
	if (col < 0 || row + 1 >= t->nrec || (size_t)col >= t->rec_len[row + 1])
		return "";
	return t->fields[t->rec_start[row + 1] + (size_t)col];
}

bool csvdb_empty(const struct csvdb *t, size_t row, int col)
{
	return csvdb_str(t, row, col)[0] == '\0';
}

/* Only the characters of a plain decimal number: strtod would also take
 * leading blanks, hexadecimal, "inf" and "nan". */
static bool plain_number(const char *s, const char *chars)
{
	return *s && strspn(s, chars) == strlen(s);
}

bool rs_parse_double(const char *s, double *out)
{
	char *end;
	if (!s || !plain_number(s, "0123456789+-.eE"))
		return false;
	errno = 0;
	double v = strtod(s, &end);
	if (end == s || *end != '\0' || errno == ERANGE || !isfinite(v))
		return false;
	*out = v;
	return true;
}

bool rs_parse_long(const char *s, long *out)
{
	char *end;
	if (!s || !plain_number(s, "0123456789+-"))
		return false;
	errno = 0;
	long v = strtol(s, &end, 10);
	if (end == s || *end != '\0' || errno == ERANGE)
		return false;
	*out = v;
	return true;
}

static enum rs_status field_error(const struct csvdb *t, size_t row, int col,
				  struct rs_error *err, const char *what)
{
	return rs_error_set(err, RS_EINVAL, t->path, csvdb_line(t, row), (long)col + 1,
			    "column '%s': %s, got \"%s\"", csvdb_colname(t, col), what,
			    csvdb_str(t, row, col));
}

static enum rs_status missing_value(const struct csvdb *t, size_t row, int col,
				    struct rs_error *err)
{
	return rs_error_set(err, RS_EINVAL, t->path, csvdb_line(t, row), (long)col + 1,
			    "column '%s': a value is required, got an empty field",
			    csvdb_colname(t, col));
}

enum rs_status csvdb_double(const struct csvdb *t, size_t row, int col,
			    bool required, double lo, double hi, double dflt,
			    double *out, struct rs_error *err)
{
	if (col < 0 || csvdb_empty(t, row, col)) {
		if (required)
			return col < 0 ? rs_error_set(err, RS_ENOTFOUND, t->path, 1, 0,
						      "missing required column")
				       : missing_value(t, row, col, err);
		*out = dflt;
		return RS_OK;
	}
	double v;
	char what[160];
	if (!rs_parse_double(csvdb_str(t, row, col), &v))
		return field_error(t, row, col, err, "expected a finite number");
	if (v < lo || v > hi) {
		snprintf(what, sizeof what, "expected a number in [%g, %g]", lo, hi);
		return field_error(t, row, col, err, what);
	}
	*out = v;
	return RS_OK;
}

enum rs_status csvdb_int(const struct csvdb *t, size_t row, int col,
			 bool required, long lo, long hi, long dflt,
			 long *out, struct rs_error *err)
{
	if (col < 0 || csvdb_empty(t, row, col)) {
		if (required)
			return col < 0 ? rs_error_set(err, RS_ENOTFOUND, t->path, 1, 0,
						      "missing required column")
				       : missing_value(t, row, col, err);
		*out = dflt;
		return RS_OK;
	}
	long v;
	char what[160];
	if (!rs_parse_long(csvdb_str(t, row, col), &v))
		return field_error(t, row, col, err, "expected a whole number");
	if (v < lo || v > hi) {
		snprintf(what, sizeof what, "expected a whole number in [%ld, %ld]", lo, hi);
		return field_error(t, row, col, err, what);
	}
	*out = v;
	return RS_OK;
}

enum rs_status csvdb_text(const struct csvdb *t, size_t row, int col,
			  bool required, char *buf, size_t bufsize,
			  struct rs_error *err)
{
	const char *s = csvdb_str(t, row, col);
	if (required && !*s)
		return col < 0 ? rs_error_set(err, RS_ENOTFOUND, t->path, 1, 0,
					      "missing required column")
			       : missing_value(t, row, col, err);
	size_t n = strlen(s);
	if (n >= bufsize) {
		char what[96];
		snprintf(what, sizeof what, "text longer than %zu characters", bufsize - 1);
		return field_error(t, row, col, err, what);
	}
	memcpy(buf, s, n + 1);
	return RS_OK;
}

enum rs_status csvdb_unique(const struct csvdb *t, int col, struct rs_error *err)
{
	size_t n = csvdb_rows(t);
	/* Quadratic, but the databases hold hundreds of rows, not millions. */
	for (size_t i = 0; i < n; i++) {
		const char *a = csvdb_str(t, i, col);
		if (!*a)
			continue;
		for (size_t j = 0; j < i; j++)
			if (strcmp(a, csvdb_str(t, j, col)) == 0)
				return rs_error_set(err, RS_EINVAL, t->path, csvdb_line(t, i),
						    (long)col + 1,
						    "column '%s': duplicate id \"%s\" (first on line %ld)",
						    csvdb_colname(t, col), a, csvdb_line(t, j));
	}
	return RS_OK;
}
