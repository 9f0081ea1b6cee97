/* test_planet.c: atmospheres against the 1976 US standard atmosphere table and
 * the published Titan/Mars surface figures (sources in data/planets.csv). */
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "testutil.h"
#include "csvdb.h"
#include "planet.h"

static struct planet *pl;
static size_t npl;

static int setup(void **state)
{
	(void)state;
	struct rs_error err = {0};
	pl = planet_load(RS_TEST_DATA "/planets.csv", &npl, &err);
	if (!pl)
		fprintf(stderr, "%s\n", err.msg);
	return pl ? 0 : -1;
}

static int teardown(void **state)
{
	(void)state;
	free(pl);
	return 0;
}

static struct atmosphere atm(const char *id, double h, double dT)
{
	struct atmosphere a = {0};
	struct rs_error err = {0};
	const struct planet *p = planet_find(pl, npl, id);
	assert_non_null(p);
	assert_int_equal(planet_atmosphere(p, h, dT, &a, &err), RS_OK);
	return a;
}

/* U.S. Standard Atmosphere 1976, Table I (geometric altitude): rho, T, p. */
static void test_earth_table(void **state)
{
	(void)state;
	static const struct { double h, rho, T, p; } tab[] = {
		{0, 1.2250, 288.150, 101325},
		{1000, 1.1117, 281.651, 89876},
		{2000, 1.0066, 275.154, 79501},
		{3000, 0.90925, 268.659, 70121},
		{11000, 0.36480, 216.774, 22700},
		{20000, 0.088910, 216.650, 5529.3},
	};
	for (size_t i = 0; i < sizeof tab / sizeof tab[0]; i++) {
		struct atmosphere a = atm("earth", tab[i].h, 0);
		assert_close(a.rho_kg_per_m3, tab[i].rho, 1e-3, 0);
		assert_close(a.T_K, tab[i].T, 1e-4, 0);
		assert_close(a.p_Pa, tab[i].p, 1e-3, 0);
	}
	struct atmosphere a0 = atm("earth", 0, 0);
	assert_close(a0.mu_Pa_s, 1.7894e-5, 1e-3, 0);  /* 1976 table */
	assert_close(a0.a_mps, 340.29, 1e-4, 0);
	assert_close(a0.g_mps2, 9.80665, 1e-9, 0);
	struct atmosphere a1 = atm("earth", -1000, 0); /* 1976 table: 1.3470 */
	assert_close(a1.rho_kg_per_m3, 1.3470, 1e-3, 0);
}

/* ISA+dT: same pressure, density scaled by T_std / (T_std + dT). */
static void test_earth_dT(void **state)
{
	(void)state;
	struct atmosphere s = atm("earth", 1500, 0), h = atm("earth", 1500, 20);
	assert_close(h.p_Pa, s.p_Pa, 1e-12, 0);
	assert_close(h.T_K, s.T_K + 20, 1e-12, 0);
	assert_close(h.rho_kg_per_m3, s.rho_kg_per_m3 * s.T_K / h.T_K, 1e-12, 0);
	struct atmosphere up = atm("earth", 25000, 0); /* isothermal above 11 km */
	assert_close(up.T_K, 216.65, 1e-9, 0);
}

static void test_titan(void **state)
{
	(void)state;
	struct atmosphere a = atm("titan", 0, 0);
	assert_in_range((long)(a.rho_kg_per_m3 * 1000), 5100, 5450);
	assert_close(a.mu_Pa_s, 6.3e-6, 0.10, 0);
	assert_in_range((long)a.a_mps, 190, 205);
	assert_close(a.p_Pa, 146700, 1e-12, 0);
	assert_close(a.g_mps2, 1.352, 1e-12, 0);
	struct atmosphere b = atm("titan", 5000, 0); /* lapse about 1 K/km */
	assert_close(b.T_K, 93.65 - 5.0, 0.01, 0);
	assert_true(b.rho_kg_per_m3 < a.rho_kg_per_m3);
}

