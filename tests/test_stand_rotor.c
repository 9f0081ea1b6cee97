/* test_stand_rotor.c: one drive on a test stand (the `rotor` command's
 * library calls): a KDE 2814XF-515 with the APC 11x5.5 on a 22.2 V DC
 * supply, sea-level standard air. Checked against references that do not
 * come from the solver: the energy balance of every operating point, and
 * the three ways of asking for a point (throttle, rpm, thrust) landing on
 * the same point. */
#include <string.h>

#include "esc.h"
#include "planet.h"
#include "prop.h"
#include "rotor.h"
#include "testdesign.h"

#define SUPPLY_V 22.2

static const double throttles[] = {0.3, 0.6, 0.9};

struct bench {
	struct rotor rot;
	struct prop_model *pm;
	struct atmosphere atm;
};

static void bench_open(struct bench *b)
{
	struct rs_error err;
	memset(b, 0, sizeof *b);
	b->rot.motor = rs_db_motor(db, "kde2814xf-515", &err);
	b->rot.prop = rs_db_prop(db, "apce_11x5.5", &err);
	const struct planet *earth = rs_db_planet(db, "earth", &err);
	assert_non_null(b->rot.motor);
	assert_non_null(b->rot.prop);
	assert_non_null(earth);
	assert_int_equal(planet_atmosphere(earth, 0, 0, &b->atm, &err), RS_OK);
	b->pm = prop_model_create(b->rot.prop, "bemt", rs_db_airfoil_dir(db), &err);
	assert_non_null(b->pm);
	b->rot.model = b->pm;
	/* the command's ESC: sized on the motor's rated current */
	esc_size(b->rot.motor->max_current_a, &b->rot.esc);
}

/* Power flows one way: supply >= motor input >= shaft, and the shaft power
 * is Q omega; the supply power is V times the supply current. */
static void check_energy(const struct rotor_op *op)
{
	assert_true(op->rpm > 0);
	assert_close(op->shaft_power_w, op->torque_Nm * op->omega_rad_per_s, 1e-9, 0);
	assert_close(op->omega_rad_per_s, op->rpm * 2 * M_PI / 60, 1e-12, 0);
	assert_close(op->bus_power_w, SUPPLY_V * op->bus_current_a, 1e-12, 0);
	assert_true(op->bus_power_w >= op->motor_input_w * (1 - 1e-12));
	assert_true(op->motor_input_w >= op->shaft_power_w * (1 - 1e-12));
	assert_true(op->shaft_power_w > 0);
}

static void test_energy_balance(void **state)
{
	(void)state;
	struct bench b;
	struct rs_error err;
	bench_open(&b);
	for (size_t i = 0; i < sizeof throttles / sizeof *throttles; i++) {
		struct rotor_op op, by_rpm, by_thrust;
		assert_int_equal(rotor_at_throttle(&b.rot, &b.atm, SUPPLY_V, throttles[i], 0, &op, &err), RS_OK);
		check_energy(&op);
		assert_int_equal(rotor_at_rpm(&b.rot, &b.atm, SUPPLY_V, op.rpm, 0, &by_rpm, &err), RS_OK);
		check_energy(&by_rpm);
		assert_int_equal(rotor_for_thrust(&b.rot, &b.atm, SUPPLY_V, op.thrust_N, 0, &by_thrust, &err), RS_OK);
		check_energy(&by_thrust);
	}
	prop_model_free(b.pm);
}

/* The inverse problems reproduce the forward one: the throttle that holds
 * the rpm (and gives the thrust) a throttle gives is that throttle. */
static void test_modes_agree(void **state)
{
	(void)state;
	struct bench b;
	struct rs_error err;
	bench_open(&b);
	for (size_t i = 0; i < sizeof throttles / sizeof *throttles; i++) {
		struct rotor_op op, by_rpm, by_thrust;
		assert_int_equal(rotor_at_throttle(&b.rot, &b.atm, SUPPLY_V, throttles[i], 0, &op, &err), RS_OK);
		assert_int_equal(rotor_at_rpm(&b.rot, &b.atm, SUPPLY_V, op.rpm, 0, &by_rpm, &err), RS_OK);
		assert_close(by_rpm.throttle, throttles[i], 0, 1e-6);
		assert_close(by_rpm.thrust_N, op.thrust_N, 1e-6, 0);
		assert_int_equal(rotor_for_thrust(&b.rot, &b.atm, SUPPLY_V, op.thrust_N, 0, &by_thrust, &err), RS_OK);
		assert_close(by_thrust.throttle, throttles[i], 0, 1e-6);
		assert_close(by_thrust.rpm, op.rpm, 1e-6, 0);
	}
	prop_model_free(b.pm);
}

/* Past full throttle: RS_ERANGE for an rpm or a thrust just beyond what
 * full throttle gives, a point just below it is reachable. */
static void test_beyond_full_throttle(void **state)
{
	(void)state;
	struct bench b;
	struct rs_error err;
	struct rotor_op full, op;
	bench_open(&b);
	assert_int_equal(rotor_at_throttle(&b.rot, &b.atm, SUPPLY_V, 1.0, 0, &full, &err), RS_OK);
	assert_int_equal(rotor_at_rpm(&b.rot, &b.atm, SUPPLY_V, 1.01 * full.rpm, 0, &op, &err), RS_ERANGE);
	assert_int_equal(rotor_for_thrust(&b.rot, &b.atm, SUPPLY_V, 1.01 * full.thrust_N, 0, &op, &err), RS_ERANGE);
	assert_int_equal(rotor_at_rpm(&b.rot, &b.atm, SUPPLY_V, 0.99 * full.rpm, 0, &op, &err), RS_OK);
	assert_true(op.throttle < 1.0);
	prop_model_free(b.pm);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_energy_balance),
		cmocka_unit_test(test_modes_agree),
		cmocka_unit_test(test_beyond_full_throttle),
	};
	return cmocka_run_group_tests(tests, setup, teardown);
}
