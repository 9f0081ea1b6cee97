/* test_validate_stand.c: the whole drive against the KDE Direct test stands
 * (validate_stand.h): the tables and their test air against an independent
 * computation, the shipped drive constants against their refit, the shipped
 * accuracy band against what the program computes, the ideal limit against
 * validate motors, and bounds on the figures measured on this data (stated
 * in doc/components.md), so that a regression fails. */
#include <stdlib.h>
#include <string.h>

#include "testutil.h"
#include "csvdb.h"
#include "db.h"
#include "drive.h"
#include "stand.h"
#include "validate_motor.h"
#include "validate_stand.h"

static struct rs_db *db;
static struct vstand_summary sum;

static int setup(void **state)
{
	(void)state;
	struct rs_error err = {0};
	struct rs_db_paths p = {.data_dir = RS_TEST_DATA};
	if (!(db = rs_db_open(&p, &err)) || vstand_compute(db, &sum, &err) != RS_OK) {
		fprintf(stderr, "%s\n", err.msg);
		return -1;
	}
	return 0;
}

static int teardown(void **state)
{
	(void)state;
	vstand_free(&sum);
	rs_db_close(db);
	return 0;
}

static struct stand *load_stand(void)
{
	size_t nm, np;
	struct rs_error err = {0};
	const struct motor *m = rs_db_motors(db, &nm);
	const struct prop *p = rs_db_props(db, &np);
	struct stand *s = stand_load(rs_db_data_dir(db), m, nm, p, np, &err);
	if (!s)
		fail_msg("%s", err.msg);
	return s;
}

/* 15 tables, 1 399 rows with data, every propeller in the database; the
 * air of a 68 F, 3 500 ft test from the 1976 standard atmosphere's
 * pressure at that height, p = p0 (1 - L h / T0)^(g M / (R L)), and the
 * ideal gas at the stated temperature. */
static void test_tables(void **state)
{
	(void)state;
	struct stand *s = load_stand();
	size_t nt, nr, npl;
	const struct stand_table *t = stand_tables(s, &nt);
	const struct stand_row *r = stand_rows(s, &nr);
	assert_int_equal(nt, 15);
	assert_int_equal(nr, 1399);
	for (size_t i = 0; i < nr; i++) {
		assert_non_null(r[i].prop);
		assert_true(r[i].volts > 10 && r[i].throttle > 0 && r[i].throttle <= 1);
	}
	const struct planet *pl = rs_db_planets(db, &npl);
	const struct planet *earth = planet_find(pl, npl, "earth");
	struct atmosphere a;
	struct rs_error err = {0};
	assert_int_equal(stand_atmosphere(&t[0], earth, &a, &err), RS_OK);
	double h = 3500 * 0.3048, hg = 6356766.0 * h / (6356766.0 + h);
	double p = 101325 * pow(1 - 0.0065 * hg / 288.15, 9.80665 * 0.0289644 / (8.3144598 * 0.0065));
	double T = (68 - 32) * 5.0 / 9.0 + 273.15;
	assert_close(a.T_K, T, 1e-9, 0);
	assert_close(a.p_Pa, p, 2e-4, 0);
	assert_close(a.rho_kg_per_m3, p / (287.053 * T), 2e-4, 0);
	stand_free(s);
}

/* The shipped constants are the fit on the shipped tables (to the digits
 * they are given with), not numbers set by hand. */
static void test_constants_are_the_fit(void **state)
{
	(void)state;
	assert_close(sum.fitted.r_factor, MOTOR_R_FACTOR, 2e-3, 0);
	assert_close(sum.fitted.pwm_g_s, ESC_PWM_G_S, 2e-3, 0);
	assert_close(sum.fitted.duty0, VALIDATE_MOTOR_ESC_DUTY0, 0, 1e-3);
	assert_close(sum.fitted.max_duty, ESC_MAX_DUTY, 0, 1e-3);
	/* every leave-one-table-out refit stays near: the fit is not carried by one table */
	for (size_t i = 0; i < sum.ntables; i++) {
		assert_close(sum.tables[i].loo_drive.r_factor, sum.fitted.r_factor, 0.05, 0);
		assert_close(sum.tables[i].loo_drive.pwm_g_s, sum.fitted.pwm_g_s, 0.15, 0);
		assert_close(sum.tables[i].loo_drive.duty0, sum.fitted.duty0, 0, 0.02);
		assert_close(sum.tables[i].loo_drive.max_duty, sum.fitted.max_duty, 0, 0.02);
	}
}

