/* test_motor.c: the Kv-R-I0 motor model against analytic cases, and the
 * motors.csv loader (SI conversion, strict rejection of bad rows). */
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "testutil.h"
#include "csvdb.h"
#include "motor.h"

#define KV_SI(rpm_per_v) ((rpm_per_v) * 2.0 * M_PI / 60.0)

/* A 400 rpm/V, 80 mOhm, 0.5 A at 10 V motor (KDE4012XF-400 catalogue values). */
static struct motor test_motor(double exponent)
{
	struct motor m = {0};
	strcpy(m.id, "t");
	m.kv_rad_per_s_per_V = KV_SI(400);
	m.rm_ohm = 0.08;
	m.i0_a = 0.5;
	m.i0_voltage_v = 10;
	m.i0_exponent = exponent;
	m.max_current_a = 32;
	m.max_power_w = 945;
	return m;
}

static void test_stall(void **state)
{
	(void)state;
	struct motor m = test_motor(MOTOR_I0_EXPONENT);
	struct motor_op op;
	motor_at_speed(&m, 12.0, 0, 0, &op); /* stall: I = V / R */
	assert_close(op.current_a, 12.0 / 0.08, 1e-12, 0);
	motor_at_speed(&m, 12.0, 0.02, 0, &op); /* with a series resistance */
	assert_close(op.current_a, 12.0 / 0.10, 1e-12, 0);
	assert_close(op.volts, 12.0 - 120.0 * 0.02, 1e-12, 0);
	assert_close(op.efficiency, 0, 0, 0);
}

/* No load: omega = Kv (V - I0 R); at the I0 test voltage the speed rule gives
 * I0 exactly, so the closed form holds for any exponent. */
static void test_no_load(void **state)
{
	(void)state;
	static const double xs[] = {0, 0.5, 1};
	for (size_t i = 0; i < 3; i++) {
		struct motor m = test_motor(xs[i]);
		struct motor_op op;
		assert_int_equal(motor_from_torque(&m, 10.0, 0, &op), RS_OK);
		assert_close(op.omega_rad_per_s, KV_SI(400) * (10.0 - 0.5 * 0.08), 1e-10, 0);
		assert_close(op.current_a, 0.5, 1e-9, 0);
		assert_close(op.torque_Nm, 0, 0, 1e-12);
	}
	/* constant I0 at another voltage */
	struct motor m = test_motor(0);
	struct motor_op op;
	assert_int_equal(motor_from_torque(&m, 22.2, 0, &op), RS_OK);
	assert_close(op.omega_rad_per_s, KV_SI(400) * (22.2 - 0.5 * 0.08), 1e-12, 0);
	/* the speed rule: I0 grows as sqrt(omega) */
	struct motor h = test_motor(0.5);
	double w_ref = motor_i0_ref_omega(&h);
	assert_close(w_ref, KV_SI(400) * (10 - 0.04), 1e-12, 0);
	assert_close(motor_i0(&h, 4 * w_ref), 1.0, 1e-12, 0);
	/* unknown I0 voltage: the 10 V default */
	h.i0_voltage_v = NAN;
	assert_close(motor_i0_ref_omega(&h), w_ref, 1e-12, 0);
}

/* Q = (I - I0(omega)) / Kv: at fixed speed dQ/dI = 1/Kv exactly. */
static void test_torque_linear(void **state)
{
	(void)state;
	struct motor m = test_motor(MOTOR_I0_EXPONENT);
	struct motor_op a, b;
	double w = 600;
	motor_at_speed(&m, 16, 0, w, &a);
	motor_at_speed(&m, 20, 0, w, &b);
	assert_close((b.torque_Nm - a.torque_Nm) / (b.current_a - a.current_a),
		     1.0 / m.kv_rad_per_s_per_V, 1e-12, 0);
	assert_close(a.i0_a, b.i0_a, 1e-15, 0);
	assert_close(a.shaft_power_w, a.torque_Nm * w, 1e-12, 0);
	assert_close(a.electric_power_w, a.volts * a.current_a, 1e-12, 0);
}

