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
 * its fitted chord and section drag scales and the published pitch. Every
 * family but the fitted one has the clean polars (cd_scale 1). */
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
		assert_close(f->cd_scale, 1.0, 0, 0);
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
		assert_close(f->cd_scale, i < 2 ? 1.0 : 1.53591, 0, 0);
	}
	assert_close(prop_family_find("kdecf")->chord_scale, 0.89697, 0, 0);
}

/* cd_scale = 1 changes nothing: CT and CP of a generated 0.3 m x 0.12 m
 * two-blade propeller of every family, computed before cd_scale existed
 * (commit 87cda5e; kdecf with its chord scale of then, 0.9308), within
 * 1e-12. A measured blade ignores a family's cd_scale altogether; on a
 * generated one, more section drag costs power and a little thrust. */
static void test_cd_scale_one(void **state)
{
	(void)state;
	static const struct {
		const char *fam;
		double rpm, v, ct, cp;
	} pins[] = {
		{"apce", 5000, 0, 0.083913420207392175, 0.026909817718854662},
		{"apce", 6000, 8, 0.050549623321107857, 0.023402085718780462},
		{"apcsf", 5000, 0, 0.0992686813773066, 0.033494362551175882},
		{"apcsf", 6000, 8, 0.054883454049996401, 0.026639408236767158},
		{"apcsp", 5000, 0, 0.089787975740425643, 0.030257932487424276},
		{"apcsp", 6000, 8, 0.058922601138229419, 0.027755208665738312},
		{"apcmr", 5000, 0, 0.083913420207392175, 0.026909817718854662},
		{"apcmr", 6000, 8, 0.050549623321107857, 0.023402085718780462},
		{"plasticmr", 5000, 0, 0.083913420207392175, 0.026909817718854662},
		{"plasticmr", 6000, 8, 0.050549623321107857, 0.023402085718780462},
		{"kdecf", 5000, 0, 0.079250934566712172, 0.025065698400670335},
		{"kdecf", 6000, 8, 0.04774358661335458, 0.021981491382690569},
	};
	struct atmosphere atm;
	sea_level(&atm);
	for (size_t i = 0; i < sizeof pins / sizeof pins[0]; i++) {
		struct rs_error err = {0};
		struct prop p = {.diameter_m = 0.3, .pitch_m = 0.12, .blades = 2};
		snprintf(p.id, sizeof p.id, "x");
		snprintf(p.family, sizeof p.family, "%s", pins[i].fam);
		struct prop_family f = *prop_family_find(pins[i].fam);
		if (strcmp(pins[i].fam, "kdecf") == 0) { /* the record of commit 87cda5e */
			f.chord_scale = 0.9308;
			f.cd_scale = 1.0;
		}
		assert_close(f.cd_scale, 1.0, 0, 0);
		struct prop_bemt_opts o;
		prop_bemt_opts_default(&o);
		o.family = &f;
		struct prop_model *m = prop_model_create_opts(&p, "bemt", AFDIR, &o, &err);
		assert_non_null(m);
		struct prop_point pt;
		assert_int_equal(prop_eval(m, &atm, pins[i].rpm, pins[i].v, &pt), RS_OK);
		assert_close(pt.ct, pins[i].ct, 1e-12, 0);
		assert_close(pt.cp, pins[i].cp, 1e-12, 0);
		prop_model_free(m);
		if (strcmp(pins[i].fam, "kdecf") != 0 || pins[i].v > 0)
			continue;
		/* the same blade with 1.5 x the section drag */
		f.cd_scale = 1.5;
		m = prop_model_create_opts(&p, "bemt", AFDIR, &o, &err);
		assert_non_null(m);
		struct prop_point pd;
		prop_eval(m, &atm, pins[i].rpm, 0, &pd);
		print_message("kdecf x1.5 cd: CP %+.2f %%, CT %+.2f %%\n", 100 * (pd.cp / pt.cp - 1), 100 * (pd.ct / pt.ct - 1));
		/* profile power is some 15-25 % of a static rotor's (figure of
		 * merit 0.6-0.75): 1.5 x the drag adds 5-15 % of power; the
		 * drag's axial part costs a little thrust */
		assert_true(pd.cp > 1.05 * pt.cp && pd.cp < 1.15 * pt.cp);
		assert_true(pd.ct < pt.ct && pd.ct > 0.97 * pt.ct);
		prop_model_free(m);
	}
	/* a measured geometry with a family record of cd_scale 2: untouched
	 * (the pin of test_measured_unchanged) */
	struct rs_error err = {0};
	const struct prop *p = rs_db_prop(db, "apce_10x5", &err);
	assert_non_null(p);
	struct prop_family f2 = *prop_family_find("apce");
	f2.cd_scale = 2.0;
	struct prop_bemt_opts o;
	prop_bemt_opts_default(&o);
	o.family = &f2;
	struct prop_model *m = prop_model_create_opts(p, "bemt", AFDIR, &o, &err);
	assert_non_null(m);
	struct prop_point pt;
	prop_eval(m, &atm, 5000, 0, &pt);
	assert_close(pt.ct, 0.10201449540400914, 1e-12, 0);
	assert_close(pt.cp, 0.038868095240363124, 1e-12, 0);
	prop_model_free(m);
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
 * So this pins what the fitted rule (chord 0.89697, section drag 1.53591)
 * reaches, to 0.1 point: thrust 10.8 % RMS, mean -1.0 %; torque 9.3 %, mean
 * -0.9 %; power at the measured thrust 9.2 %, mean +1.5 % (1399 / 1146 /
 * 1146 rows); and the APC E planform (chord and drag scale 1: thrust 13.6 %,
 * power at thrust -5.8 %) and the chord-only rule of commit 87cda5e (chord
 * 0.9308: power at thrust -5.6 %) it improves on. */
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
	struct standprop_summary sum, pw, apce, chord;
	assert_int_equal(standprop_validate(s, earth, AFDIR, NULL, only_kdecf, NULL, &sum, &err), RS_OK);
	assert_int_equal(sum.n_unmatched, 0);
	assert_int_equal(sum.nprops, 16);
	assert_int_equal(sum.all.n_thrust, 1399);
	assert_int_equal(sum.all.n_torque, 1146);
	assert_int_equal(sum.all.n_power, 0); /* not asked for */
	assert_int_equal(standprop_validate_power(s, earth, AFDIR, NULL, only_kdecf, NULL, &pw, &err),
			 RS_OK);
	print_message("kdecf stand: thrust rms %.2f %% mean %+.2f %%, torque rms %.2f %% mean %+.2f %%, "
		      "power at thrust rms %.2f %% mean %+.2f %%\n",
		      100 * pw.all.thrust_rms, 100 * pw.all.thrust_mean, 100 * pw.all.torque_rms,
		      100 * pw.all.torque_mean, 100 * pw.all.power_rms, 100 * pw.all.power_mean);
	assert_close(sum.all.thrust_rms, 0.108, 0, 1e-3);
	assert_close(sum.all.thrust_mean, -0.010, 0, 1e-3);
	assert_close(sum.all.torque_rms, 0.093, 0, 1e-3);
	assert_close(sum.all.torque_mean, -0.009, 0, 1e-3);
	/* the same rows and model: thrust and torque as without the power */
	assert_close(pw.all.thrust_rms, sum.all.thrust_rms, 0, 0);
	assert_close(pw.all.torque_mean, sum.all.torque_mean, 0, 0);
	assert_int_equal(pw.all.n_power, 1146);
	assert_close(pw.all.power_rms, 0.092, 0, 1e-3);
	assert_close(pw.all.power_mean, 0.015, 0, 1e-3);
	/* the same rows with the APC Thin Electric planform (both scales 1),
	 * and with the chord-only rule shipped before */
	struct prop_family e = *prop_family_find("apce");
	struct prop_bemt_opts o;
	prop_bemt_opts_default(&o);
	o.family = &e;
	assert_int_equal(standprop_validate_power(s, earth, AFDIR, &o, only_kdecf, NULL, &apce, &err),
			 RS_OK);
	assert_close(apce.all.thrust_rms, 0.136, 0, 1e-3);
	assert_close(apce.all.power_mean, -0.058, 0, 1e-3);
	e.chord_scale = 0.9308;
	assert_int_equal(standprop_validate_power(s, earth, AFDIR, &o, only_kdecf, NULL, &chord, &err),
			 RS_OK);
	assert_close(chord.all.torque_mean, -0.038, 0, 1e-3);
	assert_close(chord.all.power_mean, -0.056, 0, 1e-3);
	assert_true(fabs(pw.all.power_mean) < fabs(chord.all.power_mean) - 0.03);
	assert_true(pw.all.thrust_rms < chord.all.thrust_rms && pw.all.torque_rms < chord.all.torque_rms);
	/* pooled = per-propeller figures weighted by their rows */
	double t2 = 0, p1 = 0;
	size_t nt = 0, npw = 0;
	for (size_t k = 0; k < pw.nprops; k++) {
		t2 += (double)pw.props[k].s.n_thrust * pw.props[k].s.thrust_rms * pw.props[k].s.thrust_rms;
		nt += pw.props[k].s.n_thrust;
		p1 += (double)pw.props[k].s.n_power * pw.props[k].s.power_mean;
		npw += pw.props[k].s.n_power;
	}
	assert_int_equal(nt, pw.all.n_thrust);
	assert_int_equal(npw, pw.all.n_power);
	assert_close(sqrt(t2 / (double)nt), pw.all.thrust_rms, 1e-12, 0);
	assert_close(p1 / (double)npw, pw.all.power_mean, 1e-12, 1e-15);
	/* the shipped constants are the library's fit (within 1e-3; they are
	 * its answer to 4 decimals), in few passes over the rows (the cost of a
	 * fit: validate stand makes 16), and a leave-one-out refit stays close */
	struct prop_family fit;
	int evals = 0;
	const struct prop_family *ship = prop_family_find(STAND_PROP_FAMILY);
	assert_int_equal(standprop_family_fit(s, earth, AFDIR, STAND_PROP_FAMILY, NULL, &fit, &evals,
					      &err), RS_OK);
	print_message("kdecf fit: chord %.5f cd %.5f in %d passes\n", fit.chord_scale, fit.cd_scale,
		      evals);
	assert_close(fit.chord_scale, ship->chord_scale, 0, 1e-3);
	assert_close(fit.cd_scale, ship->cd_scale, 0, 1e-3);
	assert_close(fit.pitch_scale, 1.0, 0, 0);
	assert_true(evals >= 3 && evals <= 9);
	const struct prop *p12 = rs_db_prop(db, "kdecf_12.5x4.3_3b", &err);
	assert_int_equal(standprop_family_loo(s, earth, AFDIR, p12, &fit, &err), RS_OK);
	assert_close(fit.chord_scale, 0.9172, 0, 5e-4);
	assert_close(fit.cd_scale, 1.4846, 0, 1e-3);
	assert_int_equal(standprop_family_loo(s, earth, AFDIR, rs_db_prop(db, "apce_10x5", &err), &fit,
					      &err), RS_ENOTFOUND);
	standprop_summary_free(&sum);
	standprop_summary_free(&pw);
	standprop_summary_free(&apce);
	standprop_summary_free(&chord);
	stand_free(s);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_apc_means),
		cmocka_unit_test(test_unknown_family),
		cmocka_unit_test(test_measured_unchanged),
		cmocka_unit_test(test_cd_scale_one),
		cmocka_unit_test(test_stand_props_resolve),
		cmocka_unit_test(test_stand_fit),
	};
	return cmocka_run_group_tests(tests, setup, teardown);
}
