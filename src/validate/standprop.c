/* standprop.c: the propeller model alone against the stand rows (standprop.h). */
#include "standprop.h"

#include <math.h>
#include <nlopt.h>
#include <stdlib.h>
#include <string.h>

#include "airfoil.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* Running sums of one figure. */
struct acc {
	size_t n;
	double s1, s2;                     /* sum of e and of e^2 */
};

static void acc_add(struct acc *a, double e)
{
	a->n++;
	a->s1 += e;
	a->s2 += e * e;
}

static void acc_stats(const struct acc *a, size_t *n, double *rms, double *mean)
{
	*n = a->n;
	*rms = a->n ? sqrt(a->s2 / (double)a->n) : 0.0;
	*mean = a->n ? a->s1 / (double)a->n : 0.0;
}

static void stats_of(const struct acc *a, struct standprop_stats *out)
{
	acc_stats(&a[0], &out->n_thrust, &out->thrust_rms, &out->thrust_mean);
	acc_stats(&a[1], &out->n_torque, &out->torque_rms, &out->torque_mean);
	acc_stats(&a[2], &out->n_power, &out->power_rms, &out->power_mean);
}

void standprop_summary_free(struct standprop_summary *s)
{
	if (!s)
		return;
	free(s->props);
	memset(s, 0, sizeof *s);
}

/* ---- one set of rows, prepared once ------------------------------------
 *
 * What does not change between passes over the same rows (a fit makes many):
 * the test atmospheres, the rows that take part and their propellers (in
 * first-seen order), and the sections, each loaded once and shared by the
 * models (prop_model_create_sections). A pass creates the models (the
 * blade geometry may change: a family being fitted) and evaluates the rows
 * in parallel into per-row slots. */
struct pass {
	const struct stand_row *rows;
	size_t nrows, n_unmatched;
	struct atmosphere *atm;            /* per table */
	size_t nact, *act, *aprop;         /* rows taking part, and their propeller index */
	size_t nprops;
	const struct prop **props;
	const struct airfoil **sec;        /* 2 per propeller: inner, outer (borrowed from af) */
	size_t naf;
	struct airfoil **af;               /* distinct sections, owned */
	struct prop_bemt_opts o;           /* the options the sections were loaded with */
	struct prop_model **models;        /* per propeller, during a pass */
	double *thrust, *torque, *power;   /* per active row: model thrust, torque at the
					    * measured rpm, power at the measured thrust */
	enum rs_status *st;                /* per active row */
	double *phi;                       /* PROP_MAX_ELEM per active row: the element inflow
					    * angles of the last warm pass (fit only; NULL) */
};

/* How a pass solves the elements: as prop_eval(); from the inflow angles
 * of the last warm pass, keeping them (a fit's finite differences) or
 * replacing them with this pass's (a fit's steps). */
enum pass_mode { PASS_COLD, PASS_WARM_KEEP, PASS_WARM_UPDATE };

static void pass_free(struct pass *ps)
{
	for (size_t k = 0; ps->models && k < ps->nprops; k++)
		prop_model_free(ps->models[k]);
	for (size_t i = 0; i < ps->naf; i++)
		airfoil_free(ps->af[i]);
	free(ps->atm);
	free(ps->act);
	free(ps->aprop);
	free(ps->props);
	free(ps->sec);
	free(ps->af);
	free(ps->models);
	free(ps->thrust);
	free(ps->torque);
	free(ps->power);
	free(ps->st);
	free(ps->phi);
	memset(ps, 0, sizeof *ps);
}

/* The section `id`, loaded once per pass set. */
static const struct airfoil *pass_section(struct pass *ps, const char *airfoil_dir,
					  const char *id, struct rs_error *err)
{
	for (size_t i = 0; i < ps->naf; i++)
		if (strcmp(airfoil_id(ps->af[i]), id) == 0)
			return ps->af[i];
	struct airfoil_opts ao = {.cd_max = ps->o.cd_max,
				  .low_re = (enum airfoil_low_re)ps->o.low_re,
				  .viterna_start = (enum airfoil_viterna_start)ps->o.viterna_start};
	struct airfoil *af = airfoil_load_opts(airfoil_dir, id, &ao, err);
	if (af)
		ps->af[ps->naf++] = af;
	return af;
}

