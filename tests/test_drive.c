/* test_drive.c: motor + ESC with their losses (drive.h): the ideal limit,
 * the inverse pair, the power balance and the analytic gradients. */
#include <string.h>

#include "testutil.h"
#include "drive.h"

#define KV_SI(rpm_per_v) ((rpm_per_v) * 2.0 * M_PI / 60.0)

/* KDE4012XF-400 catalogue values, with the shipped resistance factor. */
static struct motor test_motor(void)
{
	struct motor m = {0};
	strcpy(m.id, "t");
	m.kv_rad_per_s_per_V = KV_SI(400);
	m.rm_ohm = 0.08;
	m.r_factor = MOTOR_R_FACTOR;
	m.i0_a = 0.5;
	m.i0_voltage_v = 10;
	m.i0_exponent = MOTOR_I0_EXPONENT;
	return m;
}

/* With an ideal bridge and r_factor 1 it is the Kv model of motor.h. */
static void test_ideal_limit(void **state)
{
	(void)state;
	struct motor m = test_motor();
	m.r_factor = 1;
	struct esc e = {.r_ohm = 0.002};
	struct drive_op d;
	double w = 800, q = 0.3, V = 25;
	drive_at_torque(&m, &e, V, w, q, &d);
	struct motor_op mo;
	assert_int_equal(motor_from_torque(&m, d.motor_voltage_v, q, &mo), RS_OK);
	assert_close(mo.omega_rad_per_s, w, 1e-9, 0);
	assert_close(d.bus_power_w, (d.motor_voltage_v + d.current_a * e.r_ohm) * d.current_a, 1e-12, 0);
	assert_close(d.duty, (d.motor_voltage_v + d.current_a * e.r_ohm) / V, 1e-12, 0);
}

/* drive_current inverts drive_at_torque on the diode branch; the band where
 * neither path conducts gives 0; a back-EMF above d V returns current. */
static void test_inverse(void **state)
{
	(void)state;
	struct motor m = test_motor();
	struct esc e;
	esc_of_rating(40, &e);
	struct drive_op d;
	for (double q = 0.05; q < 1.0; q += 0.2) {
		drive_at_torque(&m, &e, 22.2, 700, q, &d);
		assert_close(drive_current(&m, &e, 22.2, d.throttle, 700), d.current_a, 1e-12, 0);
		assert_close(d.duty, ESC_MAX_DUTY * d.throttle, 1e-15, 0);
	}
	double emf = 700 / m.kv_rad_per_s_per_V, t = emf / 22.2 / ESC_MAX_DUTY; /* duty emf / V */
	assert_close(drive_current(&m, &e, 22.2, t, 700), 0, 0, 0);
	assert_true(drive_current(&m, &e, 22.2, 0.9 * t, 700) < 0);
	assert_close(drive_current(&m, &e, 22.2, 0.9 * t, 700),
		     (0.9 * ESC_MAX_DUTY * t * 22.2 - emf) / (motor_r_ohm(&m) + e.r_ohm), 1e-12, 0);
}

/* Supply power = shaft power + copper I^2 R + no-load loss I0 emf + ESC
 * conduction + diode (1 - d) V_f I + ripple G V^2 (d (1 - d))^2. */
static void test_power_balance(void **state)
{
	(void)state;
	struct motor m = test_motor();
	struct esc e;
	esc_of_rating(40, &e);
	double V = 22.2, w = 900, q = 0.4, kv = m.kv_rad_per_s_per_V;
	struct drive_op d;
	drive_at_torque(&m, &e, V, w, q, &d);
	double i = d.current_a, r = d.duty * (1 - d.duty);
	double losses = i * i * motor_r_ohm(&m) + motor_i0(&m, w) * w / kv + i * i * e.r_ohm +
			(1 - d.duty) * e.diode_v * i + e.pwm_g_s * V * V * r * r;
	assert_close(d.bus_power_w, q * w + losses, 1e-12, 0);
	assert_close(drive_power(&m, &e, V, w, q, NULL, NULL, NULL), d.bus_power_w, 1e-12, 0);
}

/* The gradients the trim uses, against central differences. */
static void test_gradients(void **state)
{
	(void)state;
	struct motor m = test_motor();
	struct esc e;
	esc_of_rating(40, &e);
	double V = 22.2;
	for (double w = 300; w < 1500; w += 400)
		for (double q = 0.1; q < 0.8; q += 0.3) {
			double dw, dq, hw = 1e-5 * w, hq = 1e-6;
			drive_power(&m, &e, V, w, q, &dw, &dq, NULL);
			double fw = (drive_power(&m, &e, V, w + hw, q, NULL, NULL, NULL) -
				     drive_power(&m, &e, V, w - hw, q, NULL, NULL, NULL)) / (2 * hw);
			double fq = (drive_power(&m, &e, V, w, q + hq, NULL, NULL, NULL) -
				     drive_power(&m, &e, V, w, q - hq, NULL, NULL, NULL)) / (2 * hq);
			assert_close(dw, fw, 1e-6, 1e-9);
			assert_close(dq, fq, 1e-6, 1e-9);
		}
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_ideal_limit),
		cmocka_unit_test(test_inverse),
		cmocka_unit_test(test_power_balance),
		cmocka_unit_test(test_gradients),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
