/* test_csvdb.c: the libcsv table reader on the awkward cases of real files. */
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "csvdb.h"
#include "testutil.h"

static char dir[] = "/tmp/rs_csvdb_XXXXXX";

static const char *write_file(const char *name, const char *text, size_t len)
{
	static char path[512];
	snprintf(path, sizeof path, "%s/%s", dir, name);
	FILE *f = fopen(path, "wb");
	assert_non_null(f);
	assert_int_equal(fwrite(text, 1, len, f), len);
	fclose(f);
	return path;
}
#define WRITE(name, lit) write_file(name, lit, sizeof(lit) - 1)

static void test_quoted_crlf_bom(void **state)
{
	(void)state;
	const char *p = WRITE("a.csv", "\xEF\xBB\xBFid,name,value\r\n"
				       "x,\"a, \"\"quoted\"\" name\",1.5\r\n"
				       "\r\n"
				       "y,\"two\nlines\",2\r\n"
				       "z,plain,3e2\r\n");
	struct rs_error err;
	struct csvdb *t = csvdb_read(p, &err);
	assert_non_null(t);
	assert_int_equal(csvdb_rows(t), 3);
	int id = csvdb_col(t, "id", true, &err), name = csvdb_col(t, "name", true, &err);
	int val = csvdb_col(t, "value", true, &err);
	assert_int_equal(id, 0); /* the BOM is not part of the first name */
	assert_string_equal(csvdb_str(t, 0, name), "a, \"quoted\" name");
	assert_string_equal(csvdb_str(t, 1, name), "two\nlines");
	/* Physical lines: the blank line counts, the embedded newline too. */
	assert_int_equal(csvdb_line(t, 0), 2);
	assert_int_equal(csvdb_line(t, 1), 4);
	assert_int_equal(csvdb_line(t, 2), 6);
	double v;
	assert_int_equal(csvdb_double(t, 2, val, true, 0, 1e3, 0, &v, &err), RS_OK);
	assert_close(v, 300.0, 0, 0);
	csvdb_free(t);
}

static void test_any_order_and_extra_columns(void **state)
{
	(void)state;
	const char *p = WRITE("b.csv", "extra,value,id\nq,7,x\n");
	struct rs_error err;
	struct csvdb *t = csvdb_read(p, &err);
	assert_non_null(t);
	assert_int_equal(csvdb_col(t, "id", true, &err), 2);
	assert_int_equal(csvdb_col(t, "missing", false, &err), -1);
	assert_int_equal(csvdb_col(t, "missing", true, &err), -1);
	assert_non_null(strstr(err.msg, "b.csv:1: missing required column 'missing'"));
	csvdb_free(t);
}

static void test_strict_numbers(void **state)
{
	(void)state;
	const char *p = WRITE("c.csv", "id,v\na,1.5x\nb,nan\nc,-3\nd,\ne,0x10\n");
	struct rs_error err;
	struct csvdb *t = csvdb_read(p, &err);
	assert_non_null(t);
	double v;
	assert_int_equal(csvdb_double(t, 0, 1, true, 0, 10, 0, &v, &err), RS_EINVAL);
	assert_non_null(strstr(err.msg, "c.csv:2:2: column 'v': expected a finite number, got \"1.5x\""));
	assert_int_equal(csvdb_double(t, 1, 1, true, 0, 10, 0, &v, &err), RS_EINVAL);
	assert_int_equal(csvdb_double(t, 2, 1, true, 0, 10, 0, &v, &err), RS_EINVAL);
	assert_non_null(strstr(err.msg, "c.csv:4:2: column 'v': expected a number in [0, 10], got \"-3\""));
	assert_int_equal(csvdb_double(t, 3, 1, true, 0, 10, 0, &v, &err), RS_EINVAL);
	assert_non_null(strstr(err.msg, "c.csv:5:2: column 'v': a value is required"));
	assert_int_equal(csvdb_double(t, 3, 1, false, 0, 10, 4.25, &v, &err), RS_OK);
	assert_close(v, 4.25, 0, 0);
	/* strtod would take hexadecimal and leading blanks; a database must not */
	assert_int_equal(csvdb_double(t, 4, 1, true, 0, 100, 0, &v, &err), RS_EINVAL);
	assert_non_null(strstr(err.msg, "c.csv:6:2: column 'v': expected a finite number, got \"0x10\""));
	long k;
	assert_int_equal(csvdb_int(t, 0, 1, true, 0, 10, 0, &k, &err), RS_EINVAL);
	csvdb_free(t);
	/* (libcsv trims blanks around unquoted fields; inside quotes they stay) */
	t = csvdb_read(WRITE("c2.csv", "id,v,n\na,\" 3\",+4\nb,\"3 \",4\nc,1e2,-0\n"), &err);
	assert_non_null(t);
	assert_int_equal(csvdb_double(t, 0, 1, true, 0, 10, 0, &v, &err), RS_EINVAL);
	assert_int_equal(csvdb_double(t, 1, 1, true, 0, 10, 0, &v, &err), RS_EINVAL);
	assert_int_equal(csvdb_double(t, 2, 1, true, 0, 1000, 0, &v, &err), RS_OK);
	assert_close(v, 100, 0, 0);
	assert_int_equal(csvdb_int(t, 0, 2, true, 0, 10, 0, &k, &err), RS_OK);
	assert_int_equal(k, 4);
	csvdb_free(t);
}

