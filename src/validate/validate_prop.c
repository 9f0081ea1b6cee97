/* validate_prop.c: the propeller models against the UIUC measurements
 * (rules in validate_prop.h and doc/prop-model.md). */
#include "validate_prop.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "csvdb.h"
#include "jsonout.h"

/* The UIUC tests were run in a laboratory in Urbana, Illinois (field
 * elevation about 220 m); the data files give no temperature or pressure,
 * so a typical room condition is taken: 22 C at the 1976 standard
 * atmosphere's pressure for 220 m. CT and CP are normalised with the measured
 * density, so this choice only moves the Reynolds and Mach numbers. */
#define LAB_ALT_M 220.0
#define LAB_T_K 295.15

void validate_prop_lab_atmosphere(struct atmosphere *atm)
{
	const double R = 287.053, gamma = 1.4;
	double p = 101325.0 * pow(1.0 - 0.0065 * LAB_ALT_M / 288.15, 9.80665 / (R * 0.0065));
	double T = LAB_T_K;
	atm->T_K = T;
	atm->p_Pa = p;
	atm->rho_kg_per_m3 = p / (R * T);
	atm->mu_Pa_s = 1.458e-6 * T * sqrt(T) / (T + 110.4);   /* Sutherland */
	atm->a_mps = sqrt(gamma * R * T);
	atm->g_mps2 = 9.80665;
}

void validate_prop_table_free(struct validate_prop_table *t)
{
	free(t->rpm);
	free(t->J);
	free(t->ct);
	free(t->cp);
	memset(t, 0, sizeof *t);
}

static bool file_exists(const char *path)
{
	FILE *f = fopen(path, "rb");
	if (f)
		fclose(f);
	return f != NULL;
}

enum rs_status validate_prop_table_read(const char *path, bool advance, struct validate_prop_table *t,
				       struct rs_error *err)
{
	enum rs_status st = RS_OK;
	memset(t, 0, sizeof *t);
	struct csvdb *db = csvdb_read(path, err);
	if (!db)
		return err ? err->status : RS_EIO;
	int c_rpm = csvdb_col(db, "rpm", true, err);
	int c_j = (c_rpm < 0 || !advance) ? c_rpm : csvdb_col(db, "J", true, err);
	int c_ct = c_j < 0 ? -1 : csvdb_col(db, "CT", true, err);
	int c_cp = c_ct < 0 ? -1 : csvdb_col(db, "CP", true, err);
	if (c_cp < 0) {
		st = RS_ENOTFOUND;
		goto done;
	}
	size_t n = csvdb_rows(db);
	t->rpm = malloc((n ? n : 1) * sizeof *t->rpm);
	t->J = malloc((n ? n : 1) * sizeof *t->J);
	t->ct = malloc((n ? n : 1) * sizeof *t->ct);
	t->cp = malloc((n ? n : 1) * sizeof *t->cp);
	if (!t->rpm || !t->J || !t->ct || !t->cp) {
		st = rs_error_set(err, RS_ENOMEM, path, 0, 0, "out of memory");
		goto done;
	}
	for (size_t i = 0; i < n; i++) {
		t->J[i] = 0;
		if ((st = csvdb_double(db, i, c_rpm, true, 1, 1e6, 0, &t->rpm[i], err)) ||
		    (advance && (st = csvdb_double(db, i, c_j, true, 0, 10, 0, &t->J[i], err))) ||
		    (st = csvdb_double(db, i, c_ct, true, -2, 2, 0, &t->ct[i], err)) ||
		    (st = csvdb_double(db, i, c_cp, true, -2, 2, 0, &t->cp[i], err)))
			goto done;
	}
	t->n = n;
done:
	csvdb_free(db);
	if (st)
		validate_prop_table_free(t);
	return st;
}

/* Measured static coefficient at rpm: linear in rpm, clamped at the ends
 * (the static table sorted by rpm is assumed; UIUC files are). */
static double static_at(const struct validate_prop_table *s, const double *y, double rpm)
{
	size_t n = s->n;
	if (rpm <= s->rpm[0])
		return y[0];
	if (rpm >= s->rpm[n - 1])
		return y[n - 1];
	size_t k = 0;
	while (k + 2 < n && s->rpm[k + 1] <= rpm)
		k++;
	double d = s->rpm[k + 1] - s->rpm[k];
	return d > 0 ? y[k] + (rpm - s->rpm[k]) / d * (y[k + 1] - y[k]) : y[k];
}

static double now_us(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec * 1e6 + (double)ts.tv_nsec * 1e-3;
}