static void test_mars(void **state)
{
	(void)state;
	struct atmosphere a = atm("mars", 0, 0);
	assert_in_range((long)(a.rho_kg_per_m3 * 1e5), 1300, 2000);
	assert_close(a.mu_Pa_s, 1.1e-5, 0.10, 0);
	/* CO2 at 210 K: a = sqrt(1.29 R T / M) = 226 m/s */
	assert_close(a.a_mps, 226.0, 0.01, 0);
	/* NASA Glenn model scale height 1/0.00009 m = 11.1 km; ours from
	 * hydrostatics at 210 K is R T/(M g) = 10.7 km: the pressure ratio at
	 * 5 km agrees within 3 %. */
	struct atmosphere b = atm("mars", 5000, 0);
	assert_close(b.p_Pa / a.p_Pa, exp(-0.00009 * 5000), 0.03, 0);
}

static void test_range(void **state)
{
	(void)state;
	struct atmosphere a;
	struct rs_error err = {0};
	const struct planet *e = planet_find(pl, npl, "earth");
	assert_int_equal(planet_atmosphere(e, -1500, 0, &a, &err), RS_ERANGE);
	assert_int_equal(planet_atmosphere(e, 31000, 0, &a, &err), RS_ERANGE);
	assert_int_equal(planet_atmosphere(e, 0, -300, &a, &err), RS_ERANGE);
	assert_null(planet_find(pl, npl, "venus"));
}

static char tmpdir[64];

static const char *write_tmp(const char *name, const char *text)
{
	static char path[128];
	snprintf(path, sizeof path, "%s/%s", tmpdir, name);
	FILE *f = fopen(path, "w");
	assert_non_null(f);
	fputs(text, f);
	fclose(f);
	return path;
}

#define HDR "id,name,g_mps2,radius_m,p0_Pa,T0_K,molar_mass_kg_per_mol,gamma,lapse_K_per_m,layer_top_m,compressibility,mu_ref_Pa_s,mu_ref_T_K,sutherland_S_K,source\n"
#define ROW "earth,E,9.8,6356766,101325,288.15,0.029,1.4,0.0065,11000,1,1.7e-5,273,110,x\n"

static void test_bad_input(void **state)
{
	(void)state;
	static const struct { const char *text, *want; } cases[] = {
		{HDR ROW "mars,M,abc,3389500,610,210,0.044,1.29,0.001,7000,1,1.4e-5,273,222,x\n",
		 ":3: column 'g_mps2': expected a finite number"},
		{HDR ROW "mars,M,3.7,3389500,nan,210,0.044,1.29,0.001,7000,1,1.4e-5,273,222,x\n",
		 ":3:5: column 'p0_Pa'"},
		{HDR ROW "mars,M,3.7,3389500,610,-5,0.044,1.29,0.001,7000,1,1.4e-5,273,222,x\n",
		 ":3:6: column 'T0_K': expected a number in"},
		{HDR ROW ROW, ":3:1: column 'id': duplicate id \"earth\""},
		{"id,name,g_mps2\nearth,E,9.8\n", "missing required column"},
		{HDR "earth,\"E,9.8\n", "malformed CSV"},
	};
	for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
		struct rs_error err = {0};
		size_t n = 99;
		const char *path = write_tmp("planets.csv", cases[i].text);
		struct planet *p = planet_load(path, &n, &err);
		assert_null(p);
		if (!strstr(err.msg, cases[i].want))
			fail_msg("case %zu: message \"%s\" lacks \"%s\"", i, err.msg, cases[i].want);
	}
}

/* planet_parse on the shipped file's text loads what planet_load does. */
static void test_planet_parse_text(void **state)
{
	(void)state;
	struct rs_error err;
	size_t len = 0, n = 0, m = 0;
	char *text = rs_read_file("data/planets.csv", &len, &err);
	assert_non_null(text);
	struct planet *a = planet_load("data/planets.csv", &n, &err), *b = planet_parse("data/planets.csv", text, len, &m, &err);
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
	strcpy(tmpdir, "/tmp/rs_planet_XXXXXX");
	if (!mkdtemp(tmpdir))
		return 1;
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_planet_parse_text),
		cmocka_unit_test(test_earth_table),
		cmocka_unit_test(test_earth_dT),
		cmocka_unit_test(test_titan),
		cmocka_unit_test(test_mars),
		cmocka_unit_test(test_range),
		cmocka_unit_test(test_bad_input),
	};
	int rc = cmocka_run_group_tests(tests, setup, teardown);
	char path[128];
	snprintf(path, sizeof path, "%s/planets.csv", tmpdir);
	remove(path);
	rmdir(tmpdir);
	return rc;
}
