/* fit_prop_family.c: the planform families of generated propellers, fitted
 * and validated leave-one-out (`make fit-props`; doc/prop-model.md,
 * "Families for propellers known by D x P").
 *
 *  1. APC families (apce, apcsf, apcsp): the mean c/R and local pitch ratio of
 *     the UIUC-measured members (data/props/<family>_*_geom.csv), printed as
 *     the table of prop.c; then each member predicted from the mean of the
 *     others (leave one out) against its UIUC static CT and CP, next to the
 *     same member with its measured geometry.
 *  2. KDE carbon (kdecf): the chord scale and section drag scale over the
 *     APC Thin Electric planform, fitted by the library
 *     (standprop_family_fit) on the KDE stand rows, the propeller alone at
 *     the measured rpm in the test atmosphere, least squares of the thrust
 *     and torque relative errors pooled; then each propeller (diameter x
 *     pitch x blades) left out, the constants refitted on the others and the
 *     left-out one predicted; thrust, torque and the power at the measured
 *     thrust. Then, for comparison (not with FIT_PROPS_FAST), the chord
 *     alone and the chord with the pitch, by BOBYQA.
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

/* ---- kdecf: constants on the stand rows --------------------------------
 *
 * x = (chord scale, pitch scale, section drag scale). The shipped rule is
 * the library's fit of chord and drag (standprop_family_fit, Gauss-Newton);
 * for comparison the tool fits other subsets with NLopt BOBYQA: the chord
 * alone (the rule shipped before), chord and pitch, and chord and drag
 * again from (1, 1, 1) to a tight tolerance, as a check on the library. */

struct fit {
	const struct stand *stand;
	const struct planet *earth;
	const char *afdir;
	const struct prop *skip;           /* left out (NULL: none) */
	const struct prop *only;           /* evaluated alone (NULL: all) */
	int mask;                          /* which of x are fitted: 1 chord, 2 pitch, 4 cd */
	double x[3];                       /* the full constant vector */
	int evals;
};

#define FIT_CHORD 1
#define FIT_PITCH 2
#define FIT_CD 4

static int fit_filter(const struct prop *p, void *ctx)
{
	const struct fit *f = ctx;
	if (strcmp(p->family, STAND_PROP_FAMILY) != 0 || p->geometry[0])
		return 0;
	if (f->only)
		return p == f->only;
	return p != f->skip;
}

/* The stand figures (with power at thrust when `power`) at constants x. */
static int stand_eval(struct fit *f, const double *x, int power, struct standprop_summary *out)
{
	struct prop_family fam = *prop_family_find(STAND_PROP_FAMILY);
	struct prop_bemt_opts o;
	struct rs_error err = {0};
	fam.chord_scale = x[0];
	fam.pitch_scale = x[1];
	fam.cd_scale = x[2];
	prop_bemt_opts_default(&o);
	o.family = &fam;
	enum rs_status st = power
		? standprop_validate_power(f->stand, f->earth, f->afdir, &o, fit_filter, f, out, &err)
		: standprop_validate(f->stand, f->earth, f->afdir, &o, fit_filter, f, out, &err);
	if (st) {
		fprintf(stderr, "fit_prop_family: %s\n", err.msg);
		return -1;
	}
	return 0;
}

static double objective(unsigned n, const double *xa, double *grad, void *data)
{
	(void)grad;
	struct fit *f = data;
	struct standprop_summary s;
	double x[3] = {f->x[0], f->x[1], f->x[2]};
	for (int k = 0, j = 0; k < 3 && j < (int)n; k++)
		if (f->mask & (1 << k))
			x[k] = xa[j++];
	f->evals++;
	if (stand_eval(f, x, 0, &s))
		return HUGE_VAL;
	const struct standprop_stats *a = &s.all;
	double sse = (double)a->n_thrust * a->thrust_rms * a->thrust_rms +
		     (double)a->n_torque * a->torque_rms * a->torque_rms;
	double v = sse / (double)(a->n_thrust + a->n_torque);
	standprop_summary_free(&s);
	if (getenv("FIT_PROPS_TRACE"))
		fprintf(stderr, "  %.4f %.4f %.4f -> %.8g\n", x[0], x[1], x[2], v);
	return v;
}

