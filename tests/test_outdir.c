/* test_outdir.c: report folders that appear whole or not at all (src/io/outdir.c). */
#include <dirent.h>
#include <signal.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "outdir.h"
#include "testutil.h"

static char base[] = "/tmp/rs_outdir_XXXXXX";

static const char *path_in(const char *name)
{
	static char buf[4][512];
	static int k;
	k = (k + 1) % 4;
	snprintf(buf[k], sizeof buf[k], "%s/%s", base, name);
	return buf[k];
}

static bool exists(const char *path)
{
	struct stat st;
	return lstat(path, &st) == 0;
}

static void put(const char *path, const char *text)
{
	FILE *f = fopen(path, "w");
	assert_non_null(f);
	fputs(text, f);
	assert_int_equal(fclose(f), 0);
}

static bool has_text(const char *path, const char *text)
{
	char buf[256] = "";
	FILE *f = fopen(path, "r");
	if (!f)
		return false;
	size_t n = fread(buf, 1, sizeof buf - 1, f);
	fclose(f);
	buf[n] = '\0';
	return strcmp(buf, text) == 0;
}

/* Entries of the test folder whose name starts with PREFIX. */
static int count_prefixed(const char *prefix)
{
	DIR *d = opendir(base);
	int n = 0;
	assert_non_null(d);
	for (struct dirent *e; (e = readdir(d));)
		n += strncmp(e->d_name, prefix, strlen(prefix)) == 0;
	closedir(d);
	return n;
}

/* Write a report holding one file with TEXT into NAME. */
static enum rs_status write_report(const char *name, const char *text, struct rs_error *err)
{
	struct outdir od;
	enum rs_status st = outdir_begin(&od, path_in(name), err);
	if (st != RS_OK)
		return st;
	char file[PATH_MAX + 32];
	snprintf(file, sizeof file, "%s/report.md", od.tmp);
	put(file, text);
	return outdir_commit(&od, err);
}

static void test_new_and_replaced(void **state)
{
	(void)state;
	struct rs_error err = {0};
	char f[600];
	assert_int_equal(write_report("a", "one\n", &err), RS_OK);
	snprintf(f, sizeof f, "%s/report.md", path_in("a"));
	assert_true(has_text(f, "one\n"));
	assert_true(exists(path_in("a/" OUTDIR_MARKER)));
	assert_int_equal(write_report("a/", "two\n", &err), RS_OK); /* trailing slash */
	assert_true(has_text(f, "two\n"));
	assert_int_equal(count_prefixed("a."), 0); /* no tmp or old folder left */
	/* a missing parent folder is made */
	assert_int_equal(write_report("deeper/b", "three\n", &err), RS_OK);
	assert_true(exists(path_in("deeper/b/report.md")));
}

static void test_refusals(void **state)
{
	(void)state;
	struct rs_error err = {0};
	/* someone's folder with a file in it is never replaced */
	assert_int_equal(mkdir(path_in("mine"), 0777), 0);
	put(path_in("mine/notes.txt"), "keep me\n");
	assert_int_not_equal(write_report("mine", "x\n", &err), RS_OK);
	assert_non_null(strstr(err.msg, "not a rotorsizer report"));
	assert_true(has_text(path_in("mine/notes.txt"), "keep me\n"));
	/* a symbolic link, "." and ".." are refused */
	assert_int_equal(symlink("mine", path_in("link")), 0);
	memset(&err, 0, sizeof err);
	assert_int_not_equal(write_report("link", "x\n", &err), RS_OK);
	assert_true(has_text(path_in("mine/notes.txt"), "keep me\n"));
	struct outdir od;
	assert_int_not_equal(outdir_begin(&od, ".", &err), RS_OK);
	assert_int_not_equal(outdir_begin(&od, "..", &err), RS_OK);
	assert_int_equal(count_prefixed("mine."), 0);
	assert_int_equal(count_prefixed("link."), 0);
}

static void test_abort_leaves_nothing(void **state)
{
	(void)state;
	struct rs_error err = {0};
	struct outdir od;
	assert_int_equal(write_report("c", "old\n", &err), RS_OK);
	assert_int_equal(outdir_begin(&od, path_in("c"), &err), RS_OK);
	char file[PATH_MAX + 32];
	snprintf(file, sizeof file, "%s/report.md", od.tmp);
	put(file, "half\n");
	outdir_abort(&od);
	assert_int_equal(count_prefixed("c."), 0);
	assert_true(has_text(path_in("c/report.md"), "old\n"));
}

static volatile sig_atomic_t got;
static void on_signal(int sig)
{
	(void)sig;
	got++;
}

/* A SIGINT or SIGTERM that comes while a report is written arrives after
 * the report is in place (commit) or gone (abort), never in between. */
static void test_signals_held(void **state)
{
	(void)state;
	struct rs_error err = {0};
	struct sigaction sa = {0}, old_int, old_term;
	sa.sa_handler = on_signal;
	sigemptyset(&sa.sa_mask);
	assert_int_equal(sigaction(SIGINT, &sa, &old_int), 0);
	assert_int_equal(sigaction(SIGTERM, &sa, &old_term), 0);
	got = 0;

	struct outdir od;
	assert_int_equal(outdir_begin(&od, path_in("d"), &err), RS_OK);
	raise(SIGINT);
	assert_int_equal(got, 0); /* held while the report is written */
	char file[PATH_MAX + 32];
	snprintf(file, sizeof file, "%s/report.md", od.tmp);
	put(file, "whole\n");
	assert_int_equal(outdir_commit(&od, &err), RS_OK);
	assert_int_equal(got, 1); /* delivered once it is in place */
	assert_true(has_text(path_in("d/report.md"), "whole\n"));

	assert_int_equal(outdir_begin(&od, path_in("d"), &err), RS_OK);
	raise(SIGTERM);
	assert_int_equal(got, 1);
	outdir_abort(&od);
	assert_int_equal(got, 2);
	assert_int_equal(count_prefixed("d."), 0);

	/* the mask is as it was: a signal now is delivered at once */
	raise(SIGINT);
	assert_int_equal(got, 3);
	/* a refused place holds nothing back either */
	assert_int_not_equal(outdir_begin(&od, ".", &err), RS_OK);
	raise(SIGINT);
	assert_int_equal(got, 4);
	sigaction(SIGINT, &old_int, NULL);
	sigaction(SIGTERM, &old_term, NULL);
}

int main(void)
{
	assert_non_null(mkdtemp(base));
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_new_and_replaced),
		cmocka_unit_test(test_refusals),
		cmocka_unit_test(test_abort_leaves_nothing),
		cmocka_unit_test(test_signals_held),
	};
	int rc = cmocka_run_group_tests(tests, NULL, NULL);
	char cmd[600];
	snprintf(cmd, sizeof cmd, "rm -rf '%s'", base);
	if (system(cmd) != 0)
		rc = 1;
	return rc;
}
