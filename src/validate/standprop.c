/* standprop.c: the propeller model alone against the stand rows (standprop.h). */
#include "standprop.h"

#include <math.h>
#include <nlopt.h>
#include <stdlib.h>
#include <string.h>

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

static void stats_of(const struct acc *t, const struct acc *q, struct standprop_stats *out)
{
	out->n_thrust = t->n;
	out->n_torque = q->n;
	out->thrust_rms = t->n ? sqrt(t->s2 / (double)t->n) : 0.0;
	out->thrust_mean = t->n ? t->s1 / (double)t->n : 0.0;
	out->torque_rms = q->n ? sqrt(q->s2 / (double)q->n) : 0.0;
	out->torque_mean = q->n ? q->s1 / (double)q->n : 0.0;
}

void standprop_summary_free(struct standprop_summary *s)
{
	if (!s)
		return;
	free(s->props);
	memset(s, 0, sizeof *s);
}

enum rs_status standprop_validate(const struct stand *s, const struct planet *earth,
				  const char *airfoil_dir, const struct prop_bemt_opts *opts,
				  standprop_filter *filter, void *ctx,
				  struct standprop_summary *out, struct rs_error *err)
{
	enum rs_status st = RS_OK;
	size_t nrows, ntables;
	const struct stand_row *rows = stand_rows(s, &nrows);
	const struct stand_table *tables = stand_tables(s, &ntables);
	struct prop_model **models = NULL;
	struct acc *acc = NULL;            /* 2 per propeller: thrust, torque */
	struct atmosphere *atm = NULL;
	struct acc all_t = {0}, all_q = {0};
	memset(out, 0, sizeof *out);
	out->props = calloc(nrows ? nrows : 1, sizeof *out->props);
	models = calloc(nrows ? nrows : 1, sizeof *models);
	acc = calloc(2 * (nrows ? nrows : 1), sizeof *acc);
	atm = calloc(ntables ? ntables : 1, sizeof *atm);
	if (!out->props || !models || !acc || !atm) {
		st = rs_error_set(err, RS_ENOMEM, NULL, 0, 0, "out of memory");
		goto done;
	}
	for (size_t t = 0; t < ntables; t++)
		if ((st = stand_atmosphere(&tables[t], earth, &atm[t], err)) != RS_OK)
			goto done;
	out->n_rows = nrows;
	for (size_t i = 0; i < nrows; i++) {
		const struct stand_row *r = &rows[i];
		if (!r->prop) {
			out->n_unmatched++;
			continue;
		}
		if (filter && !filter(r->prop, ctx))
			continue;
		size_t k = 0;
		while (k < out->nprops && out->props[k].prop != r->prop)
			k++;
		if (k == out->nprops) {
			out->props[k].prop = r->prop;
			models[k] = prop_model_create_opts(r->prop, "bemt", airfoil_dir, opts, err);
			if (!models[k]) {
				st = err ? err->status : RS_EINVAL;
				goto done;
			}
			out->nprops++;
		}
		struct prop_point pt;
		if ((st = prop_eval(models[k], &atm[r->table], r->rpm, 0.0, &pt)) != RS_OK) {
			rs_error_set(err, st, NULL, 0, 0, "prop %s: the model failed at %.0f rpm",
				     r->prop->id, r->rpm);
			goto done;
		}
		if (r->thrust_N > 0) {
			double e = pt.thrust_N / r->thrust_N - 1.0;
			acc_add(&acc[2 * k], e);
			acc_add(&all_t, e);
		}
		if (r->torque_Nm >= STAND_TORQUE_MIN_NM) {
			double e = pt.torque_Nm / r->torque_Nm - 1.0;
			acc_add(&acc[2 * k + 1], e);
			acc_add(&all_q, e);
		}
	}
	for (size_t k = 0; k < out->nprops; k++)
		stats_of(&acc[2 * k], &acc[2 * k + 1], &out->props[k].s);
	stats_of(&all_t, &all_q, &out->all);
done:
	for (size_t k = 0; models && k < out->nprops; k++)
		prop_model_free(models[k]);
	free(models);
	free(acc);
	free(atm);
	if (st != RS_OK)
		standprop_summary_free(out);
	return st;
}

/* ---- the family fit ----------------------------------------------------- */

struct family_fit {
	const struct stand *s;
	const struct planet *earth;
	const char *airfoil_dir;
	struct prop_family fam;            /* chord_scale varied */
	const struct prop *skip;
	int evals;
	enum rs_status st;
	struct rs_error *err;
};

static int fit_rows(const struct prop *p, void *ctx)
{
	const struct family_fit *f = ctx;
	return p != f->skip && !p->geometry[0] && strcmp(p->family, f->fam.name) == 0;
}

/* Mean square of the thrust and torque errors pooled, at chord scale x[0]. */
static double fit_objective(unsigned n, const double *x, double *grad, void *data)
{
	(void)n;
	(void)grad;
	struct family_fit *f = data;
	struct standprop_summary sum;
	struct prop_bemt_opts o;
	if (f->st != RS_OK)
		return HUGE_VAL;
	f->evals++;
	f->fam.chord_scale = x[0];
	prop_bemt_opts_default(&o);
	o.family = &f->fam;
	if ((f->st = standprop_validate(f->s, f->earth, f->airfoil_dir, &o, fit_rows, f, &sum,
					 f->err)) != RS_OK)
		return HUGE_VAL;
	const struct standprop_stats *a = &sum.all;
	double n_all = (double)(a->n_thrust + a->n_torque);
	double v = n_all > 0 ? ((double)a->n_thrust * a->thrust_rms * a->thrust_rms +
				(double)a->n_torque * a->torque_rms * a->torque_rms) / n_all
			     : HUGE_VAL;
	standprop_summary_free(&sum);
	return v;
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
	struct family_fit f = {.s = s, .earth = earth, .airfoil_dir = airfoil_dir, .fam = *base,
			       .skip = skip, .st = RS_OK, .err = err};
	size_t nr, n = 0;
	const struct stand_row *rows = stand_rows(s, &nr);
	for (size_t i = 0; i < nr; i++)
		n += rows[i].prop && fit_rows(rows[i].prop, &f);
	if (!n)
		return rs_error_set(err, RS_ENOTFOUND, NULL, 0, 0,
				    "no stand rows of family '%s' to fit", family);
	double x = 1.0, lb = 0.5, ub = 2.0, step = 0.05, minf;
	nlopt_opt opt = nlopt_create(NLOPT_LN_BOBYQA, 1);
	int ok = opt && nlopt_set_lower_bounds(opt, &lb) >= 0 &&
		 nlopt_set_upper_bounds(opt, &ub) >= 0 &&
		 nlopt_set_min_objective(opt, fit_objective, &f) >= 0 &&
		 nlopt_set_initial_step(opt, &step) >= 0 && nlopt_set_xtol_abs1(opt, 1e-4) >= 0 &&
		 nlopt_set_maxeval(opt, 100) >= 0;
	nlopt_result r = ok ? nlopt_optimize(opt, &x, &minf) : NLOPT_FAILURE;
	nlopt_destroy(opt);
	if (f.st != RS_OK)
		return f.st;
	if (r < 0)
		return rs_error_set(err, RS_ESOLVE, NULL, 0, 0,
				    "family %s: NLopt BOBYQA failed (%d)", family, (int)r);
	*out = *base;
	out->chord_scale = x;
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
