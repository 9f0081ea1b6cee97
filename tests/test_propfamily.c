/* test_propfamily.c: the planform families of generated propellers
 * (prop.h) and the propeller alone against the KDE stand rows (standprop.h).
 *
 * References: the UIUC blade geometries (data/props/<id>_geom.csv) for the APC
 * families, the KDE Direct stand tables (data/validation/kde) for the carbon
 * family, and CT/CP values of measured-geometry propellers computed by the
 * model before the families existed (commit 97497e7). */
#include "testutil.h"

#include <stdlib.h>
#include <string.h>

#include "csvdb.h"
#include "db.h"
#include "prop.h"
#include "stand.h"
#include "standprop.h"

#define AFDIR RS_TEST_DATA "/airfoils"
#define PI 3.14159265358979323846

static struct rs_db *db;

static int setup(void **state)
{
	(void)state;
	struct rs_error err = {0};
	struct rs_db_paths paths = {.data_dir = RS_TEST_DATA};
	if (!(db = rs_db_open(&paths, &err))) {
		print_error("%s\n", err.msg);
		return -1;
	}
	return 0;
}

static int teardown(void **state)
{
	(void)state;
	rs_db_close(db);
	return 0;
}

static void sea_level(struct atmosphere *a)
{
	a->T_K = 288.15;
	a->p_Pa = 101325;
	a->rho_kg_per_m3 = 1.225;
	a->mu_Pa_s = 1.789e-5;
	a->a_mps = 340.3;
	a->g_mps2 = 9.80665;
}

/* Mean c/R and local pitch ratio 2 pi r tan(beta) / P of a family's
 * measured members, straight from the geometry files. */
static int member_mean(const char *fam, double *c, double *k)
{
	size_t n;
	const struct prop *p = rs_db_props(db, &n);
	int m = 0;
	memset(c, 0, PROP_FAMILY_NST * sizeof *c);
	memset(k, 0, PROP_FAMILY_NST * sizeof *k);
	for (size_t i = 0; i < n; i++) {
		if (strcmp(p[i].family, fam) != 0 || !p[i].geometry[0])
			continue;
		struct rs_error err = {0};
		struct csvdb *t = csvdb_read(p[i].geometry, &err);
		assert_non_null(t);
		assert_int_equal(csvdb_rows(t), PROP_FAMILY_NST);
		for (size_t j = 0; j < PROP_FAMILY_NST; j++) {
			double r = atof(csvdb_str(t, j, 0)), cr = atof(csvdb_str(t, j, 1));
			double b = atof(csvdb_str(t, j, 2)) * PI / 180;
			assert_close(r, prop_family_r_R[j], 0, 1e-12);
			c[j] += cr;
			k[j] += 2 * PI * r * 0.5 * p[i].diameter_m * tan(b) / p[i].pitch_m;
		}
		csvdb_free(t);
		m++;
	}
	for (size_t j = 0; j < PROP_FAMILY_NST; j++) {
		c[j] /= m;
		k[j] /= m;
	}
	return m;
}

/* Each APC family's table is the mean of its UIUC members at the stations
 * (to the 4 decimals it is written with); apcmr and plasticmr are the APC
 * Thin Electric table (no measured member); kdecf is the APC E planform with
 * its fitted chord scale and the published pitch. */
static void test_apc_means(void **state)
{
	(void)state;
	static const struct {
		const char *fam;
		int members;
	} cases[] = {{"apce", 9}, {"apcsf", 6}, {"apcsp", 3}};
	double c[PROP_FAMILY_NST], k[PROP_FAMILY_NST];
	for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
		const struct prop_family *f = prop_family_find(cases[i].fam);
		assert_non_null(f);
		assert_int_equal(member_mean(cases[i].fam, c, k), cases[i].members);
		assert_close(f->chord_scale, 1.0, 0, 0);
		assert_close(f->pitch_scale, 1.0, 0, 0);
		for (size_t j = 0; j < PROP_FAMILY_NST; j++) {
			assert_close(f->c_R[j], c[j], 0, 5.01e-5);
			assert_close(f->k_P[j], k[j], 0, 5.01e-5);
		}
		/* and the generated blade at the stations is that table */
		double r[PROP_FAMILY_NST], gc[PROP_FAMILY_NST], gb[PROP_FAMILY_NST];
		prop_generate_geometry(cases[i].fam, 0.254, 0.127, 2, PROP_FAMILY_NST, r, gc, gb);
		for (size_t j = 0; j < PROP_FAMILY_NST; j++) {
			assert_close(r[j], prop_family_r_R[j], 0, 1e-12);
			assert_close(gc[j], c[j], 0, 5.01e-5);
			assert_close(2 * PI * r[j] * 0.127 * tan(gb[j]) / 0.127, k[j], 0, 5.01e-5);
		}
	}
	const struct prop_family *e = prop_family_find("apce");
	const char *mapped[] = {"apcmr", "plasticmr", "kdecf"};
	for (size_t i = 0; i < 3; i++) {
		const struct prop_family *f = prop_family_find(mapped[i]);
		assert_non_null(f);
		assert_string_equal(f->planform, "apce");
		assert_memory_equal(f->c_R, e->c_R, sizeof e->c_R);
		assert_memory_equal(f->k_P, e->k_P, sizeof e->k_P);
		assert_close(f->pitch_scale, 1.0, 0, 0);
	}
	assert_close(prop_family_find("kdecf")->chord_scale, 0.9308, 0, 0);
}