static void test_empty_and_header_only(void **state)
{
	(void)state;
	struct rs_error err;
	struct csvdb *t = csvdb_read(WRITE("d.csv", ""), &err);
	assert_non_null(t);
	assert_int_equal(csvdb_rows(t), 0);
	assert_int_equal(csvdb_col(t, "id", true, &err), -1);
	assert_non_null(strstr(err.msg, "empty file"));
	csvdb_free(t);
	t = csvdb_read(WRITE("e.csv", "id,v\r\n"), &err);
	assert_non_null(t);
	assert_int_equal(csvdb_rows(t), 0);
	assert_int_equal(csvdb_col(t, "v", true, &err), 1);
	csvdb_free(t);
}

static void test_malformed(void **state)
{
	(void)state;
	struct rs_error err;
	assert_null(csvdb_read(WRITE("f.csv", "id,v\na,\"unterminated\n"), &err));
	assert_non_null(strstr(err.msg, "f.csv:2: malformed CSV at end of file"));
	assert_null(csvdb_read(WRITE("g.csv", "id,id\na,b\n"), &err));
	assert_non_null(strstr(err.msg, "column 'id' appears twice"));
	assert_null(write_file("h.csv", "id\0x\n", 5) ? csvdb_read(write_file("h.csv", "id\0x\n", 5), &err) : NULL);
	assert_null(csvdb_read("/nonexistent/x.csv", &err));
	assert_int_equal(err.status, RS_EIO);
	/* a row shorter or longer than the header would shift or default fields */
	assert_null(csvdb_read(WRITE("r1.csv", "id,a,b\nx,1,2\ny,1\n"), &err));
	assert_non_null(strstr(err.msg, "r1.csv:3: expected 3 fields as in the header, got 2"));
	assert_null(csvdb_read(WRITE("r2.csv", "id,a\nx,1,2\n"), &err));
	assert_non_null(strstr(err.msg, "r2.csv:2: expected 2 fields as in the header, got 3"));
}

static void test_duplicates(void **state)
{
	(void)state;
	struct rs_error err;
	struct csvdb *t = csvdb_read(WRITE("i.csv", "id\na\nb\na\n"), &err);
	assert_non_null(t);
	assert_int_equal(csvdb_unique(t, 0, &err), RS_EINVAL);
	assert_non_null(strstr(err.msg, "i.csv:4:1: column 'id': duplicate id \"a\" (first on line 2)"));
	csvdb_free(t);
}

/* rs_read_file reads a file of any size whole (one read for a regular file:
 * sized by fstat, not a 64 KiB buffer per file), and csvdb_parse on the same
 * bytes in memory gives csvdb_read's table. */
static void test_read_whole_and_parse_memory(void **state)
{
	(void)state;
	static char text[20000];
	size_t len = 0;
	len += (size_t)snprintf(text, sizeof text, "id,value\n");
	for (int i = 0; len + 32 < sizeof text; i++)
		len += (size_t)snprintf(text + len, sizeof text - len, "r%d,%d.5\n", i, i);
	char p[512];
	snprintf(p, sizeof p, "%s", write_file("big.csv", text, len)); /* (a static buffer) */
	struct rs_error err;
	size_t n = 0;
	char *buf = rs_read_file(p, &n, &err);
	assert_non_null(buf);
	assert_int_equal(n, len);
	assert_int_equal(buf[n], '\0');
	assert_memory_equal(buf, text, len);
	free(buf);
	buf = rs_read_file(write_file("empty.csv", "", 0), &n, &err);
	assert_non_null(buf);
	assert_int_equal(n, 0);
	assert_int_equal(buf[0], '\0');
	free(buf);
	struct csvdb *a = csvdb_read(p, &err), *b = csvdb_parse("mem.csv", text, len, &err);
	assert_non_null(a);
	assert_non_null(b);
	assert_int_equal(csvdb_rows(a), csvdb_rows(b));
	for (size_t r = 0; r < csvdb_rows(a); r++) {
		assert_string_equal(csvdb_str(a, r, 1), csvdb_str(b, r, 1));
		assert_int_equal(csvdb_line(a, r), csvdb_line(b, r));
	}
	assert_string_equal(csvdb_path(b), "mem.csv");
	csvdb_free(a);
	csvdb_free(b);
	/* not NUL-terminated, and a NUL inside is refused as in a file */
	b = csvdb_parse("mem.csv", "a,b\n1,2\nXX", 8, &err);
	assert_non_null(b);
	assert_int_equal(csvdb_rows(b), 1);
	assert_string_equal(csvdb_str(b, 0, 1), "2");
	csvdb_free(b);
	assert_null(csvdb_parse("mem.csv", "a,b\n1\0,2\n", 9, &err));
	assert_non_null(strstr(err.msg, "NUL"));
}

int main(void)
{
	assert_non_null(mkdtemp(dir));
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_quoted_crlf_bom),
		cmocka_unit_test(test_any_order_and_extra_columns),
		cmocka_unit_test(test_strict_numbers),
		cmocka_unit_test(test_empty_and_header_only),
		cmocka_unit_test(test_malformed),
		cmocka_unit_test(test_duplicates),
		cmocka_unit_test(test_read_whole_and_parse_memory),
	};
	int rc = cmocka_run_group_tests(tests, NULL, NULL);
	char cmd[600];
	snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
	if (system(cmd) != 0)
		rc = 1;
	return rc;
}