/* motor_from_torque solves I0(omega) consistently; from_current agrees. */
static void test_from_torque(void **state)
{
	(void)state;
	struct motor m = test_motor(MOTOR_I0_EXPONENT);
	static const double qs[] = {0.01, 0.1, 0.3, 0.6};
	for (size_t i = 0; i < 4; i++) {
		struct motor_op op, back;
		assert_int_equal(motor_from_torque(&m, 22.2, qs[i], &op), RS_OK);
		double kv = m.kv_rad_per_s_per_V;
		assert_close(op.omega_rad_per_s, kv * (22.2 - op.current_a * m.rm_ohm), 1e-12, 0);
		assert_close(op.current_a, motor_i0(&m, op.omega_rad_per_s) + qs[i] * kv, 1e-10, 0);
		assert_close(op.torque_Nm, qs[i], 1e-9, 0);
		assert_int_equal(motor_from_current(&m, 22.2, op.current_a, &back), RS_OK);
		assert_close(back.omega_rad_per_s, op.omega_rad_per_s, 1e-12, 0);
		assert_close(back.torque_Nm, qs[i], 1e-9, 0);
	}
	struct motor_op op;
	/* more torque than stall: cannot turn */
	assert_int_equal(motor_from_torque(&m, 10, 10.0 / 0.08 / m.kv_rad_per_s_per_V * 1.01, &op),
			 RS_ERANGE);
	assert_int_equal(motor_from_current(&m, 10, 200, &op), RS_ERANGE);
}

/* With constant I0, eta(I) = (1 - I0/I)(1 - I R/V) peaks at I = sqrt(I0 V / R). */
static void test_efficiency_peak(void **state)
{
	(void)state;
	struct motor m = test_motor(0);
	const double v = 14.8;
	double lo = 1, hi = 100;
	const double g = (sqrt(5.0) - 1) / 2;
	struct motor_op a, b;
	for (int k = 0; k < 200; k++) { /* golden-section search for the maximum */
		double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
		motor_from_current(&m, v, x1, &a);
		motor_from_current(&m, v, x2, &b);
		if (a.efficiency > b.efficiency)
			hi = x2;
		else
			lo = x1;
	}
	double i_peak = sqrt(0.5 * v / 0.08);
	assert_close(0.5 * (lo + hi), i_peak, 1e-6, 0);
	motor_from_current(&m, v, i_peak, &a);
	assert_close(a.efficiency, (1 - 0.5 / i_peak) * (1 - i_peak * 0.08 / v), 1e-12, 0);
}

static void test_limits(void **state)
{
	(void)state;
	struct motor m = test_motor(MOTOR_I0_EXPONENT);
	struct motor_op op;
	motor_from_current(&m, 25, 10, &op);
	assert_int_equal(motor_over_limits(&m, &op), 0);
	motor_from_current(&m, 25, 40, &op);
	assert_int_equal(motor_over_limits(&m, &op), MOTOR_OVER_CURRENT | MOTOR_OVER_POWER);
	motor_from_current(&m, 40, 30, &op); /* 1200 W at 30 A */
	assert_int_equal(motor_over_limits(&m, &op), MOTOR_OVER_POWER);
	m.max_current_a = m.max_power_w = NAN;
	motor_from_current(&m, 40, 300, &op);
	assert_int_equal(motor_over_limits(&m, &op), 0);
}

static void test_load_catalogue(void **state)
{
	(void)state;
	struct rs_error err = {0};
	size_t n = 0;
	struct motor *m = motor_load("motors.csv", &n, &err);
	if (!m)
		fail_msg("%s", err.msg);
	assert_int_equal(n, 157);
	const struct motor *k = motor_find(m, n, "kde10218xf-105");
	assert_non_null(k);
	assert_close(k->kv_rad_per_s_per_V, 105 * 2 * M_PI / 60, 1e-12, 0);
	assert_close(k->rm_ohm, 0.023, 1e-12, 0);
	assert_close(k->i0_voltage_v, 10, 0, 0);
	assert_close(k->mass_kg, 1.075, 1e-12, 0);
	assert_close(k->prop_max_m, 30.5 * 0.0254, 1e-12, 0);
	assert_int_equal(k->cells_min, 6);
	assert_int_equal(k->cells_max, 14);
	assert_string_equal(k->test_table, "validation/kde/KDE_KDE10218XF-105.csv");
	assert_close(k->i0_exponent, MOTOR_I0_EXPONENT, 0, 0);
	const struct motor *c = motor_find(m, n, "kde1806xf-2350"); /* compiled: gaps */
	assert_non_null(c);
	assert_true(isnan(c->i0_voltage_v));
	assert_true(isnan(c->max_power_w));
	assert_int_equal(c->cells_min, 0);
	assert_null(motor_find(m, n, "no-such-motor"));
	size_t tables = 0;
	for (size_t i = 0; i < n; i++)
		tables += m[i].test_table[0] != 0;
	assert_int_equal(tables, 15);
	free(m);
}