static enum rs_status pass_init(struct pass *ps, const struct stand *s,
				const struct planet *earth, const char *airfoil_dir,
				const struct prop_bemt_opts *opts, standprop_filter *filter,
				void *ctx, struct rs_error *err)
{
	enum rs_status st = RS_OK;
	size_t ntables;
	const struct stand_table *tables = stand_tables(s, &ntables);
	memset(ps, 0, sizeof *ps);
	ps->rows = stand_rows(s, &ps->nrows);
	size_t n1 = ps->nrows ? ps->nrows : 1;
	if (opts)
		ps->o = *opts;
	else
		prop_bemt_opts_default(&ps->o);
	ps->atm = calloc(ntables ? ntables : 1, sizeof *ps->atm);
	ps->act = calloc(n1, sizeof *ps->act);
	ps->aprop = calloc(n1, sizeof *ps->aprop);
	ps->props = calloc(n1, sizeof *ps->props);
	ps->sec = calloc(2 * n1, sizeof *ps->sec);
	ps->af = calloc(2 * n1, sizeof *ps->af);
	ps->models = calloc(n1, sizeof *ps->models);
	ps->thrust = calloc(n1, sizeof *ps->thrust);
	ps->torque = calloc(n1, sizeof *ps->torque);
	ps->power = calloc(n1, sizeof *ps->power);
	ps->st = calloc(n1, sizeof *ps->st);
	if (!ps->atm || !ps->act || !ps->aprop || !ps->props || !ps->sec || !ps->af ||
	    !ps->models || !ps->thrust || !ps->torque || !ps->power || !ps->st) {
		st = rs_error_set(err, RS_ENOMEM, NULL, 0, 0, "out of memory");
		goto done;
	}
	for (size_t t = 0; t < ntables; t++)
		if ((st = stand_atmosphere(&tables[t], earth, &ps->atm[t], err)) != RS_OK)
			goto done;
	for (size_t i = 0; i < ps->nrows; i++) {
		const struct stand_row *r = &ps->rows[i];
		if (!r->prop) {
			ps->n_unmatched++;
			continue;
		}
		if (filter && !filter(r->prop, ctx))
			continue;
		size_t k = 0;
		while (k < ps->nprops && ps->props[k] != r->prop)
			k++;
		if (k == ps->nprops) {
			const char *ain, *aout;
			prop_section_ids(r->prop, &ps->o, &ain, &aout);
			ps->props[k] = r->prop;
			if (!(ps->sec[2 * k] = pass_section(ps, airfoil_dir, ain, err)) ||
			    !(ps->sec[2 * k + 1] = pass_section(ps, airfoil_dir, aout, err))) {
				st = err ? err->status : RS_EIO;
				goto done;
			}
			ps->nprops++;
		}
		ps->act[ps->nact] = i;
		ps->aprop[ps->nact++] = k;
	}
done:
	if (st != RS_OK)
		pass_free(ps);
	return st;
}

/* The rpm at which model m gives thrust T_N in atm, from rpm0 where it gives
 * T0_N: secant in (ln rpm, ln T) from the slope 2 of T ~ rpm^2, to 1e-10 in
 * thrust; the point there in *pt. */
static enum rs_status rpm_at_thrust(const struct prop_model *m, const struct atmosphere *atm,
				    double T_N, double rpm0, double T0_N, struct prop_point *pt)
{
	double x0 = log(rpm0), y0 = log(T0_N), lt = log(T_N), slope = 2.0;
	if (!(T0_N > 0))
		return RS_ESOLVE;
	for (int it = 0; it < 30; it++) {
		double x1 = x0 + (lt - y0) / slope;
		enum rs_status st = prop_eval(m, atm, exp(x1), 0.0, pt);
		if (st != RS_OK)
			return st;
		if (!(pt->thrust_N > 0))
			return RS_ESOLVE;
		double y1 = log(pt->thrust_N);
		if (fabs(y1 - lt) < 1e-10)
			return RS_OK;
		double s = (y1 - y0) / (x1 - x0);
		slope = (isfinite(s) && s > 0.5 && s < 8.0) ? s : 2.0; /* T rises with rpm */
		x0 = x1;
		y0 = y1;
	}
	return RS_ESOLVE;
}

