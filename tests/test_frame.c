/* test_frame.c: layouts, geometry, inertia build-up and effectiveness. */
#include <stdlib.h>
#include <string.h>

#include "frame.h"
#include "testutil.h"
#include "csvdb.h"

static struct frame_layout *L;
static size_t nl;

static int setup(void **state)
{
	(void)state;
	struct rs_error err;
	L = frame_load(RS_TEST_DATA "/frames.csv", &nl, &err);
	if (!L)
		fprintf(stderr, "%s\n", err.msg);
	return L ? 0 : -1;
}

static int teardown(void **state)
{
	(void)state;
	free(L);
	return 0;
}

/* Every layout of the issue is there, numbered counter-clockwise from the
 * first rotor at or after the nose, with the spin patterns named. */
static void test_layouts(void **state)
{
	(void)state;
	static const struct {
		const char *id;
		int n;
		const char *spins;
	} known[] = {{"quad-x", 4, "PNPN"}, {"quad-plus", 4, "PNPN"}, {"hex-x", 6, "PNPNPN"},
		     {"hex-plus", 6, "PNPNPN"}, {"hex-x-ppnnpn", 6, "PPNNPN"}, {"hex-plus-ppnnpn", 6, "PPNNPN"},
		     {"octo-x", 8, "PNPNPNPN"}, {"octo-plus", 8, "PNPNPNPN"}, {"octo-x-ppnnppnn", 8, "PPNNPPNN"},
		     {"coax-x8", 8, "PNNPPNNP"}, {"y6", 6, "PNNPPN"}};
	for (size_t k = 0; k < sizeof known / sizeof *known; k++) {
		const struct frame_layout *l = frame_find(L, nl, known[k].id);
		assert_non_null(l);
		assert_int_equal(l->n, known[k].n);
		double prev = -1;
		for (int i = 0; i < l->n; i++) {
			assert_int_equal(l->r[i].spin, known[k].spins[i] == 'P' ? 1 : -1);
			double az = l->r[i].azimuth_rad;
			assert_true(az >= 0 && az < 2 * M_PI);
			assert_true(az >= prev - 1e-12); /* counter-clockwise (coaxial pairs share one) */
			prev = az;
			assert_close(l->r[i].axis[2], 1.0, 0, 1e-12);
		}
	}
	struct frame_layout h = *frame_find(L, nl, "hex-x");
	struct rs_error err;
	assert_int_equal(frame_set_spins(&h, "ppnnpn", &err), RS_OK);
	assert_int_equal(h.r[1].spin, 1);
	assert_int_equal(frame_set_spins(&h, "PPNX", &err), RS_EINVAL);
	assert_non_null(strstr(err.msg, "has 6 rotors"));
	assert_int_equal(frame_find(L, nl, "coax-x8")->n_arms, 4);
	assert_int_equal(frame_find(L, nl, "y6")->n_arms, 3);
}

/* Arm length: neighbouring discs clear each other by 10 % of D. */
static void test_arm_rule(void **state)
{
	(void)state;
	for (int n = 3; n <= 8; n++) {
		double D = 0.254, L0 = frame_arm_length(D, n);
		double gap = 2 * L0 * sin(M_PI / n) - D;
		assert_close(gap, FRAME_CLEARANCE_FRAC * D, 1e-12, 0);
	}
}

/* Point masses at the tips only: Izz = N m L^2, Ixx = Iyy = N m L^2 / 2 for
 * N >= 3 evenly spaced rotors, products of inertia zero (symmetry). */
static void test_inertia_known(void **state)
{
	(void)state;
	static const char *const ids[] = {"quad-x", "hex-plus", "octo-x"};
	for (int k = 0; k < 3; k++) {
		const struct frame_layout *l = frame_find(L, nl, ids[k]);
		struct frame_masses m = {0};
		m.motor_kg = 0.1;
		struct vehicle v;
		frame_vehicle(l, 0.3, 0.25, &m, NULL, &v);
		double N = l->n, I = N * 0.1 * 0.09;
		assert_close(v.mass_kg, N * 0.1, 1e-12, 0);
		assert_close(v.inertia_kg_m2[2][2], I, 1e-12, 0);
		assert_close(v.inertia_kg_m2[0][0], I / 2, 1e-12, 0);
		assert_close(v.inertia_kg_m2[1][1], I / 2, 1e-12, 0);
		assert_close(v.inertia_kg_m2[0][1], 0, 0, 1e-15);
		assert_close(v.inertia_kg_m2[0][2], 0, 0, 1e-15);
	}
}

