/* test_validate_motor.c: the motor + ESC model against the 15 KDE Direct test
 * tables (1,399 data rows), with bounds measured on this data and stated in
 * doc/components.md, so that a regression in the model or the loader fails. */
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "testutil.h"
#include "motor.h"
#include "validate_motor.h"

static struct motor *motors;
static size_t nmotors;

static int setup(void **state)
{
	(void)state;
	struct rs_error err = {0};
	motors = motor_load("motors.csv", &nmotors, &err);
	if (!motors)
		fprintf(stderr, "%s\n", err.msg);
	return motors ? 0 : -1;
}

static int teardown(void **state)
{
	(void)state;
	free(motors);
	return 0;
}

static void compute(const struct validate_motor_opts *o, struct validate_motor_summary *s)
{
	struct rs_error err = {0};
	if (validate_motor_compute(motors, nmotors, RS_TEST_DATA, o, s, &err) != RS_OK)
		fail_msg("%s", err.msg);
}

/* Measured with the default rules (the losses of drive.h): overall power RMS
 * 7.5 %, mean -1.1 %; per motor RMS 5.0-11.0 %, mean -9.2 to +5.9 % (the
 * catalogue Rm, I0 and Kv of single motors; doc/components.md); the worst
 * single row 47 % (a 25 % throttle row at a few 0.01 N m, where the
 * torque's resolution alone is 10-25 %). */
static void test_against_kde(void **state)
{
	(void)state;
	struct validate_motor_summary s;
	compute(NULL, &s);
	assert_int_equal(s.nmotors, 15);
	assert_int_equal(s.overall.n, 1399); /* every data row, P/I blocks included */
	assert_true(s.overall.power_rms < 0.080);
	assert_true(s.overall.current_rms < 0.080);
	assert_true(fabs(s.overall.power_mean) < 0.02);
	assert_true(s.overall.power_worst < 0.50);
	/* rpm at the measured power and torque: the same error seen from the other side */
	assert_true(s.overall.rpm_power_rms < 0.11);
	/* rpm at the bench ESC's command curve: unbiased, scattered (per-motor Kv) */
	assert_true(fabs(s.overall.rpm_throttle_mean) < 0.02);
	assert_true(s.overall.rpm_throttle_rms < 0.11);
	size_t rows = 0;
	for (size_t i = 0; i < s.nmotors; i++) {
		const struct validate_motor_stats *m = &s.motors[i].s;
		assert_true(m->n >= 35);
		assert_true(m->power_rms < 0.12);
		assert_true(fabs(m->power_mean) < 0.10);
		/* current and power agree because P/I is the supply voltage */
		assert_close(m->current_rms, m->power_rms, 0.05, 0.002);
		rows += m->n;
	}
	assert_int_equal(rows, s.overall.n);
	validate_motor_free(&s);
}

/* The I0 speed rule: sqrt(omega) (from the DriveCalc no-load points, not from
 * these tables) beats the constant I0 on the KDE data with the ideal model,
 * 17.7 % against 18.4 %; and the losses of drive.h are what brings the error
 * down, not the I0 rule. */
static void test_i0_rules(void **state)
{
	(void)state;
	struct validate_motor_opts o;
	struct validate_motor_summary a, b, c;
	validate_motor_ideal(&o);
	compute(&o, &a);
	o.i0_exponent = 0;
	compute(&o, &b);
	assert_true(a.overall.power_rms < b.overall.power_rms);
	assert_close(a.overall.power_rms, 0.177, 0.03, 0);
	assert_close(b.overall.power_rms, 0.184, 0.03, 0);
	validate_motor_defaults(&o);
	compute(&o, &c);
	assert_true(c.overall.power_rms < 0.5 * a.overall.power_rms);
	validate_motor_free(&a);
	validate_motor_free(&b);
	validate_motor_free(&c);
}

static void test_options(void **state)
{
	(void)state;
	struct validate_motor_opts o;
	struct validate_motor_summary s;
	validate_motor_defaults(&o);
	o.skip_pi_mismatch = true; /* 7 blocks of 7 rows */
	compute(&o, &s);
	assert_int_equal(s.overall.n, 1399 - 49);
	validate_motor_free(&s);
	validate_motor_defaults(&o);
	o.min_torque_Nm = 0.1; /* torque resolution better than 10 % */
	compute(&o, &s);
	assert_true(s.overall.n < 1399 && s.overall.n > 1200);
	assert_true(s.overall.power_worst < 0.50);
	validate_motor_free(&s);
}

/* An exact, hand-computed row: KDE4014XF-380, 25.1 V, 3760 rpm, 0.04 N m. */
static void test_one_row(void **state)
{
	(void)state;
	const struct motor *m = motor_find(motors, nmotors, "kde4014xf-380");
	assert_non_null(m);
	double kv = m->kv_rad_per_s_per_V, w = 3760 * 2 * M_PI / 60;
	double i = motor_i0(m, w) + 0.04 * kv;
	double r_esc = 0.1 / VALIDATE_MOTOR_ESC_RATING_A;
	double p = (w / kv + i * (m->rm_ohm + r_esc)) * i;
	/* By hand: Kv 39.794 rad/s/V, omega 393.75 rad/s, omega_ref 396.4 rad/s,
	 * I0 0.4983 A, I 2.090 A, V_m 10.053 V, P 21.01 W. Measured: 35 W. A
	 * torque of 0.045 N m would still print as 0.04 (resolution). */
	assert_close(p, 21.01, 1e-3, 0);
}

static void test_outputs(void **state)
{
	(void)state;
	struct rs_error err = {0};
	char *buf = NULL;
	size_t len = 0;
	FILE *f = open_memstream(&buf, &len);
	assert_non_null(f);
	assert_int_equal(validate_motor_run(motors, nmotors, RS_TEST_DATA, true, f, &err), RS_OK);
	fclose(f);
	cJSON *root = cJSON_Parse(buf);
	assert_non_null(root);
	cJSON *ov = cJSON_GetObjectItem(root, "overall");
	assert_non_null(ov);
	assert_close(cJSON_GetObjectItem(ov, "n")->valuedouble, 1399, 0, 0);
	assert_true(cJSON_GetObjectItem(ov, "power_rms")->valuedouble < 0.20);
	cJSON *arr = cJSON_GetObjectItem(root, "motors");
	assert_int_equal(cJSON_GetArraySize(arr), 15);
	assert_string_equal(cJSON_GetObjectItem(cJSON_GetArrayItem(arr, 0), "id")->valuestring,
			    "kde10218xf-105");
	assert_non_null(cJSON_GetObjectItem(root, "rules"));
	cJSON_Delete(root);
	free(buf);
	f = open_memstream(&buf, &len);
	assert_int_equal(validate_motor_run(motors, nmotors, RS_TEST_DATA, false, f, &err), RS_OK);
	fclose(f);
	assert_non_null(strstr(buf, "KDE8218XF-120"));
	assert_non_null(strstr(buf, "overall "));
	free(buf);
	/* a missing table is an error naming the file */
	assert_int_equal(validate_motor_run(motors, nmotors, "no-such-dir", false, stdout, &err),
			 RS_EIO);
	assert_non_null(strstr(err.msg, "no-such-dir/validation/kde/KDE_"));
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_against_kde), cmocka_unit_test(test_i0_rules),
		cmocka_unit_test(test_options),     cmocka_unit_test(test_one_row),
		cmocka_unit_test(test_outputs),
	};
	return cmocka_run_group_tests(tests, setup, teardown);
}