/* One pass: the models of every propeller (opts: ps->o with family, if
 * set), then every row in parallel. power: also the power at thrust. */
static enum rs_status pass_run(struct pass *ps, const struct prop_family *family, bool power,
			       enum pass_mode mode, struct rs_error *err)
{
	struct prop_bemt_opts o = ps->o;
	if (family)
		o.family = family;
	for (size_t k = 0; k < ps->nprops; k++) {
		prop_model_free(ps->models[k]);
		ps->models[k] = prop_model_create_sections(ps->props[k], ps->sec[2 * k],
							   ps->sec[2 * k + 1], &o, err);
		if (!ps->models[k])
			return err ? err->status : RS_EINVAL;
	}
	long n = (long)ps->nact;
#pragma omp parallel for schedule(dynamic, 8)
	for (long j = 0; j < n; j++) {
		const struct stand_row *r = &ps->rows[ps->act[j]];
		const struct prop_model *m = ps->models[ps->aprop[j]];
		const struct atmosphere *atm = &ps->atm[r->table];
		struct prop_point pt, pq;
		double phi[PROP_MAX_ELEM];
		enum rs_status st;
		if (mode == PASS_COLD) {
			st = prop_eval(m, atm, r->rpm, 0.0, &pt);
		} else {
			double *ph = ps->phi + (size_t)j * PROP_MAX_ELEM;
			if (mode == PASS_WARM_KEEP)
				ph = memcpy(phi, ph, sizeof phi);
			st = prop_eval_warm(m, atm, r->rpm, 0.0, ph, &pt);
		}
		ps->thrust[j] = pt.thrust_N;
		ps->torque[j] = pt.torque_Nm;
		ps->power[j] = 0.0;
		if (st == RS_OK && power && r->thrust_N > 0 && r->torque_Nm >= STAND_TORQUE_MIN_NM) {
			st = rpm_at_thrust(m, atm, r->thrust_N, r->rpm, pt.thrust_N, &pq);
			ps->power[j] = pq.power_W;
		}
		ps->st[j] = st;
	}
	for (size_t j = 0; j < ps->nact; j++) /* the first failure, in row order */
		if (ps->st[j] != RS_OK) {
			const struct stand_row *r = &ps->rows[ps->act[j]];
			return rs_error_set(err, ps->st[j], NULL, 0, 0,
					    "prop %s: the model failed at %.0f rpm%s",
					    r->prop->id, r->rpm,
					    ps->st[j] == RS_ESOLVE ? " (no rpm gives the measured thrust)" : "");
		}
	return RS_OK;
}

/* The relative errors of active row j: thrust, torque, power at thrust
 * (*has_* false where the row has no such figure). */
static void pass_errors(const struct pass *ps, size_t j, bool power, double e[3], bool has[3])
{
	const struct stand_row *r = &ps->rows[ps->act[j]];
	has[0] = r->thrust_N > 0;
	has[1] = r->torque_Nm >= STAND_TORQUE_MIN_NM;
	has[2] = power && has[0] && has[1];
	e[0] = has[0] ? ps->thrust[j] / r->thrust_N - 1.0 : 0.0;
	e[1] = has[1] ? ps->torque[j] / r->torque_Nm - 1.0 : 0.0;
	e[2] = has[2] ? ps->power[j] / (r->torque_Nm * r->rpm * M_PI / 30.0) - 1.0 : 0.0;
}

