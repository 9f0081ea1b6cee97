/* test_airfoil.c: polar lookup, Re interpolation, extrapolation, Prandtl-Glauert. */
#include "testutil.h"

#include <stdlib.h>
#include <string.h>

#include "airfoil.h"
#include "csvdb.h"

#define AFDIR RS_TEST_DATA "/airfoils"
#define DEGR (3.14159265358979323846 / 180.0)

static struct airfoil *load(const char *id)
{
	struct rs_error err = {0};
	struct airfoil *af = airfoil_load(AFDIR, id, &err);
	if (!af)
		print_error("%s\n", err.msg);
	assert_non_null(af);
	return af;
}

/* Tabulated rows of naca4412 at Re 100000 are reproduced exactly (file values). */
static void test_tabulated_points(void **state)
{
	(void)state;
	struct airfoil *af = load("naca4412_ncrit6");
	struct rs_error err = {0};
	struct csvdb *t = csvdb_read(AFDIR "/naca4412_ncrit6/re_100000.csv", &err);
	assert_non_null(t);
	int ca = csvdb_col(t, "alpha_deg", true, &err), cl = csvdb_col(t, "cl", true, &err),
	    cd = csvdb_col(t, "cd", true, &err);
	for (size_t i = 0; i < csvdb_rows(t); i++) {
		double a, l, d;
		assert_int_equal(csvdb_double(t, i, ca, true, -90, 90, 0, &a, &err), RS_OK);
		assert_int_equal(csvdb_double(t, i, cl, true, -5, 5, 0, &l, &err), RS_OK);
		assert_int_equal(csvdb_double(t, i, cd, true, 0, 5, 0, &d, &err), RS_OK);
		struct airfoil_coeffs c;
		airfoil_eval(af, a * DEGR, 100000, 0, &c);
		assert_close(c.cl, l, 1e-12, 1e-12);
		assert_close(c.cd, d, 1e-12, 1e-12);
		assert_false(c.stalled);
	}
	csvdb_free(t);
	airfoil_free(af);
}

/* Between two files the coefficient lies between the two polars, at the
 * log-Re weight: Re = sqrt(60k * 80k) is the midpoint. */
static void test_re_interpolation(void **state)
{
	(void)state;
	struct airfoil *af = load("naca4412_ncrit6");
	struct airfoil_coeffs a, b, m;
	double al = 4.0 * DEGR;
	airfoil_eval(af, al, 60000, 0, &a);
	airfoil_eval(af, al, 80000, 0, &b);
	airfoil_eval(af, al, sqrt(60000.0 * 80000.0), 0, &m);
	assert_close(m.cl, 0.5 * (a.cl + b.cl), 1e-9, 1e-12);
	assert_close(m.cd, 0.5 * (a.cd + b.cd), 1e-9, 1e-12);
	/* below the lowest and above the highest Re: clamped to the end polars */
	struct airfoil_coeffs lo, lo2, hi, hi2;
	airfoil_eval(af, al, 10000, 0, &lo);
	airfoil_eval(af, al, 30000, 0, &lo2);
	assert_close(lo.cl, lo2.cl, 1e-12, 1e-12);
	airfoil_eval(af, al, 5e6, 0, &hi);
	airfoil_eval(af, al, 500000, 0, &hi2);
	assert_close(hi.cd, hi2.cd, 1e-12, 1e-12);
	airfoil_free(af);
}

/* Continuity at the polar's edges, flat-plate behaviour at 90 deg, finite everywhere. */
static void test_extrapolation(void **state)
{
	(void)state;
	const char *ids[] = {"naca4412_ncrit6", "e63_ncrit6", "clark_y_ncrit7", "naca0012_ncrit6"};
	for (size_t k = 0; k < 4; k++) {
		struct airfoil *af = load(ids[k]);
		double res[] = {30000, 45000, 100000, 300000};
		for (size_t j = 0; j < 4; j++) {
			double lo, hi;
			airfoil_range(af, res[j], &lo, &hi);
			struct airfoil_coeffs in, out;
			airfoil_eval(af, hi, res[j], 0, &in);
			airfoil_eval(af, hi + 1e-7, res[j], 0, &out);
			assert_close(out.cl, in.cl, 0, 1e-4);
			assert_close(out.cd, in.cd, 0, 1e-4);
			airfoil_eval(af, lo, res[j], 0, &in);
			airfoil_eval(af, lo - 1e-7, res[j], 0, &out);
			assert_close(out.cl, in.cl, 0, 1e-4);
			assert_close(out.cd, in.cd, 0, 1e-4);
			struct airfoil_coeffs p90, m90;
			airfoil_eval(af, 90 * DEGR, res[j], 0, &p90);
			airfoil_eval(af, -90 * DEGR, res[j], 0, &m90);
			assert_true(p90.stalled);
			assert_close(p90.cd, 1.6, 0, 0.4);  /* flat plate: 1.2 - 2 */
			assert_close(p90.cl, 0.0, 0, 0.05);
			assert_close(m90.cd, 1.6, 0, 0.4);
			for (double a = -180; a <= 180; a += 2.5) {
				struct airfoil_coeffs c;
				airfoil_eval(af, a * DEGR, res[j], 0.3, &c);
				assert_true(isfinite(c.cl) && isfinite(c.cd) && c.cd > 0);
				assert_true(fabs(c.cl) < 2.5);
			}
		}
		airfoil_free(af);
	}
}

