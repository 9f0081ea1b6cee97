/* fit_prop_family.c: the planform families of generated propellers, fitted
 * and validated leave-one-out (`make fit-props`; doc/prop-model.md,
 * "Families for propellers known by D x P").
 *
 *  1. APC families (apce, apcsf, apcsp): the mean c/R and local pitch ratio of
 *     the UIUC-measured members (data/props/<family>_*_geom.csv), printed as
 *     the table of prop.c; then each member predicted from the mean of the
 *     others (leave one out) against its UIUC static CT and CP, next to the
 *     same member with its measured geometry.
 *  2. KDE carbon (kdecf): the chord scale and pitch scale over the APC Thin
 *     Electric planform, fitted (NLopt BOBYQA) on the KDE stand rows, the
 *     propeller alone at the measured rpm in the test atmosphere, least
 *     squares of the thrust and torque relative errors pooled; then each
 *     propeller (diameter x pitch x blades) left out, the constants refitted
 *     on the others and the left-out one predicted.
 *
 * Usage: fit_prop_family [DATA_DIR]   (default "data"; the tables at ..)
 */
#include <math.h>
#include <nlopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "csvdb.h"
#include "db.h"
#include "prop.h"
#include "stand.h"
#include "standprop.h"
#include "validate_prop.h"

#define MAX_MEMBERS 16

/* ---- APC families: planform means and leave-one-out -------------------- */

struct member {
	const struct prop *p;
	double c_R[PROP_FAMILY_NST], k_P[PROP_FAMILY_NST];
};

/* Read a measured geometry at the family stations (it must list them). */
static int read_member(const struct prop *p, struct member *m)
{
	struct rs_error err = {0};
	struct csvdb *t = csvdb_read(p->geometry, &err);
	if (!t) {
		fprintf(stderr, "fit_prop_family: %s\n", err.msg);
		return -1;
	}
	int cr = csvdb_col(t, "r_R", true, &err), cc = csvdb_col(t, "c_R", true, &err);
	int cb = csvdb_col(t, "beta_deg", true, &err);
	int ok = cr >= 0 && cc >= 0 && cb >= 0 && csvdb_rows(t) == PROP_FAMILY_NST;
	double R = 0.5 * p->diameter_m;
	for (size_t i = 0; ok && i < PROP_FAMILY_NST; i++) {
		double r, c, b;
		ok = !csvdb_double(t, i, cr, true, 0, 1, 0, &r, &err) &&
		     !csvdb_double(t, i, cc, true, 0, 2, 0, &c, &err) &&
		     !csvdb_double(t, i, cb, true, -30, 90, 0, &b, &err) &&
		     fabs(r - prop_family_r_R[i]) < 1e-9;
		m->c_R[i] = c;
		m->k_P[i] = 2.0 * M_PI * r * R * tan(b * M_PI / 180.0) / p->pitch_m;
	}
	csvdb_free(t);
	if (!ok)
		fprintf(stderr, "fit_prop_family: %s: not at the family stations\n", p->geometry);
	m->p = p;
	return ok ? 0 : -1;
}

/* The mean of members except `skip` (-1: none) into f. */
static void member_mean(const struct member *ms, int n, int skip, struct prop_family *f)
{
	int k = 0;
	memset(f->c_R, 0, sizeof f->c_R);
	memset(f->k_P, 0, sizeof f->k_P);
	for (int j = 0; j < n; j++) {
		if (j == skip)
			continue;
		for (int i = 0; i < PROP_FAMILY_NST; i++) {
			f->c_R[i] += ms[j].c_R[i];
			f->k_P[i] += ms[j].k_P[i];
		}
		k++;
	}
	for (int i = 0; i < PROP_FAMILY_NST; i++) {
		f->c_R[i] /= k;
		f->k_P[i] /= k;
	}
}

struct ctcp {
	size_t n;
	double ct2, cp2, ct1, cp1;         /* sums of e^2 and e */
};

/* Static CT, CP of p (with family f for its blade, or its measured geometry
 * when f is NULL) against <data>/validation/uiuc/<id>_static.csv. */