/* The summary of the last pass: sums in row order. */
static enum rs_status pass_summary(const struct pass *ps, bool power,
				   struct standprop_summary *out, struct rs_error *err)
{
	struct acc all[3] = {{0}};
	struct acc *acc = calloc(3 * (ps->nprops ? ps->nprops : 1), sizeof *acc);
	memset(out, 0, sizeof *out);
	out->props = calloc(ps->nprops ? ps->nprops : 1, sizeof *out->props);
	if (!acc || !out->props) {
		free(acc);
		free(out->props);
		out->props = NULL;
		return rs_error_set(err, RS_ENOMEM, NULL, 0, 0, "out of memory");
	}
	out->n_rows = ps->nrows;
	out->n_unmatched = ps->n_unmatched;
	out->nprops = ps->nprops;
	for (size_t j = 0; j < ps->nact; j++) {
		double e[3];
		bool has[3];
		pass_errors(ps, j, power, e, has);
		for (int f = 0; f < 3; f++)
			if (has[f]) {
				acc_add(&acc[3 * ps->aprop[j] + (size_t)f], e[f]);
				acc_add(&all[f], e[f]);
			}
	}
	for (size_t k = 0; k < ps->nprops; k++) {
		out->props[k].prop = ps->props[k];
		stats_of(&acc[3 * k], &out->props[k].s);
	}
	stats_of(all, &out->all);
	free(acc);
	return RS_OK;
}

static enum rs_status validate(const struct stand *s, const struct planet *earth,
			       const char *airfoil_dir, const struct prop_bemt_opts *opts,
			       standprop_filter *filter, void *ctx, bool power,
			       struct standprop_summary *out, struct rs_error *err)
{
	struct pass ps;
	memset(out, 0, sizeof *out);
	enum rs_status st = pass_init(&ps, s, earth, airfoil_dir, opts, filter, ctx, err);
	if (st != RS_OK)
		return st;
	if ((st = pass_run(&ps, NULL, power, PASS_COLD, err)) == RS_OK)
		st = pass_summary(&ps, power, out, err);
	pass_free(&ps);
	return st;
}

enum rs_status standprop_validate(const struct stand *s, const struct planet *earth,
				  const char *airfoil_dir, const struct prop_bemt_opts *opts,
				  standprop_filter *filter, void *ctx,
				  struct standprop_summary *out, struct rs_error *err)
{
	return validate(s, earth, airfoil_dir, opts, filter, ctx, false, out, err);
}

enum rs_status standprop_validate_power(const struct stand *s, const struct planet *earth,
					const char *airfoil_dir,
					const struct prop_bemt_opts *opts,
					standprop_filter *filter, void *ctx,
					struct standprop_summary *out, struct rs_error *err)
{
	return validate(s, earth, airfoil_dir, opts, filter, ctx, true, out, err);
}

/* ---- the family fit -----------------------------------------------------
 *
 * Least squares of the row errors r_i (thrust and torque relative errors,
 * pooled) over x = (chord_scale, cd_scale), by Gauss-Newton on the row
 * residuals: the Jacobian by forward differences (two passes), the step
 * from the 2 x 2 normal equations, halved while the mean square does not
 * fall, clamped to the bounds. Why not BOBYQA, as before: this is a
 * least-squares problem in two constants whose residuals are nearly linear
 * in them, so three passes give the whole curvature J^T J, which a
 * derivative-free method has to sample (BOBYQA: 23-34 passes to a step of
 * 1e-6, 10 from near the answer to 1e-4; here 3-9). The answer agrees with
 * BOBYQA's to 1e-6 within 4e-6 in chord_scale and 3.3e-5 in cd_scale on the
 * full fit and the 16 leave-one-out fits (the forward-difference bias, about
 * FIT_FD_STEP / 6 in cd_scale). The start is the family's table record, so
 * the full fit starts at its answer and a leave-one-out refit near it; the
 * passes after the first solve each element from the inflow angles of an
 * earlier pass (prop_eval_warm: half the residual evaluations). */

#define FIT_CHORD_MIN 0.5
#define FIT_CHORD_MAX 2.0
#define FIT_CD_MIN 0.5
#define FIT_CD_MAX 4.0
#define FIT_FD_STEP 2e-4               /* forward-difference step in each constant: small
					* for the bias, large against the solver's 1e-8 rad */
#define FIT_XTOL 3e-5                  /* converged: the error left after the last step,
					* estimated below this in each constant */
#define FIT_MAX_PASSES 60

