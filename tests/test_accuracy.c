/* test_accuracy.c: the shipped error band (accuracy.h): a missing file
 * claims nothing, a bad one is an error naming the file and line, and the
 * band text. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "testutil.h"
#include "accuracy.h"

static void write_file(const char *path, const char *text)
{
	FILE *f = fopen(path, "w");
	assert_non_null(f);
	fputs(text, f);
	fclose(f);
}

static void test_missing(void **state)
{
	(void)state;
	struct rs_accuracy a;
	struct rs_error err = {0};
	assert_int_equal(accuracy_load("/nonexistent/accuracy.csv", &a, &err), RS_OK);
	assert_false(a.known);
	assert_true(isnan(a.power_rms));
}

static void test_good_and_bad(void **state)
{
	(void)state;
	char path[] = "/tmp/rs-test-accuracy-XXXXXX";
	int fd = mkstemp(path);
	assert_true(fd >= 0);
	close(fd);
	struct rs_accuracy a;
	struct rs_error err = {0};
	write_file(path, "figure,rms,mean,n,rms_loo,mean_loo,n_loo,tables\n"
			 "thrust_at_full_throttle,0.2,0.1,199,0.21,0.12,199,15\n"
			 "power_at_thrust,0.08,-0.02,1300,0.09,-0.03,1301,15\n");
	assert_int_equal(accuracy_load(path, &a, &err), RS_OK);
	assert_true(a.known);
	/* the leave-one-out columns are the ones shown */
	assert_close(a.power_rms, 0.09, 0, 0);
	assert_close(a.power_mean, -0.03, 0, 0);
	assert_close(a.thrust_rms, 0.21, 0, 0);
	assert_int_equal(a.rows, 1301);
	assert_int_equal(a.tables, 15);
	assert_non_null(strstr(a.source, "1301 rows of 15"));
	write_file(path, "figure,rms,mean,n,rms_loo,mean_loo,n_loo,tables\npower_at_thrust,0.08,-0.02,1300,abc,-0.03,1301,15\n");
	assert_int_equal(accuracy_load(path, &a, &err), RS_EINVAL);
	assert_non_null(strstr(err.msg, ":2:"));
	assert_non_null(strstr(err.msg, "rms_loo"));
	write_file(path, "figure,rms,mean,n,rms_loo,mean_loo,n_loo,tables\npower_at_thrust,0.08,-0.02,1300,0.09,-0.03,1301,15\n");
	assert_int_equal(accuracy_load(path, &a, &err), RS_EINVAL);
	assert_non_null(strstr(err.msg, "thrust_at_full_throttle"));
	assert_false(a.known);
	unlink(path);
}

static void test_band_text(void **state)
{
	(void)state;
	char b[64];
	accuracy_band(-0.021, 0.05, b, sizeof b);
	assert_string_equal(b, "-2 % mean, 5 % RMS");
	accuracy_band(0.004, 0.113, b, sizeof b);
	assert_string_equal(b, "+0 % mean, 11 % RMS");
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_missing),
		cmocka_unit_test(test_good_and_bad),
		cmocka_unit_test(test_band_text),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