static int uiuc_static(const struct prop *p, const struct prop_family *f, const char *data_dir,
		       const char *afdir, struct ctcp *acc)
{
	char path[1200];
	struct rs_error err = {0};
	struct validate_prop_table tab;
	struct atmosphere atm;
	struct prop q = *p;
	struct prop_bemt_opts o;
	prop_bemt_opts_default(&o);
	if (f) {
		q.geometry[0] = '\0';
		o.family = f;
	}
	validate_prop_lab_atmosphere(&atm);
	snprintf(path, sizeof path, "%s/validation/uiuc/%s_static.csv", data_dir, p->id);
	if (validate_prop_table_read(path, false, &tab, &err)) {
		fprintf(stderr, "fit_prop_family: %s\n", err.msg);
		return -1;
	}
	struct prop_model *m = prop_model_create_opts(&q, "bemt", afdir, &o, &err);
	if (!m) {
		fprintf(stderr, "fit_prop_family: %s\n", err.msg);
		validate_prop_table_free(&tab);
		return -1;
	}
	memset(acc, 0, sizeof *acc);
	for (size_t i = 0; i < tab.n; i++) {
		struct prop_point pt;
		prop_eval(m, &atm, tab.rpm[i], 0.0, &pt);
		double ect = pt.ct / tab.ct[i] - 1.0, ecp = pt.cp / tab.cp[i] - 1.0;
		acc->n++;
		acc->ct2 += ect * ect;
		acc->cp2 += ecp * ecp;
		acc->ct1 += ect;
		acc->cp1 += ecp;
	}
	prop_model_free(m);
	validate_prop_table_free(&tab);
	return 0;
}

static void ctcp_add(struct ctcp *a, const struct ctcp *b)
{
	a->n += b->n;
	a->ct2 += b->ct2;
	a->cp2 += b->cp2;
	a->ct1 += b->ct1;
	a->cp1 += b->cp1;
}

static void ctcp_print(const char *label, const struct ctcp *a)
{
	double n = (double)(a->n ? a->n : 1);
	printf("  %-22s CT rms %5.1f %% mean %+5.1f %%   CP rms %5.1f %% mean %+5.1f %%  (%zu pts)\n",
	       label, 100 * sqrt(a->ct2 / n), 100 * a->ct1 / n, 100 * sqrt(a->cp2 / n),
	       100 * a->cp1 / n, a->n);
}

static void print_table(const char *name, const double *v)
{
	printf("  %s {", name);
	for (int i = 0; i < PROP_FAMILY_NST; i++)
		printf("%.4f%s", v[i], i + 1 < PROP_FAMILY_NST ? ", " : "}\n");
}