struct family_fit {
	struct pass ps;                    /* the family's rows, sections loaded once */
	struct prop_family fam;            /* chord_scale, cd_scale varied */
	const struct prop *skip;
	size_t m;                          /* residuals: thrust rows + torque rows */
	int evals;
	struct rs_error *err;
};

static int fit_rows(const struct prop *p, void *ctx)
{
	const struct family_fit *f = ctx;
	return p != f->skip && !p->geometry[0] && strcmp(p->family, f->fam.name) == 0;
}

/* The residuals at chord scale x[0], section drag scale x[1] into r
 * (row order: thrust then torque of each row that has it); *F their mean
 * square. */
static enum rs_status fit_residuals(struct family_fit *f, const double x[2],
				    enum pass_mode mode, double *r, double *F)
{
	f->evals++;
	f->fam.chord_scale = x[0];
	f->fam.cd_scale = x[1];
	enum rs_status st = pass_run(&f->ps, &f->fam, false, mode, f->err);
	if (st != RS_OK)
		return st;
	size_t m = 0;
	double sse = 0;
	for (size_t j = 0; j < f->ps.nact; j++) {
		double e[3];
		bool has[3];
		pass_errors(&f->ps, j, false, e, has);
		for (int k = 0; k < 2; k++)
			if (has[k]) {
				r[m++] = e[k];
				sse += e[k] * e[k];
			}
	}
	*F = sse / (double)m;
	return RS_OK;
}

static double clampd(double v, double lo, double hi)
{
	return v < lo ? lo : v > hi ? hi : v;
}

static enum rs_status fit_gauss_newton(struct family_fit *f, double x[2])
{
	const double lo[2] = {FIT_CHORD_MIN, FIT_CD_MIN}, hi[2] = {FIT_CHORD_MAX, FIT_CD_MAX};
	enum rs_status st = RS_OK;
	size_t m = f->m;
	double *r = malloc(m * sizeof *r), *rt = malloc(m * sizeof *rt);
	double *J = malloc(2 * m * sizeof *J); /* J[2 i + k] = d r_i / d x_k */
	double F, Ft;
	if (!r || !rt || !J) {
		st = rs_error_set(f->err, RS_ENOMEM, NULL, 0, 0, "out of memory");
		goto done;
	}
	for (int k = 0; k < 2; k++)
		x[k] = clampd(x[k], lo[k], hi[k]);
	if ((st = fit_residuals(f, x, PASS_WARM_UPDATE, r, &F)) != RS_OK)
		goto done;
	double dprev = HUGE_VAL;               /* the size of the last step taken */
	for (;;) {
		/* Jacobian by forward differences, stepping inwards at a bound */
		for (int k = 0; k < 2; k++) {
			double xh[2] = {x[0], x[1]};
			double h = x[k] + FIT_FD_STEP <= hi[k] ? FIT_FD_STEP : -FIT_FD_STEP;
			xh[k] += h;
			if ((st = fit_residuals(f, xh, PASS_WARM_KEEP, rt, &Ft)) != RS_OK)
				goto done;
			for (size_t i = 0; i < m; i++)
				J[2 * i + (size_t)k] = (rt[i] - r[i]) / h;
		}
		/* normal equations (J^T J) d = -J^T r */
		double a = 0, b = 0, c = 0, g0 = 0, g1 = 0;
		for (size_t i = 0; i < m; i++) {
			a += J[2 * i] * J[2 * i];
			b += J[2 * i] * J[2 * i + 1];
			c += J[2 * i + 1] * J[2 * i + 1];
			g0 += J[2 * i] * r[i];
			g1 += J[2 * i + 1] * r[i];
		}
		double det = a * c - b * b;
		if (!(det > 1e-12 * a * c)) {
			st = rs_error_set(f->err, RS_ESOLVE, NULL, 0, 0,
					  "family %s: the constants are not determined by the rows",
					  f->fam.name);
			goto done;
		}
		double d[2] = {-(c * g0 - b * g1) / det, -(a * g1 - b * g0) / det};
		for (int k = 0; k < 2; k++) /* within the bounds */
			d[k] = clampd(x[k] + d[k], lo[k], hi[k]) - x[k];
		/* Gauss-Newton on residuals that do not vanish converges linearly,
		 * the step shrinking by rho per iteration; the error left after
		 * taking step d is about rho |d| (rho from the last two steps,
		 * capped at 1/2). Converged: d itself, or rho |d|, below FIT_XTOL;
		 * that last step is taken without another pass. */
		double dn = fmax(fabs(d[0]), fabs(d[1]));
		double rho = isfinite(dprev) ? fmin(dn / dprev, 0.5) : 1.0; /* 1: no estimate yet */
		if (dn < FIT_XTOL || rho * dn < FIT_XTOL) {
			x[0] += d[0];
			x[1] += d[1];
			break;
		}
		/* take the step, halved while the mean square rises */
		for (;;) {
			double xt[2] = {x[0] + d[0], x[1] + d[1]};
			if ((st = fit_residuals(f, xt, PASS_WARM_UPDATE, rt, &Ft)) != RS_OK)
				goto done;
			if (Ft <= F || (fabs(d[0]) < FIT_XTOL && fabs(d[1]) < FIT_XTOL)) {
				x[0] = xt[0];
				x[1] = xt[1];
				F = Ft;
				double *tmp = r;
				r = rt;
				rt = tmp;
				dprev = fmax(fabs(d[0]), fabs(d[1]));
				break;
			}
			d[0] *= 0.5;
			d[1] *= 0.5;
		}
		if (f->evals > FIT_MAX_PASSES) {
			st = rs_error_set(f->err, RS_ESOLVE, NULL, 0, 0,
					  "family %s: Gauss-Newton did not converge in %d passes",
					  f->fam.name, FIT_MAX_PASSES);
			goto done;
		}
	}
done:
	free(r);
	free(rt);
	free(J);
	return st;
}