void validate_prop_summary_free(struct validate_prop_summary *s)
{
	if (!s)
		return;
	free(s->rows);
	s->rows = NULL;
	s->nrows = 0;
}

/* Squared relative errors and counts summed over the props. */
struct vp_totals {
	double s_ct, s_cp, c_ct, c_cp, a_ct, a_cp, p_ct, p_cp; /* static, commercial, advance, APC */
	double slope_sum, slope_abs, t_eval;
	size_t n_pts, n_com, n_adv, n_apc, n_slope, n_eval;
};

/* One prop's static table (UIUC): its row's errors, their RMS and mean, and
 * the slope of the CT error against rpm; into the totals. */
static void check_static(const struct prop_model *m, const struct atmosphere *atm, const struct prop *p,
			 const struct validate_prop_table *ts, struct validate_prop_row *row, struct vp_totals *t)
{
	struct prop_point pt;
	double se = 0, sc = 0, me = 0, mc = 0;
	double sx = 0, sy = 0, sxx = 0, sxy = 0;
	for (size_t i = 0; i < ts->n; i++) {
		double t0 = now_us();
		prop_eval(m, atm, ts->rpm[i], 0.0, &pt);
		t->t_eval += now_us() - t0;
		t->n_eval++;
		double et = pt.ct / ts->ct[i] - 1.0, ep = pt.cp / ts->cp[i] - 1.0;
		se += et * et;
		sc += ep * ep;
		me += et;
		mc += ep;
		double x = ts->rpm[i] / 1000.0;
		sx += x;
		sy += et;
		sxx += x * x;
		sxy += x * et;
	}
	double nn = (double)ts->n;
	row->n_static = ts->n;
	if (ts->n > 0) {
		row->ct_rms = sqrt(se / nn);
		row->cp_rms = sqrt(sc / nn);
		row->ct_mean = me / nn;
		row->cp_mean = mc / nn;
	}
	double den = nn * sxx - sx * sx;
	if (ts->n >= 3 && den > 0) {
		row->ct_slope_pct_per_krpm = 100.0 * (nn * sxy - sx * sy) / den;
		t->slope_sum += row->ct_slope_pct_per_krpm;
		t->slope_abs += fabs(row->ct_slope_pct_per_krpm);
		t->n_slope++;
	}
	t->s_ct += se;
	t->s_cp += sc;
	t->n_pts += ts->n;
	if (!p->research) {
		t->c_ct += se;
		t->c_cp += sc;
		t->n_com += ts->n;
	}
}

/* One prop's advance-ratio table against the static one at the same rpm
 * (the errors relative to the static coefficients; points past
 * VALIDATE_PROP_J_MAX or near zero thrust left out). */
static void check_advance(const struct prop_model *m, const struct atmosphere *atm, const struct prop *p,
			  const struct validate_prop_table *ts, const struct validate_prop_table *ta,
			  struct validate_prop_row *row, struct vp_totals *t)
{
	struct prop_point pt;
	double se = 0, sc = 0;
	size_t used = 0;
	for (size_t i = 0; i < ta->n; i++) {
		double ct0 = static_at(ts, ts->ct, ta->rpm[i]);
		double cp0 = static_at(ts, ts->cp, ta->rpm[i]);
		if (!(ta->J[i] <= VALIDATE_PROP_J_MAX) ||
		    !(ta->ct[i] > VALIDATE_PROP_CT_FRACTION * ct0))
			continue;
		double v = ta->J[i] * ta->rpm[i] / 60.0 * p->diameter_m;
		prop_eval(m, atm, ta->rpm[i], v, &pt);
		double et = (pt.ct - ta->ct[i]) / ct0, ep = (pt.cp - ta->cp[i]) / cp0;
		se += et * et;
		sc += ep * ep;
		used++;
	}
	row->n_advance = used;
	if (used) {
		row->advance_ct_rms = sqrt(se / (double)used);
		row->advance_cp_rms = sqrt(sc / (double)used);
	}
	t->a_ct += se;
	t->a_cp += sc;
	t->n_adv += used;
}