/* BOBYQA on the constants of f->mask from 1; the result into x[3]. */
static int fit_bobyqa(struct fit *f, double xtol, double *x)
{
	static const double lb3[3] = {0.5, 0.6, 0.5}, ub3[3] = {2.0, 1.6, 4.0};
	static const double st3[3] = {0.05, 0.05, 0.1};
	double xa[3], lb[3], ub[3], step[3], minf;
	unsigned n = 0;
	f->x[0] = f->x[1] = f->x[2] = 1.0;
	for (int k = 0; k < 3; k++)
		if (f->mask & (1 << k)) {
			xa[n] = 1.0;
			lb[n] = lb3[k];
			ub[n] = ub3[k];
			step[n++] = st3[k];
		}
	nlopt_opt opt = nlopt_create(NLOPT_LN_BOBYQA, n);
	int ok = opt && nlopt_set_min_objective(opt, objective, f) >= 0 &&
		 nlopt_set_lower_bounds(opt, lb) >= 0 && nlopt_set_upper_bounds(opt, ub) >= 0 &&
		 nlopt_set_initial_step(opt, step) >= 0 && nlopt_set_xtol_abs1(opt, xtol) >= 0 &&
		 nlopt_set_maxeval(opt, 400) >= 0;
	nlopt_result r = ok ? nlopt_optimize(opt, xa, &minf) : NLOPT_FAILURE;
	nlopt_destroy(opt);
	if (r < 0) {
		fprintf(stderr, "fit_prop_family: NLopt BOBYQA failed (%d)\n", (int)r);
		return -1;
	}
	for (int k = 0, j = 0; k < 3; k++)
		x[k] = (f->mask & (1 << k)) ? xa[j++] : 1.0;
	return 0;
}

/* The constants of rule `mask` fitted without `skip` (NULL: on every row):
 * chord and drag by the library, the others by BOBYQA. */
static int fit_rule(const struct stand *stand, const struct planet *earth, const char *afdir,
		    int mask, const struct prop *skip, double *x, int *evals)
{
	if (mask == (FIT_CHORD | FIT_CD)) {
		struct prop_family lf;
		struct rs_error err = {0};
		if (standprop_family_fit(stand, earth, afdir, STAND_PROP_FAMILY, skip, &lf, evals,
					 &err)) {
			fprintf(stderr, "fit_prop_family: %s\n", err.msg);
			return -1;
		}
		x[0] = lf.chord_scale;
		x[1] = lf.pitch_scale;
		x[2] = lf.cd_scale;
		return 0;
	}
	struct fit f = {.stand = stand, .earth = earth, .afdir = afdir, .skip = skip, .mask = mask};
	int rc = fit_bobyqa(&f, 1e-4, x);
	if (evals)
		*evals = f.evals;
	return rc;
}

struct pool {
	size_t nt, nq, np;
	double t1, t2, q1, q2, p1, p2;
};

static void pool_add(struct pool *p, const struct standprop_stats *s)
{
	p->nt += s->n_thrust;
	p->nq += s->n_torque;
	p->np += s->n_power;
	p->t1 += (double)s->n_thrust * s->thrust_mean;
	p->t2 += (double)s->n_thrust * s->thrust_rms * s->thrust_rms;
	p->q1 += (double)s->n_torque * s->torque_mean;
	p->q2 += (double)s->n_torque * s->torque_rms * s->torque_rms;
	p->p1 += (double)s->n_power * s->power_mean;
	p->p2 += (double)s->n_power * s->power_rms * s->power_rms;
}

static void stats_line(const char *label, const struct standprop_stats *s)
{
	printf("  %-26s thrust %5.1f %+5.1f %% (%zu)  torque %5.1f %+5.1f %% (%zu)  "
	       "power at thrust %5.1f %+5.1f %% (%zu)\n",
	       label, 100 * s->thrust_rms, 100 * s->thrust_mean, s->n_thrust,
	       100 * s->torque_rms, 100 * s->torque_mean, s->n_torque, 100 * s->power_rms,
	       100 * s->power_mean, s->n_power);
}

static void pool_line(const char *label, const struct pool *p)
{
	double nt = (double)(p->nt ? p->nt : 1), nq = (double)(p->nq ? p->nq : 1);
	double np = (double)(p->np ? p->np : 1);
	struct standprop_stats s = {
		.n_thrust = p->nt, .n_torque = p->nq, .n_power = p->np,
		.thrust_rms = sqrt(p->t2 / nt), .thrust_mean = p->t1 / nt,
		.torque_rms = sqrt(p->q2 / nq), .torque_mean = p->q1 / nq,
		.power_rms = sqrt(p->p2 / np), .power_mean = p->p1 / np};
	stats_line(label, &s);
}