static int apc_family(const char *fam, const struct prop *props, size_t n, const char *data_dir,
		      const char *afdir)
{
	struct member ms[MAX_MEMBERS];
	int nm = 0;
	for (size_t i = 0; i < n && nm < MAX_MEMBERS; i++)
		if (strcmp(props[i].family, fam) == 0 && props[i].geometry[0]) {
			if (read_member(&props[i], &ms[nm]))
				return -1;
			nm++;
		}
	if (nm < 2) {
		fprintf(stderr, "fit_prop_family: family %s has %d measured members\n", fam, nm);
		return -1;
	}
	struct prop_family f = *prop_family_resolve(fam), fc;
	member_mean(ms, nm, -1, &f);
	printf("\nfamily %s: mean of %d UIUC members\n", fam, nm);
	print_table("c_R", f.c_R);
	print_table("k_P", f.k_P);
	/* how far the shipped table is from the mean (rounding) */
	const struct prop_family *ship = prop_family_find(fam);
	double dmax = 0;
	for (int i = 0; ship && i < PROP_FAMILY_NST; i++) {
		dmax = fmax(dmax, fabs(ship->c_R[i] - f.c_R[i]));
		dmax = fmax(dmax, fabs(ship->k_P[i] - f.k_P[i]));
	}
	printf("  shipped table differs from the mean by at most %.1e\n", dmax);
	struct ctcp geo = {0}, loo = {0}, in = {0}, cpitch = {0};
	printf("  %-18s %-28s %-28s %-28s\n", "member", "measured geometry CT/CP mean",
	       "LOO planform CT/CP mean", "LOO const. pitch CT/CP mean");
	for (int j = 0; j < nm; j++) {
		struct ctcp a, b, c, d;
		struct prop_family fl = f;
		member_mean(ms, nm, j, &fl);
		fc = fl;
		for (int i = 0; i < PROP_FAMILY_NST; i++)
			fc.k_P[i] = 1.0;
		if (uiuc_static(ms[j].p, NULL, data_dir, afdir, &a) ||
		    uiuc_static(ms[j].p, &fl, data_dir, afdir, &b) ||
		    uiuc_static(ms[j].p, &f, data_dir, afdir, &c) ||
		    uiuc_static(ms[j].p, &fc, data_dir, afdir, &d))
			return -1;
		double na = (double)a.n;
		printf("  %-18s %+6.1f %% %+6.1f %%            %+6.1f %% %+6.1f %%            %+6.1f %% %+6.1f %%\n",
		       ms[j].p->id, 100 * a.ct1 / na, 100 * a.cp1 / na, 100 * b.ct1 / na,
		       100 * b.cp1 / na, 100 * d.ct1 / na, 100 * d.cp1 / na);
		ctcp_add(&geo, &a);
		ctcp_add(&loo, &b);
		ctcp_add(&in, &c);
		ctcp_add(&cpitch, &d);
	}
	ctcp_print("measured geometry", &geo);
	ctcp_print("family mean (fitted)", &in);
	ctcp_print("leave-one-out", &loo);
	ctcp_print("LOO, constant pitch", &cpitch);
	return 0;
}

/* ---- kdecf: two constants on the stand rows ---------------------------- */

struct fit {
	const struct stand *stand;
	const struct planet *earth;
	const char *afdir;
	const struct prop *skip;           /* left out (NULL: none) */
	const struct prop *only;           /* evaluated alone (NULL: all) */
	int evals;
};

static int fit_filter(const struct prop *p, void *ctx)
{
	const struct fit *f = ctx;
	if (strcmp(p->family, STAND_PROP_FAMILY) != 0)
		return 0;
	if (f->only)
		return p == f->only;
	return p != f->skip;
}

/* The stand figures with chord scale x[0], pitch scale x[1]. */
static int stand_eval(struct fit *f, const double *x, struct standprop_summary *out)
{
	struct prop_family fam = *prop_family_find(STAND_PROP_FAMILY);
	struct prop_bemt_opts o;
	struct rs_error err = {0};
	fam.chord_scale = x[0];
	fam.pitch_scale = x[1];
	prop_bemt_opts_default(&o);
	o.family = &fam;
	if (standprop_validate(f->stand, f->earth, f->afdir, &o, fit_filter, f, out, &err)) {
		fprintf(stderr, "fit_prop_family: %s\n", err.msg);
		return -1;
	}
	return 0;
}

static double objective(unsigned n, const double *x, double *grad, void *data)
{
	(void)n;
	(void)grad;
	struct fit *f = data;
	struct standprop_summary s;
	f->evals++;
	if (stand_eval(f, x, &s))
		return HUGE_VAL;
	const struct standprop_stats *a = &s.all;
	double sse = (double)a->n_thrust * a->thrust_rms * a->thrust_rms +
		     (double)a->n_torque * a->torque_rms * a->torque_rms;
	double v = sse / (double)(a->n_thrust + a->n_torque);
	standprop_summary_free(&s);
	if (getenv("FIT_PROPS_TRACE"))
		fprintf(stderr, "  %.4f %.4f -> %.6g\n", x[0], x[1], v);
	return v;
}

/* The objective over the chord scale alone, the pitch scale held at 1. */
static double objective1(unsigned n, const double *x, double *grad, void *data)
{
	double xx[2] = {x[0], 1.0};
	(void)n;
	return objective(2, xx, grad, data);
}