/* One prop's APC PER3 static table. */
static void check_apc(const struct prop_model *m, const struct atmosphere *atm, const struct validate_prop_table *tp,
		      struct validate_prop_row *row, struct vp_totals *t)
{
	struct prop_point pt;
	double se = 0, sc = 0, me = 0, mc = 0;
	for (size_t i = 0; i < tp->n; i++) {
		prop_eval(m, atm, tp->rpm[i], 0.0, &pt);
		double et = pt.ct / tp->ct[i] - 1.0, ep = pt.cp / tp->cp[i] - 1.0;
		se += et * et;
		sc += ep * ep;
		me += et;
		mc += ep;
	}
	row->n_apc = tp->n;
	if (tp->n) {
		row->apc_ct_rms = sqrt(se / (double)tp->n);
		row->apc_cp_rms = sqrt(sc / (double)tp->n);
		row->apc_ct_mean = me / (double)tp->n;
		row->apc_cp_mean = mc / (double)tp->n;
	}
	t->p_ct += se;
	t->p_cp += sc;
	t->n_apc += tp->n;
}

/* The summary's figures from the totals. */
static void summarise(const struct vp_totals *t, struct validate_prop_summary *out)
{
	out->n_points = t->n_pts;
	out->ct_rms = t->n_pts ? sqrt(t->s_ct / (double)t->n_pts) : 0;
	out->cp_rms = t->n_pts ? sqrt(t->s_cp / (double)t->n_pts) : 0;
	out->commercial_ct_rms = t->n_com ? sqrt(t->c_ct / (double)t->n_com) : 0;
	out->commercial_cp_rms = t->n_com ? sqrt(t->c_cp / (double)t->n_com) : 0;
	out->ct_slope_pct_per_krpm = t->n_slope ? t->slope_sum / (double)t->n_slope : 0;
	out->ct_slope_abs_pct_per_krpm = t->n_slope ? t->slope_abs / (double)t->n_slope : 0;
	out->n_advance = t->n_adv;
	out->advance_ct_rms = t->n_adv ? sqrt(t->a_ct / (double)t->n_adv) : 0;
	out->advance_cp_rms = t->n_adv ? sqrt(t->a_cp / (double)t->n_adv) : 0;
	out->n_apc = t->n_apc;
	out->apc_ct_rms = t->n_apc ? sqrt(t->p_ct / (double)t->n_apc) : 0;
	out->apc_cp_rms = t->n_apc ? sqrt(t->p_cp / (double)t->n_apc) : 0;
	out->us_per_eval = t->n_eval ? t->t_eval / (double)t->n_eval : 0;
}

enum rs_status validate_prop_compute(const struct prop *props, size_t n, const char *data_dir,
				     const char *kind, const struct prop_bemt_opts *opts,
				     struct validate_prop_summary *out, struct rs_error *err)
{
	enum rs_status st = RS_OK;
	struct atmosphere atm;
	char afdir[1024], path[1200];
	struct prop_model *m = NULL;
	struct validate_prop_table ts = {0}, ta = {0}, tp = {0};
	struct vp_totals t = {0};

	memset(out, 0, sizeof *out);
	snprintf(out->model, sizeof out->model, "%s", kind ? kind : "bemt");
	validate_prop_lab_atmosphere(&atm);
	snprintf(afdir, sizeof afdir, "%s/airfoils", data_dir);
	out->rows = calloc(n ? n : 1, sizeof *out->rows);
	if (!out->rows)
		return rs_error_set(err, RS_ENOMEM, NULL, 0, 0, "out of memory");

	for (size_t k = 0; k < n; k++) {
		const struct prop *p = &props[k];
		char sp[1200], ap[1200];
		snprintf(sp, sizeof sp, "%s/validation/uiuc/%s_static.csv", data_dir, p->id);
		snprintf(path, sizeof path, "%s/validation/uiuc/%s_advance.csv", data_dir, p->id);
		snprintf(ap, sizeof ap, "%s/validation/uiuc/%s_apc_static.csv", data_dir, p->id);
		bool has_s = file_exists(sp), has_a = has_s && file_exists(path);
		bool has_p = file_exists(ap);
		if (!has_s && !has_p)
			continue;
		if (!(m = prop_model_create_opts(p, kind, afdir, opts, err))) {
			st = err ? err->status : RS_EINVAL;
			goto done;
		}
		struct validate_prop_row *row = &out->rows[out->nrows++];
		snprintf(row->id, sizeof row->id, "%s", p->id);
		snprintf(row->family, sizeof row->family, "%s", p->family);
		row->research = p->research;
		if (has_s) {
			if ((st = validate_prop_table_read(sp, false, &ts, err)))
				goto done;
			check_static(m, &atm, p, &ts, row, &t);
			out->n_props++;
		}
		if (has_a && ts.n > 0) {
			if ((st = validate_prop_table_read(path, true, &ta, err)))
				goto done;
			check_advance(m, &atm, p, &ts, &ta, row, &t);
			validate_prop_table_free(&ta);
		}
		if (has_p) {
			if ((st = validate_prop_table_read(ap, false, &tp, err)))
				goto done;
			check_apc(m, &atm, &tp, row, &t);
			validate_prop_table_free(&tp);
		}
		validate_prop_table_free(&ts);
		prop_model_free(m);
		m = NULL;
	}
	summarise(&t, out);
done:
	validate_prop_table_free(&ts);
	validate_prop_table_free(&ta);
	validate_prop_table_free(&tp);
	prop_model_free(m);
	if (st)
		validate_prop_summary_free(out);
	return st;
}