static const char *rule_name(int mask)
{
	switch (mask) {
	case FIT_CHORD: return "chord scale (pitch as published, cd x1)";
	case FIT_CHORD | FIT_PITCH: return "chord and pitch scales (cd x1)";
	default: return "chord and section drag scales (pitch as published; the library's fit)";
	}
}

/* One rule: fitted on every row, then each propeller left out. */
static int kdecf(const struct stand *stand, const struct planet *earth, const char *afdir,
		 int mask)
{
	struct fit f = {.stand = stand, .earth = earth, .afdir = afdir};
	struct standprop_summary s0, s1;
	double one[3] = {1.0, 1.0, 1.0}, x[3], lo[3] = {9, 9, 9}, hi[3] = {0, 0, 0};
	int evals = 0;
	printf("\nfamily %s on the KDE stand rows (propeller alone, measured rpm, test atmosphere): "
	       "%s\n", STAND_PROP_FAMILY, rule_name(mask));
	if (stand_eval(&f, one, 1, &s0) || fit_rule(stand, earth, afdir, mask, NULL, x, &evals) ||
	    stand_eval(&f, x, 1, &s1))
		return -1;
	printf("  fitted: chord_scale %.4f, pitch_scale %.4f, cd_scale %.4f (%d passes)\n", x[0],
	       x[1], x[2], evals);
	stats_line("APC E planform (1, 1, 1)", &s0.all);
	stats_line("fitted", &s1.all);
	struct pool loo = {0};
	printf("  %-20s %-9s %-36s %s\n", "propeller", "rows T/Q", "fitted thrust, torque, power (rms mean %)",
	       "leave-one-out: constants; thrust, torque, power (rms mean %)");
	for (size_t k = 0; k < s1.nprops; k++) {
		const struct prop *p = s1.props[k].prop;
		struct fit fo = {.stand = stand, .earth = earth, .afdir = afdir, .only = p};
		struct standprop_summary sl;
		double xl[3];
		if (fit_rule(stand, earth, afdir, mask, p, xl, NULL) || stand_eval(&fo, xl, 1, &sl))
			return -1;
		for (int j = 0; j < 3; j++) {
			lo[j] = fmin(lo[j], xl[j]);
			hi[j] = fmax(hi[j], xl[j]);
		}
		const struct standprop_stats *b = &s1.props[k].s, *c = &sl.all;
		printf("  %-20s %3zu/%-3zu  %4.1f %+5.1f, %4.1f %+5.1f, %4.1f %+5.1f    "
		       "%.3f %.3f %.3f; %4.1f %+5.1f, %4.1f %+5.1f, %4.1f %+5.1f\n",
		       p->id, b->n_thrust, b->n_torque, 100 * b->thrust_rms, 100 * b->thrust_mean,
		       100 * b->torque_rms, 100 * b->torque_mean, 100 * b->power_rms,
		       100 * b->power_mean, xl[0], xl[1], xl[2], 100 * c->thrust_rms,
		       100 * c->thrust_mean, 100 * c->torque_rms, 100 * c->torque_mean,
		       100 * c->power_rms, 100 * c->power_mean);
		pool_add(&loo, c);
		standprop_summary_free(&sl);
		fflush(stdout);
	}
	pool_line("leave-one-out, pooled", &loo);
	printf("  leave-one-out constants: chord %.4f-%.4f, pitch %.4f-%.4f, cd %.4f-%.4f\n", lo[0],
	       hi[0], lo[1], hi[1], lo[2], hi[2]);
	if (mask == (FIT_CHORD | FIT_CD)) { /* the library against BOBYQA to a tight tolerance */
		struct fit fb = {.stand = stand, .earth = earth, .afdir = afdir,
				 .mask = FIT_CHORD | FIT_CD};
		double xb[3];
		if (fit_bobyqa(&fb, 1e-6, xb))
			return -1;
		printf("  check: BOBYQA from (1, 1) to 1e-6: chord %.5f, cd %.5f (%d passes); "
		       "library - BOBYQA %+.1e, %+.1e\n", xb[0], xb[2], fb.evals, x[0] - xb[0],
		       x[2] - xb[2]);
	}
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
		/* the shipped rule first, then the others for comparison */
		if (kdecf(stand, earth, afdir, FIT_CHORD | FIT_CD) ||
		    (!getenv("FIT_PROPS_FAST") && (kdecf(stand, earth, afdir, FIT_CHORD) ||
						   kdecf(stand, earth, afdir, FIT_CHORD | FIT_PITCH))))
			goto done;
	}
	rc = 0;
done:
	stand_free(stand);
	rs_db_close(db);
	return rc;
}
