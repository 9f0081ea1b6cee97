/* test_esc.c: the average-model ESC and its sizing rules (esc.h). */
#include "testutil.h"
#include "esc.h"

static void test_equations(void **state)
{
	(void)state;
	/* the ideal bridge (no diode, no ripple loss): V_m = d V_bus - I R_esc; I_bus = d I */
	struct esc e = {.max_current_a = 30, .r_ohm = 0.004, .mass_kg = 0.03};
	assert_close(esc_motor_voltage(&e, 0.6, 25.2, 12), 0.6 * 25.2 - 12 * 0.004, 1e-15, 0);
	assert_close(esc_bus_current(&e, 0.6, 25.2, 12), 7.2, 1e-15, 0);
	double d = esc_throttle(&e, 25.2, 14.0, 12);
	assert_close(esc_motor_voltage(&e, d, 25.2, 12), 14.0, 1e-14, 0);
	/* power balance: bus power = motor power + I^2 R_esc */
	double vm = esc_motor_voltage(&e, d, 25.2, 12);
	assert_close(25.2 * esc_bus_current(&e, d, 25.2, 12), vm * 12 + 12 * 12 * 0.004, 1e-13, 0);
}

/* With the freewheel diodes and the ripple loss the power still balances:
 * bus power = motor power + I^2 R_esc + (1 - d) V_f I (the diodes conduct
 * in the off time) + G V^2 (d (1 - d))^2; at full throttle the diodes and
 * the ripple vanish; no current, no diode drop. */
static void test_losses(void **state)
{
	(void)state;
	struct esc e;
	esc_of_rating(30, &e);
	assert_close(e.diode_v, ESC_DIODE_V, 0, 0);
	assert_close(e.pwm_g_s, ESC_PWM_G_S, 0, 0);
	assert_close(e.max_duty, ESC_MAX_DUTY, 0, 0);
	double V = 25.2, I = 12, vm = 14.0;
	double t = esc_throttle(&e, V, vm, I), d = esc_duty(&e, t);
	assert_close(d, ESC_MAX_DUTY * t, 1e-15, 0);
	assert_close(esc_motor_voltage(&e, t, V, I), vm, 1e-14, 0);
	double r = d * (1 - d);
	double loss = I * I * e.r_ohm + (1 - d) * e.diode_v * I + e.pwm_g_s * V * V * r * r;
	assert_close(V * esc_bus_current(&e, t, V, I), vm * I + loss, 1e-12, 0);
	assert_true(d > (vm + I * e.r_ohm) / V); /* the diode drop costs duty */
	/* full throttle is the maximum duty: the diodes conduct in its short off time */
	double dm = ESC_MAX_DUTY;
	assert_close(esc_motor_voltage(&e, 1.0, V, I), dm * (V + e.diode_v) - e.diode_v - I * e.r_ohm, 1e-14, 0);
	assert_close(esc_motor_voltage(&e, 0.5, V, 0), 0.5 * dm * V, 1e-15, 0);
	/* an ideal bridge (max_duty 0 means 1) reaches the bus */
	struct esc ideal = {.r_ohm = e.r_ohm};
	assert_close(esc_motor_voltage(&ideal, 1.0, V, I), V - I * e.r_ohm, 1e-14, 0);
	assert_close(esc_bus_current(&ideal, 1.0, V, I), I, 1e-15, 0);
}

static void test_size(void **state)
{
	(void)state;
	static const struct { double need, rating; } tab[] = {
		{0, 10},   {8, 10},   {8.4, 15}, {20, 25},  {25, 30},   {33, 40},
		{50, 60},  {60, 80},  {80, 100}, {100, 120}, {125, 150}, {166, 200},
		{167, 250}, {400, 500},
	};
	for (size_t i = 0; i < sizeof tab / sizeof tab[0]; i++) {
		struct esc e;
		esc_size(tab[i].need, &e);
		assert_close(e.max_current_a, tab[i].rating, 0, 0);
		assert_true(e.max_current_a >= ESC_MARGIN * tab[i].need);
		assert_close(e.r_ohm, ESC_DROP_AT_RATING_V / tab[i].rating, 1e-15, 0);
	}
	/* mass rule 0.79 g A^1.07; the unrounded fit (0.7886 g A^1.0665 over 72
	 * ESCs) gives 29.7 g at 30 A and 130.1 g at 120 A */
	struct esc e;
	esc_of_rating(30, &e);
	assert_close(e.mass_kg, 0.79e-3 * pow(30, 1.07), 1e-12, 0);
	assert_close(e.mass_kg, 0.0297, 0.03, 0);
	esc_of_rating(120, &e);
	assert_close(e.mass_kg, 0.1301, 0.03, 0);
	assert_close(e.r_ohm, 0.1 / 120, 1e-15, 0);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_equations),
		cmocka_unit_test(test_losses),
		cmocka_unit_test(test_size),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