/* Fit npar constants: 1 = chord scale (pitch as published), 2 = both. */
static int fit_constants(struct fit *f, int npar, double *x)
{
	nlopt_opt opt = nlopt_create(NLOPT_LN_BOBYQA, (unsigned)npar);
	double lb[2] = {0.5, 0.6}, ub[2] = {2.0, 1.6}, step[2] = {0.05, 0.05}, minf;
	int ok = opt != NULL;
	x[0] = 1.0;
	x[1] = 1.0;
	ok = ok && nlopt_set_min_objective(opt, npar == 1 ? objective1 : objective, f) >= 0;
	ok = ok && nlopt_set_lower_bounds(opt, lb) >= 0 && nlopt_set_upper_bounds(opt, ub) >= 0 &&
	     nlopt_set_initial_step(opt, step) >= 0 && nlopt_set_xtol_abs1(opt, 1e-4) >= 0 &&
	     nlopt_set_maxeval(opt, 200) >= 0;
	nlopt_result r = ok ? nlopt_optimize(opt, x, &minf) : NLOPT_FAILURE;
	nlopt_destroy(opt);
	if (r < 0) {
		fprintf(stderr, "fit_prop_family: NLopt BOBYQA failed (%d)\n", (int)r);
		return -1;
	}
	return 0;
}

struct pool {
	size_t nt, nq;
	double t1, t2, q1, q2;
};

static void pool_add(struct pool *p, const struct standprop_stats *s)
{
	p->nt += s->n_thrust;
	p->nq += s->n_torque;
	p->t1 += (double)s->n_thrust * s->thrust_mean;
	p->t2 += (double)s->n_thrust * s->thrust_rms * s->thrust_rms;
	p->q1 += (double)s->n_torque * s->torque_mean;
	p->q2 += (double)s->n_torque * s->torque_rms * s->torque_rms;
}

static void stats_line(const char *label, const struct standprop_stats *s)
{
	printf("  %-22s thrust rms %5.1f %% mean %+5.1f %% (%3zu)   torque rms %5.1f %% mean %+5.1f %% (%3zu)\n",
	       label, 100 * s->thrust_rms, 100 * s->thrust_mean, s->n_thrust,
	       100 * s->torque_rms, 100 * s->torque_mean, s->n_torque);
}

static void pool_line(const char *label, const struct pool *p)
{
	struct standprop_stats s = {
		.n_thrust = p->nt, .n_torque = p->nq,
		.thrust_rms = sqrt(p->t2 / (double)(p->nt ? p->nt : 1)),
		.thrust_mean = p->t1 / (double)(p->nt ? p->nt : 1),
		.torque_rms = sqrt(p->q2 / (double)(p->nq ? p->nq : 1)),
		.torque_mean = p->q1 / (double)(p->nq ? p->nq : 1)};
	stats_line(label, &s);
}