/* An unknown family gets PROP_FAMILY_DEFAULT (apce), blade for blade. */
static void test_unknown_family(void **state)
{
	(void)state;
	assert_null(prop_family_find("no-such-family"));
	assert_ptr_equal(prop_family_resolve("no-such-family"), prop_family_find(PROP_FAMILY_DEFAULT));
	assert_string_equal(PROP_FAMILY_DEFAULT, "apce");
	struct prop a = {.diameter_m = 0.3, .pitch_m = 0.12, .blades = 2};
	struct prop b = a;
	snprintf(a.id, sizeof a.id, "x");
	snprintf(a.family, sizeof a.family, "no-such-family");
	snprintf(b.id, sizeof b.id, "y");
	snprintf(b.family, sizeof b.family, "apce");
	struct rs_error err = {0};
	struct prop_model *ma = prop_model_create(&a, "bemt", AFDIR, &err);
	struct prop_model *mb = prop_model_create(&b, "bemt", AFDIR, &err);
	assert_non_null(ma);
	assert_non_null(mb);
	const double *ra, *ca, *ba, *rb, *cb, *bb;
	int na = prop_model_geometry(ma, &ra, &ca, &ba), nb = prop_model_geometry(mb, &rb, &cb, &bb);
	assert_int_equal(na, nb);
	assert_memory_equal(ca, cb, (size_t)na * sizeof *ca);
	assert_memory_equal(ba, bb, (size_t)na * sizeof *ba);
	struct atmosphere atm;
	struct prop_point pa, pb;
	sea_level(&atm);
	prop_eval(ma, &atm, 5000, 0, &pa);
	prop_eval(mb, &atm, 5000, 0, &pb);
	assert_close(pa.ct, pb.ct, 0, 0);
	prop_model_free(ma);
	prop_model_free(mb);
}

/* Measured-geometry propellers are untouched: CT and CP computed before the
 * families existed (commit 97497e7, this model and these polars), within
 * 1e-12. */
static void test_measured_unchanged(void **state)
{
	(void)state;
	static const struct {
		const char *id;
		double rpm, v, ct, cp;
	} pins[] = {
		{"apce_10x5", 5000, 0, 0.10201449540400914, 0.038868095240363124},
		{"apce_10x5", 6000, 5, 0.08625685533960277, 0.039733863159340549},
		{"apcsf_10x7", 5000, 0, 0.13410000765581018, 0.058875216960866582},
		{"da4022_9x6.75_3b", 5000, 0, 0.21856813212774759, 0.11802772933015312},
		{"gwsdd_10x6", 6000, 5, 0.089967320658156685, 0.041659818835092725},
	};
	struct atmosphere atm;
	sea_level(&atm);
	for (size_t i = 0; i < sizeof pins / sizeof pins[0]; i++) {
		struct rs_error err = {0};
		const struct prop *p = rs_db_prop(db, pins[i].id, &err);
		assert_non_null(p);
		struct prop_model *m = prop_model_create(p, "bemt", AFDIR, &err);
		assert_non_null(m);
		struct prop_point pt;
		assert_int_equal(prop_eval(m, &atm, pins[i].rpm, pins[i].v, &pt), RS_OK);
		assert_close(pt.ct, pins[i].ct, 1e-12, 0);
		assert_close(pt.cp, pins[i].cp, 1e-12, 0);
		prop_model_free(m);
	}
}

/* Every propeller of the KDE stand tables is in propellers.csv as kdecf
 * (family, diameter, pitch, blades), with an id of the documented form. */
static void test_stand_props_resolve(void **state)
{
	(void)state;
	struct rs_error err = {0};
	size_t np, nm, nr;
	const struct prop *props = rs_db_props(db, &np);
	const struct motor *motors = rs_db_motors(db, &nm);
	struct stand *s = stand_load(RS_TEST_DATA, motors, nm, props, np, &err);
	if (!s)
		print_error("%s\n", err.msg);
	assert_non_null(s);
	const struct stand_row *r = stand_rows(s, &nr);
	assert_true(nr > 1000);
	for (size_t i = 0; i < nr; i++) {
		if (!r[i].prop)
			print_error("line %ld: %.1fx%.1fx%d not in propellers.csv\n", r[i].line,
				    r[i].diameter_m / 0.0254, r[i].pitch_m / 0.0254, r[i].blades);
		assert_non_null(r[i].prop);
		assert_string_equal(r[i].prop->family, STAND_PROP_FAMILY);
		char id[64];
		snprintf(id, sizeof id, "kdecf_%gx%g%s", r[i].diameter_m / 0.0254,
			 r[i].pitch_m / 0.0254, r[i].blades == 3 ? "_3b" : "");
		assert_string_equal(r[i].prop->id, id);
		assert_int_equal(r[i].prop->blades, r[i].blades);
	}
	assert_non_null(rs_db_prop(db, "kdecf_15.5x5.3", &err));
	assert_non_null(rs_db_prop(db, "kdecf_15.5x5.3_3b", &err));
	stand_free(s);
}