enum rs_status standprop_family_fit(const struct stand *s, const struct planet *earth,
				    const char *airfoil_dir, const char *family,
				    const struct prop *skip, struct prop_family *out, int *evals,
				    struct rs_error *err)
{
	const struct prop_family *base = prop_family_find(family);
	if (!base)
		return rs_error_set(err, RS_ENOTFOUND, NULL, 0, 0, "no propeller family '%s'",
				    family ? family : "(null)");
	struct family_fit f = {.fam = *base, .skip = skip, .err = err};
	enum rs_status st = pass_init(&f.ps, s, earth, airfoil_dir, NULL, fit_rows, &f, err);
	if (st != RS_OK)
		return st;
	f.ps.phi = calloc((f.ps.nact ? f.ps.nact : 1) * PROP_MAX_ELEM, sizeof *f.ps.phi);
	if (!f.ps.phi) {
		pass_free(&f.ps);
		return rs_error_set(err, RS_ENOMEM, NULL, 0, 0, "out of memory");
	}
	for (size_t j = 0; j < f.ps.nact; j++) {
		const struct stand_row *r = &f.ps.rows[f.ps.act[j]];
		f.m += (r->thrust_N > 0) + (r->torque_Nm >= STAND_TORQUE_MIN_NM);
	}
	double x[2] = {base->chord_scale, base->cd_scale}; /* the table's record */
	if (!f.m)
		st = rs_error_set(err, RS_ENOTFOUND, NULL, 0, 0,
				  "no stand rows of family '%s' to fit", family);
	else
		st = fit_gauss_newton(&f, x);
	pass_free(&f.ps);
	if (st != RS_OK)
		return st;
	*out = *base;
	out->chord_scale = x[0];
	out->cd_scale = x[1];
	if (evals)
		*evals = f.evals;
	return RS_OK;
}

enum rs_status standprop_family_loo(const struct stand *s, const struct planet *earth,
				    const char *airfoil_dir, const struct prop *p,
				    struct prop_family *out, struct rs_error *err)
{
	if (p->geometry[0] || strcmp(p->family, STAND_PROP_FAMILY) != 0)
		return RS_ENOTFOUND; /* nothing fitted: the model is the shipped one */
	return standprop_family_fit(s, earth, airfoil_dir, STAND_PROP_FAMILY, p, out, NULL, err);
}