static char tmpdir[64];

#define HDR "id,manufacturer,model,kv_rpm_per_v,rm_ohm,io_a,io_voltage_v,max_current_a,max_power_w,mass_g,cells_min,cells_max,prop_max_in,data_kind,test_table,source,notes\n"
#define ROW "a,M,A,400,0.08,0.5,10,32,945,145,4,8,18.5,maker_spec,,src,\n"

static void test_bad_input(void **state)
{
	(void)state;
	static const struct { const char *text, *want; } cases[] = {
		{HDR ROW "b,M,B,abc,0.08,0.5,10,32,945,145,4,8,18.5,x,,s,\n",
		 "motors.csv:3:4: column 'kv_rpm_per_v': expected a finite number, got \"abc\""},
		{HDR ROW "b,M,B,0,0.08,0.5,10,32,945,145,4,8,18.5,x,,s,\n",
		 ":3:4: column 'kv_rpm_per_v': expected a number in [1, 100000], got \"0\""},
		{HDR ROW "b,M,B,400,-0.1,0.5,10,32,945,145,4,8,18.5,x,,s,\n", ":3:5: column 'rm_ohm'"},
		{HDR ROW "b,M,B,400,0.08,nan,10,32,945,145,4,8,18.5,x,,s,\n", ":3:6: column 'io_a'"},
		{HDR ROW "b,M,B,400,0.08,0.5,10,32,inf,145,4,8,18.5,x,,s,\n", ":3:9: column 'max_power_w'"},
		{HDR ROW "b,M,B,400,0.08,0.5,10,32,945,,4,8,18.5,x,,s,\n",
		 ":3:10: column 'mass_g': a value is required"},
		{HDR ROW "b,M,B,400,0.08,0.5,10,32,945,145,4.5,8,18.5,x,,s,\n",
		 ":3:11: column 'cells_min': expected a whole number"},
		{HDR ROW "b,M,B,400,0.08,0.5,10,32,945,145,8,4,18.5,x,,s,\n",
		 ":3:11: column 'cells_min': 8 is greater than cells_max 4"},
		{HDR ROW ROW, ":3:1: column 'id': duplicate id \"a\" (first on line 2)"},
		{"id,kv_rpm_per_v,rm_ohm,io_a\na,400,0.08,0.5\n", "missing required column 'mass_g'"},
		{HDR ROW "\"b,M\n", "malformed CSV"},
	};
	char path[128];
	snprintf(path, sizeof path, "%s/motors.csv", tmpdir);
	for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
		FILE *f = fopen(path, "w");
		assert_non_null(f);
		fputs(cases[i].text, f);
		fclose(f);
		struct rs_error err = {0};
		size_t n = 99;
		struct motor *m = motor_load(path, &n, &err);
		assert_null(m);
		assert_int_equal(n, 0);
		if (!strstr(err.msg, cases[i].want))
			fail_msg("case %zu: message \"%s\" lacks \"%s\"", i, err.msg, cases[i].want);
	}
	remove(path);
}

/* motor_parse on the shipped file's text loads what motor_load does. */
static void test_motor_parse_text(void **state)
{
	(void)state;
	struct rs_error err;
	size_t len = 0, n = 0, m = 0;
	char *text = rs_read_file("motors.csv", &len, &err);
	assert_non_null(text);
	struct motor *a = motor_load("motors.csv", &n, &err), *b = motor_parse("motors.csv", text, len, &m, &err);
	assert_non_null(a);
	assert_non_null(b);
	assert_int_equal(n, m);
	assert_memory_equal(a, b, n * sizeof *a);
	free(a);
	free(b);
	free(text);
}

int main(void)
{
	strcpy(tmpdir, "/tmp/rs_motor_XXXXXX");
	if (!mkdtemp(tmpdir))
		return 1;
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_motor_parse_text),
		cmocka_unit_test(test_stall),          cmocka_unit_test(test_no_load),
		cmocka_unit_test(test_torque_linear),  cmocka_unit_test(test_from_torque),
		cmocka_unit_test(test_efficiency_peak), cmocka_unit_test(test_limits),
		cmocka_unit_test(test_load_catalogue), cmocka_unit_test(test_bad_input),
	};
	int rc = cmocka_run_group_tests(tests, NULL, NULL);
	rmdir(tmpdir);
	return rc;
}