static void test_prandtl_glauert(void **state)
{
	(void)state;
	assert_close(airfoil_pg_factor(0), 1.0, 1e-15, 0);
	assert_close(airfoil_pg_factor(0.6), 1.25, 1e-12, 0);  /* 1/sqrt(1 - 0.36) */
	assert_close(airfoil_pg_factor(0.99), 1.0 / sqrt(1 - AIRFOIL_MACH_CAP * AIRFOIL_MACH_CAP),
		     1e-12, 0);
	struct airfoil *af = load("naca4412_ncrit6");
	struct airfoil_coeffs c0, c6;
	airfoil_eval(af, 3 * DEGR, 100000, 0, &c0);
	airfoil_eval(af, 3 * DEGR, 100000, 0.6, &c6);
	assert_close(c6.cl, 1.25 * c0.cl, 1e-12, 0);
	assert_close(c6.cd, c0.cd, 1e-12, 0);
	airfoil_free(af);
}

/* Viterna from the stall point: continuous at cl_max, tabulated below it,
 * alpha_clmax reported; the default keeps XFOIL's points up to the last. */
static void test_viterna_from_stall(void **state)
{
	(void)state;
	struct rs_error err = {0};
	struct airfoil_opts o;
	airfoil_opts_default(&o);
	assert_int_equal(o.viterna_start, AIRFOIL_VITERNA_LAST);
	o.viterna_start = AIRFOIL_VITERNA_STALL;
	struct airfoil *st = airfoil_load_opts(AFDIR, "naca4412_ncrit6", &o, &err);
	struct airfoil *last = load("naca4412_ncrit6");
	assert_non_null(st);
	struct airfoil_coeffs a, b;
	airfoil_eval(st, 5 * DEGR, 100000, 0, &a);
	airfoil_eval(last, 5 * DEGR, 100000, 0, &b);
	assert_true(a.cl == b.cl && a.cd == b.cd);       /* attached: identical */
	assert_true(a.alpha_clmax > 8 * DEGR && a.alpha_clmax < 15.5 * DEGR);
	double as = a.alpha_clmax;
	airfoil_eval(st, as - 1e-9, 100000, 0, &a);
	airfoil_eval(st, as + 1e-9, 100000, 0, &b);
	assert_true(fabs(a.cl - b.cl) < 1e-6 && fabs(a.cd - b.cd) < 1e-6);
	assert_false(a.stalled);
	assert_true(b.stalled);
	for (double d = -180; d <= 180; d += 0.5) {
		airfoil_eval(st, d * DEGR, 45000, 0.3, &a);
		assert_true(isfinite(a.cl) && isfinite(a.cd) && a.cd > 0);
	}
	airfoil_free(st);
	airfoil_free(last);
}

static void test_errors(void **state)
{
	(void)state;
	struct rs_error err = {0};
	assert_null(airfoil_load(AFDIR, "no_such_airfoil", &err));
	assert_int_equal(err.status, RS_ENOTFOUND);
	assert_non_null(strstr(err.msg, "no_such_airfoil"));
}

/* airfoil_parse_polar on a polar file's text gives that polar as airfoil_load
 * uses it: at its own Reynolds number the two agree exactly. */
static void test_parse_polar_text(void **state)
{
	(void)state;
	struct rs_error err;
	size_t len = 0;
	char *text = rs_read_file("data/airfoils/naca4412_ncrit6/re_100000.csv", &len, &err);
	assert_non_null(text);
	struct airfoil *one = airfoil_parse_polar("n", "re_100000.csv", text, len, 1e5, NULL, &err);
	struct airfoil *all = airfoil_load("data/airfoils", "naca4412_ncrit6", &err);
	assert_non_null(one);
	assert_non_null(all);
	for (int k = -30; k <= 30; k++) {
		struct airfoil_coeffs a, b;
		airfoil_eval(one, k * 0.1, 1e5, 0, &a);
		airfoil_eval(all, k * 0.1, 1e5, 0, &b);
		assert_close(a.cl, b.cl, 1e-12, 1e-12);
		assert_close(a.cd, b.cd, 1e-12, 1e-12);
	}
	airfoil_free(all);
	airfoil_free(one);
	/* the checks of a polar file: angles must increase */
	static const char bad[] = "alpha_deg,cl,cd\n1,0.1,0.01\n0,0,0.01\n";
	assert_null(airfoil_parse_polar("n", "bad.csv", bad, strlen(bad), 1e5, NULL, &err));
	assert_non_null(strstr(err.msg, "bad.csv:3"));
	free(text);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_parse_polar_text),
		cmocka_unit_test(test_tabulated_points),
		cmocka_unit_test(test_re_interpolation),
		cmocka_unit_test(test_extrapolation),
		cmocka_unit_test(test_prandtl_glauert),
		cmocka_unit_test(test_viterna_from_stall),
		cmocka_unit_test(test_errors),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