static int only_kdecf(const struct prop *p, void *ctx)
{
	(void)ctx;
	return strcmp(p->family, STAND_PROP_FAMILY) == 0;
}

/* The carbon family against the stand rows, propeller alone at the measured
 * rpm (doc/prop-model.md). The targets (thrust RMS <= 6 %, |mean| <=
 * 2 %, torque RMS <= 8 %) are NOT met by any D x P rule: the same propeller
 * on different motors differs by 5.3 % RMS in thrust at the same rpm, and
 * the 12.5x4.3 blades give 25 % less CT than the 15.5x5.3 at the same P/D.
 * So this pins what the fitted rule reaches (thrust 11.2 % RMS, mean +2.0 %;
 * torque 9.8 %, mean -3.8 %; 1399 / 1146 rows), with a small margin, and the
 * improvement over the APC E planform (13.6 % / 10.1 %). */
static void test_stand_fit(void **state)
{
	(void)state;
	struct rs_error err = {0};
	size_t np, nm, npl;
	const struct prop *props = rs_db_props(db, &np);
	const struct motor *motors = rs_db_motors(db, &nm);
	const struct planet *planets = rs_db_planets(db, &npl);
	const struct planet *earth = planet_find(planets, npl, "earth");
	struct stand *s = stand_load(RS_TEST_DATA, motors, nm, props, np, &err);
	assert_non_null(s);
	struct standprop_summary sum, apce;
	assert_int_equal(standprop_validate(s, earth, AFDIR, NULL, only_kdecf, NULL, &sum, &err), RS_OK);
	assert_int_equal(sum.n_unmatched, 0);
	assert_int_equal(sum.nprops, 16);
	assert_int_equal(sum.all.n_thrust, 1399);
	assert_int_equal(sum.all.n_torque, 1146);
	print_message("kdecf stand: thrust rms %.2f %% mean %+.2f %%, torque rms %.2f %% mean %+.2f %%\n",
		      100 * sum.all.thrust_rms, 100 * sum.all.thrust_mean,
		      100 * sum.all.torque_rms, 100 * sum.all.torque_mean);
	assert_true(sum.all.thrust_rms <= 0.115);
	assert_true(fabs(sum.all.thrust_mean) <= 0.025);
	assert_true(sum.all.torque_rms <= 0.100);
	assert_true(fabs(sum.all.torque_mean) <= 0.045);
	/* the same rows with the APC Thin Electric planform (chord scale 1) */
	struct prop_family e = *prop_family_find("apce");
	struct prop_bemt_opts o;
	prop_bemt_opts_default(&o);
	o.family = &e;
	assert_int_equal(standprop_validate(s, earth, AFDIR, &o, only_kdecf, NULL, &apce, &err), RS_OK);
	assert_close(apce.all.thrust_rms, 0.136, 0, 0.002);
	assert_true(sum.all.thrust_rms < apce.all.thrust_rms - 0.02);
	/* pooled = per-propeller figures weighted by their rows */
	double t2 = 0;
	size_t nt = 0;
	for (size_t k = 0; k < sum.nprops; k++) {
		t2 += (double)sum.props[k].s.n_thrust * sum.props[k].s.thrust_rms * sum.props[k].s.thrust_rms;
		nt += sum.props[k].s.n_thrust;
	}
	assert_int_equal(nt, sum.all.n_thrust);
	assert_close(sqrt(t2 / (double)nt), sum.all.thrust_rms, 1e-12, 0);
	/* the shipped constant is the library's fit (4 decimals), and a
	 * leave-one-out refit stays close to it */
	struct prop_family fit;
	int evals = 0;
	assert_int_equal(standprop_family_fit(s, earth, AFDIR, STAND_PROP_FAMILY, NULL, &fit, &evals,
					      &err), RS_OK);
	assert_close(fit.chord_scale, prop_family_find(STAND_PROP_FAMILY)->chord_scale, 0, 1e-4);
	assert_true(evals > 2);
	const struct prop *p12 = rs_db_prop(db, "kdecf_12.5x4.3_3b", &err);
	assert_int_equal(standprop_family_loo(s, earth, AFDIR, p12, &fit, &err), RS_OK);
	assert_close(fit.chord_scale, 0.949, 0, 2e-3);
	assert_int_equal(standprop_family_loo(s, earth, AFDIR, rs_db_prop(db, "apce_10x5", &err), &fit,
					      &err), RS_ENOTFOUND);
	standprop_summary_free(&sum);
	standprop_summary_free(&apce);
	stand_free(s);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_apc_means),
		cmocka_unit_test(test_unknown_family),
		cmocka_unit_test(test_measured_unchanged),
		cmocka_unit_test(test_stand_props_resolve),
		cmocka_unit_test(test_stand_fit),
	};
	return cmocka_run_group_tests(tests, setup, teardown);
}