/* The full build-up: mass adds up, the tensor is symmetric and physical
 * (positive, triangle inequalities), a CG offset moves the CG exactly. */
static void test_inertia_full(void **state)
{
	(void)state;
	const struct frame_layout *l = frame_find(L, nl, "hex-x");
	struct frame_masses m = {.frame_kg = 0.5, .motor_kg = 0.095, .prop_kg = 0.015, .esc_kg = 0.03,
				 .battery_kg = 0.72, .payload_kg = 1.0, .avionics_kg = 0.1, .wiring_kg = 0.08};
	struct vehicle v;
	double cg[2] = {0.02, -0.01};
	frame_vehicle(l, 0.3, 0.28, &m, cg, &v);
	assert_close(v.mass_kg, 0.5 + 6 * 0.14 + 0.72 + 1.0 + 0.18, 1e-12, 0);
	assert_close(v.cg_m[0], 0.02, 0, 1e-15);
	assert_close(v.cg_m[1], -0.01, 0, 1e-15);
	const double (*J)[3] = v.inertia_kg_m2;
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			assert_close(J[i][j], J[j][i], 0, 1e-15);
	assert_true(J[0][0] > 0 && J[1][1] > 0 && J[2][2] > 0);
	assert_true(J[0][0] + J[1][1] >= J[2][2] && J[1][1] + J[2][2] >= J[0][0] && J[0][0] + J[2][2] >= J[1][1]);
	/* rotor positions are relative to the CG */
	assert_close(v.pos_m[0][0], 0.3 * cos(M_PI / 6) - 0.02, 1e-12, 0);
}

/* Effectiveness: column (1, y, -x, -s k) for planar rotors (DESIGN.md 3). */
static void test_effectiveness(void **state)
{
	(void)state;
	const struct frame_layout *l = frame_find(L, nl, "quad-plus");
	struct frame_masses m = {0};
	m.motor_kg = 0.1;
	struct vehicle v;
	frame_vehicle(l, 0.25, 0.25, &m, NULL, &v);
	double k[4] = {0.02, 0.02, 0.02, 0.02}, B[16];
	frame_effectiveness4(&v, k, B);
	/* rotor 1 at the nose (x = 0.25), counter-clockwise: pitch down, yaw torque -k */
	assert_close(B[0], 1, 0, 1e-15);
	assert_close(B[1], 0, 0, 1e-15);
	assert_close(B[2], -0.25, 0, 1e-15);
	assert_close(B[3], -0.02, 0, 1e-15);
	/* rotor 2 at the left (y = 0.25), clockwise */
	assert_close(B[4 + 1], 0.25, 0, 1e-15);
	assert_close(B[4 + 2], 0, 0, 1e-15);
	assert_close(B[4 + 3], 0.02, 0, 1e-15);
}

/* frame_parse on the shipped file's text loads what frame_load does. */
static void test_frame_parse_text(void **state)
{
	(void)state;
	struct rs_error err;
	size_t len = 0, n = 0, m = 0;
	char *text = rs_read_file("data/frames.csv", &len, &err);
	assert_non_null(text);
	struct frame_layout *a = frame_load("data/frames.csv", &n, &err), *b = frame_parse("data/frames.csv", text, len, &m, &err);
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
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_frame_parse_text),
		cmocka_unit_test(test_layouts),     cmocka_unit_test(test_arm_rule),
		cmocka_unit_test(test_inertia_known), cmocka_unit_test(test_inertia_full),
		cmocka_unit_test(test_effectiveness),
	};
	return cmocka_run_group_tests(tests, setup, teardown);
}