static int kdecf(const struct stand *stand, const struct planet *earth, const char *afdir,
		 int npar)
{
	struct fit f = {.stand = stand, .earth = earth, .afdir = afdir};
	struct standprop_summary s0, s1;
	double one[2] = {1.0, 1.0}, x[2];
	printf("\nfamily %s on the KDE stand rows (propeller alone, measured rpm, test atmosphere), "
	       "%s\n", STAND_PROP_FAMILY,
	       npar == 1 ? "chord scale fitted, pitch as published" : "chord and pitch scales fitted");
	if (stand_eval(&f, one, &s0))
		return -1;
	if (npar == 1) {
		struct prop_family lf;
		struct rs_error err = {0};
		if (standprop_family_fit(stand, earth, afdir, STAND_PROP_FAMILY, NULL, &lf, &f.evals,
					 &err)) {
			fprintf(stderr, "fit_prop_family: %s\n", err.msg);
			return -1;
		}
		x[0] = lf.chord_scale;
		x[1] = 1.0;
	} else if (fit_constants(&f, npar, x)) {
		return -1;
	}
	if (stand_eval(&f, x, &s1))
		return -1;
	printf("  fitted: chord_scale %.4f, pitch_scale %.4f (%d evaluations)\n", x[0], x[1],
	       f.evals);
	stats_line("APC E planform (1, 1)", &s0.all);
	stats_line("fitted", &s1.all);
	struct pool loo = {0};
	printf("  %-22s %-34s %-34s %s\n", "propeller", "APC E planform thrust/torque mean",
	       "fitted thrust rms/mean, torque", "leave-one-out constants, thrust rms/mean, torque");
	for (size_t k = 0; k < s1.nprops; k++) {
		const struct prop *p = s1.props[k].prop;
		struct fit fl = {.stand = stand, .earth = earth, .afdir = afdir, .skip = p};
		struct fit fo = {.stand = stand, .earth = earth, .afdir = afdir, .only = p};
		struct standprop_summary sl;
		double xl[2];
		if (npar == 1) { /* the library's fit, as the shipped constant */
			struct prop_family lf;
			struct rs_error err = {0};
			if (standprop_family_fit(stand, earth, afdir, STAND_PROP_FAMILY, p, &lf, NULL,
						 &err)) {
				fprintf(stderr, "fit_prop_family: %s\n", err.msg);
				return -1;
			}
			xl[0] = lf.chord_scale;
			xl[1] = 1.0;
			(void)fl;
		} else if (fit_constants(&fl, npar, xl)) {
			return -1;
		}
		if (stand_eval(&fo, xl, &sl))
			return -1;
		const struct standprop_stats *a = &s0.props[k].s, *b = &s1.props[k].s, *c = &sl.all;
		printf("  %-22s %+6.1f %% %+6.1f %%                  %5.1f %+6.1f, %5.1f %+6.1f %%       "
		       "%.3f %.3f: %5.1f %+6.1f, %5.1f %+6.1f %% (%zu/%zu rows)\n",
		       p->id, 100 * a->thrust_mean, 100 * a->torque_mean, 100 * b->thrust_rms,
		       100 * b->thrust_mean, 100 * b->torque_rms, 100 * b->torque_mean, xl[0], xl[1],
		       100 * c->thrust_rms, 100 * c->thrust_mean, 100 * c->torque_rms,
		       100 * c->torque_mean, c->n_thrust, c->n_torque);
		pool_add(&loo, c);
		standprop_summary_free(&sl);
		fflush(stdout);
	}
	pool_line("leave-one-out, pooled", &loo);
	standprop_summary_free(&s0);
	standprop_summary_free(&s1);
	return 0;
}

int main(int argc, char **argv)
{
	const char *data_dir = argc > 1 ? argv[1] : "data";
	struct rs_error err = {0};
	struct rs_db_paths paths = {.data_dir = data_dir};
	struct rs_db *db = rs_db_open(&paths, &err);
	struct stand *stand = NULL;
	int rc = 1;
	if (!db) {
		fprintf(stderr, "fit_prop_family: %s\n", err.msg);
		return 1;
	}
	size_t nprops, nmotors, nplanets;
	const struct prop *props = rs_db_props(db, &nprops);
	const struct motor *motors = rs_db_motors(db, &nmotors);
	const struct planet *planets = rs_db_planets(db, &nplanets);
	const struct planet *earth = planet_find(planets, nplanets, "earth");
	const char *afdir = rs_db_airfoil_dir(db);
	const char *only = getenv("FIT_PROPS_ONLY"); /* "apc" or "kdecf": one part */
	if (!earth) {
		fprintf(stderr, "fit_prop_family: no planet 'earth'\n");
		goto done;
	}
	if (!only || strcmp(only, "apc") == 0) {
		static const char *const fams[] = {"apce", "apcsf", "apcsp"};
		for (size_t i = 0; i < sizeof fams / sizeof fams[0]; i++)
			if (apc_family(fams[i], props, nprops, data_dir, afdir))
				goto done;
	}
	if (!only || strcmp(only, STAND_PROP_FAMILY) == 0) {
		if (!(stand = stand_load(data_dir, motors, nmotors, props, nprops, &err))) {
			fprintf(stderr, "fit_prop_family: %s\n", err.msg);
			goto done;
		}
		/* the shipped rule first (one constant), then two for comparison */
		if (kdecf(stand, earth, afdir, 1) || (!getenv("FIT_PROPS_FAST") && kdecf(stand, earth, afdir, 2)))
			goto done;
	}
	rc = 0;
done:
	stand_free(stand);
	rs_db_close(db);
	return rc;
}