static cJSON *overall_json(const struct validate_prop_summary *s)
{
	cJSON *o = cJSON_CreateObject();
	if (!o)
		return NULL;
	cJSON_AddStringToObject(o, "model", s->model);
	cJSON_AddNumberToObject(o, "n_props", (double)s->n_props);
	cJSON_AddNumberToObject(o, "n_points", (double)s->n_points);
	cJSON_AddNumberToObject(o, "ct_rms", s->ct_rms);
	cJSON_AddNumberToObject(o, "cp_rms", s->cp_rms);
	cJSON_AddNumberToObject(o, "commercial_ct_rms", s->commercial_ct_rms);
	cJSON_AddNumberToObject(o, "commercial_cp_rms", s->commercial_cp_rms);
	cJSON_AddNumberToObject(o, "ct_slope_pct_per_krpm", s->ct_slope_pct_per_krpm);
	cJSON_AddNumberToObject(o, "ct_slope_abs_pct_per_krpm", s->ct_slope_abs_pct_per_krpm);
	cJSON_AddNumberToObject(o, "n_advance", (double)s->n_advance);
	cJSON_AddNumberToObject(o, "advance_ct_rms", s->advance_ct_rms);
	cJSON_AddNumberToObject(o, "advance_cp_rms", s->advance_cp_rms);
	cJSON_AddNumberToObject(o, "n_apc", (double)s->n_apc);
	cJSON_AddNumberToObject(o, "apc_ct_rms", s->apc_ct_rms);
	cJSON_AddNumberToObject(o, "apc_cp_rms", s->apc_cp_rms);
	return o;
}

static enum rs_status print_json(FILE *out, const struct validate_prop_summary *s,
				 const struct validate_prop_summary *b, struct rs_error *err)
{
	enum rs_status st = RS_OK;
	cJSON *root = cJSON_CreateObject(), *props = NULL;
	if (!root)
		goto oom;
	cJSON *ov = overall_json(s);
	if (!ov)
		goto oom;
	cJSON_AddItemToObject(root, "overall", ov);
	if (b) {
		cJSON *bo = overall_json(b);
		if (!bo)
			goto oom;
		cJSON_AddItemToObject(root, "baseline", bo);
	}
	if (!(props = cJSON_AddArrayToObject(root, "props")))
		goto oom;
	for (size_t i = 0; i < s->nrows; i++) {
		const struct validate_prop_row *r = &s->rows[i];
		cJSON *o = cJSON_CreateObject();
		if (!o)
			goto oom;
		cJSON_AddItemToArray(props, o);
		cJSON_AddStringToObject(o, "id", r->id);
		cJSON_AddStringToObject(o, "family", r->family);
		cJSON_AddBoolToObject(o, "research", r->research);
		cJSON_AddNumberToObject(o, "n_static", (double)r->n_static);
		if (r->n_static) {
			cJSON_AddNumberToObject(o, "ct_rms", r->ct_rms);
			cJSON_AddNumberToObject(o, "cp_rms", r->cp_rms);
			cJSON_AddNumberToObject(o, "ct_mean", r->ct_mean);
			cJSON_AddNumberToObject(o, "cp_mean", r->cp_mean);
			cJSON_AddNumberToObject(o, "ct_slope_pct_per_krpm", r->ct_slope_pct_per_krpm);
		}
		cJSON_AddNumberToObject(o, "n_advance", (double)r->n_advance);
		if (r->n_advance) {
			cJSON_AddNumberToObject(o, "advance_ct_rms", r->advance_ct_rms);
			cJSON_AddNumberToObject(o, "advance_cp_rms", r->advance_cp_rms);
		}
		cJSON_AddNumberToObject(o, "n_apc", (double)r->n_apc);
		if (r->n_apc) {
			cJSON_AddNumberToObject(o, "apc_ct_rms", r->apc_ct_rms);
			cJSON_AddNumberToObject(o, "apc_cp_rms", r->apc_cp_rms);
			cJSON_AddNumberToObject(o, "apc_ct_mean", r->apc_ct_mean);
			cJSON_AddNumberToObject(o, "apc_cp_mean", r->apc_cp_mean);
		}
	}
	st = rs_json_write_line(out, root, "the validation output", err);
	goto done;
oom:
	st = rs_error_set(err, RS_ENOMEM, NULL, 0, 0, "out of memory");
done:
	cJSON_Delete(root);
	return st;
}