/* data/validation/kde/accuracy.csv is what validate stand computes now. */
static void test_shipped_band(void **state)
{
	(void)state;
	const struct rs_accuracy *a = rs_db_accuracy(db);
	assert_true(a->known);
	assert_close(a->power_rms, sum.overall_loo.power_at_thrust.rms, 0, 6e-5);
	assert_close(a->power_mean, sum.overall_loo.power_at_thrust.mean, 0, 6e-5);
	assert_close(a->thrust_rms, sum.overall_loo.thrust_at_full_throttle.rms, 0, 6e-5);
	assert_close(a->thrust_mean, sum.overall_loo.thrust_at_full_throttle.mean, 0, 6e-5);
	assert_int_equal(a->rows, sum.overall_loo.power_at_thrust.n); /* n_loo */
	assert_int_equal(a->tables, sum.ntables);
	/* the file round-trips */
	char *buf = NULL;
	size_t len = 0;
	FILE *f = open_memstream(&buf, &len);
	struct rs_error err = {0};
	assert_int_equal(vstand_write_accuracy(&sum, f, &err), RS_OK);
	fclose(f);
	char path[512];
	snprintf(path, sizeof path, "%s/%s", RS_TEST_DATA, ACCURACY_FILE);
	size_t n = 0;
	char *shipped = rs_read_file(path, &n, &err);
	assert_non_null(shipped);
	assert_string_equal(buf, shipped);
	free(buf);
	free(shipped);
}

/* (d) with the ideal constants is `validate motors` of the ideal model: the
 * same rows and the same chain (17.7 % RMS, -15.5 % mean, as before the
 * losses were added). */
static void test_ideal_limit(void **state)
{
	(void)state;
	struct validate_motor_opts o;
	struct validate_motor_summary vm;
	struct rs_error err = {0};
	size_t nm;
	const struct motor *m = rs_db_motors(db, &nm);
	validate_motor_ideal(&o);
	assert_int_equal(validate_motor_compute(m, nm, RS_TEST_DATA, &o, &vm, &err), RS_OK);
	assert_close(vm.overall.power_rms, 0.177, 0, 0.001);
	assert_close(vm.overall.power_mean, -0.155, 0, 0.001);
	validate_motor_free(&vm);
	validate_motor_defaults(&o);
	assert_int_equal(validate_motor_compute(m, nm, RS_TEST_DATA, &o, &vm, &err), RS_OK);
	assert_close(vm.overall.current_rms, sum.overall.motor_current.rms, 0.02, 0);
	validate_motor_free(&vm);
}

/* Measured (doc/components.md, "The whole drive against the test stands").
 * Bounds a little above the figures: a regression fails. The leave-one-out
 * figures stay within 1.5 x the fitted ones. */
static void test_figures(void **state)
{
	(void)state;
	const struct vstand_figures *f = &sum.overall, *l = &sum.overall_loo;
	assert_int_equal(sum.rows, 1399);
	/* measured: (d) 7.4 % / -1.1 %; (b) 10.5 % / +0.9 %, rpm 5.1 %; (a) rpm 7.6 %,
	 * full-throttle thrust 16.6 % / +5.0 %; (c) thrust 10.8 %, torque 9.3 % */
	assert_true(f->motor_current.rms < 0.080);
	assert_true(fabs(f->motor_current.mean) < 0.02);
	assert_int_equal(f->power_at_thrust.n, 1399);
	assert_true(f->power_at_thrust.rms < 0.11);
	assert_true(fabs(f->power_at_thrust.mean) < 0.02);
	assert_true(f->rpm_at_thrust.rms < 0.06);
	assert_true(f->rpm_at_throttle.rms < 0.085);
	assert_true(f->thrust_at_full_throttle.rms < 0.18);
	assert_true(fabs(f->thrust_at_full_throttle.mean) < 0.07);
	assert_true(f->prop_thrust.rms < 0.115 && fabs(f->prop_thrust.mean) < 0.02);
	assert_true(f->prop_torque.rms < 0.10);
	const struct vstand_stat *pairs[][2] = {
		{&f->thrust_at_throttle, &l->thrust_at_throttle}, {&f->current_at_throttle, &l->current_at_throttle},
		{&f->power_at_thrust, &l->power_at_thrust},       {&f->prop_thrust, &l->prop_thrust},
		{&f->prop_torque, &l->prop_torque},               {&f->motor_current, &l->motor_current}};
	for (size_t i = 0; i < sizeof pairs / sizeof pairs[0]; i++) {
		assert_true(pairs[i][1]->rms <= 1.5 * pairs[i][0]->rms);
		assert_true(pairs[i][1]->n >= pairs[i][0]->n - 2);
	}
	assert_true(f->unreachable < 110); /* 94: rows beyond the model's full throttle */
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_tables),
		cmocka_unit_test(test_constants_are_the_fit),
		cmocka_unit_test(test_shipped_band),
		cmocka_unit_test(test_ideal_limit),
		cmocka_unit_test(test_figures),
	};
	return cmocka_run_group_tests(tests, setup, teardown);
}