static void print_overall(FILE *out, const struct validate_prop_summary *s)
{
	fprintf(out, "%-9s static CT %5.1f %%  CP %5.1f %%   commercial CT %5.1f %%  CP %5.1f %%   "
		"CT slope %+5.2f %%/krpm (mean |slope| %4.2f)   advance CT %5.1f %%  CP %5.1f %%   "
		"vs APC PER3 CT %5.1f %%  CP %5.1f %%\n",
		s->model, 100 * s->ct_rms, 100 * s->cp_rms, 100 * s->commercial_ct_rms,
		100 * s->commercial_cp_rms, s->ct_slope_pct_per_krpm, s->ct_slope_abs_pct_per_krpm,
		100 * s->advance_ct_rms, 100 * s->advance_cp_rms, 100 * s->apc_ct_rms,
		100 * s->apc_cp_rms);
}

enum rs_status validate_prop_print(FILE *out, const struct validate_prop_summary *s,
				   const struct validate_prop_summary *baseline, bool json,
				   struct rs_error *err)
{
	if (json)
		return print_json(out, s, baseline, err);
	fprintf(out, "Propeller model '%s' against UIUC measurements (errors in %%; static: "
		"model/measured - 1; advance: J <= %.1f, CT > %.2f CT_static, error / static "
		"coefficient)\n\n", s->model, VALIDATE_PROP_J_MAX, VALIDATE_PROP_CT_FRACTION);
	fprintf(out, "%-20s %-7s %3s  %6s %6s %6s %6s %7s  %3s %6s %6s  %3s %6s %6s\n", "id",
		"family", "n", "CT rms", "CP rms", "CT avg", "CP avg", "slope", "nJ", "CT rms",
		"CP rms", "nA", "APC CT", "APC CP");
	for (size_t i = 0; i < s->nrows; i++) {
		const struct validate_prop_row *r = &s->rows[i];
		char fam[40];
		snprintf(fam, sizeof fam, "%s%s", r->family, r->research ? "*" : "");
		fprintf(out, "%-20s %-7s %3zu", r->id, fam, r->n_static);
		if (r->n_static)
			fprintf(out, "  %6.1f %6.1f %+6.1f %+6.1f %+7.2f", 100 * r->ct_rms,
				100 * r->cp_rms, 100 * r->ct_mean, 100 * r->cp_mean,
				r->ct_slope_pct_per_krpm);
		else
			fprintf(out, "  %6s %6s %6s %6s %7s", "-", "-", "-", "-", "-");
		fprintf(out, "  %3zu", r->n_advance);
		if (r->n_advance)
			fprintf(out, " %6.1f %6.1f", 100 * r->advance_ct_rms, 100 * r->advance_cp_rms);
		else
			fprintf(out, " %6s %6s", "-", "-");
		fprintf(out, "  %3zu", r->n_apc);
		if (r->n_apc)
			fprintf(out, " %+6.1f %+6.1f", 100 * r->apc_ct_mean, 100 * r->apc_cp_mean);
		fprintf(out, "\n");
	}
	fprintf(out, "\n(* research design; APC columns: mean signed error against APC PER3 "
		"computed static data, a weaker reference)\n\n");
	print_overall(out, s);
	if (baseline)
		print_overall(out, baseline);
	fprintf(out, "\n%zu propellers, %zu static points, %zu advance points; %.1f us per prop_eval\n",
		s->n_props, s->n_points, s->n_advance, s->us_per_eval);
	return ferror(out) ? rs_error_set(err, RS_EIO, NULL, 0, 0,
					  "cannot write the validation output") : RS_OK;
}

enum rs_status validate_prop_run(const struct prop *props, size_t n, const char *data_dir,
				 bool json, FILE *out, struct rs_error *err)
{
	struct validate_prop_summary s, b;
	enum rs_status st = validate_prop_compute(props, n, data_dir, "bemt", NULL, &s, err);
	if (st)
		return st;
	st = validate_prop_compute(props, n, data_dir, "momentum", NULL, &b, err);
	if (!st) {
		st = validate_prop_print(out, &s, &b, json, err);
		validate_prop_summary_free(&b);
	}
	validate_prop_summary_free(&s);
	return st;
}
