/* validate_stand.c: propeller + motor + ESC against the maker test stands,
 * with the fit of the drive's global constants and leave-one-out figures
 * (validate_stand.h). */
#include "validate_stand.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "drive.h"
#include "jsonout.h"
#include "outfile.h"
#include "root.h"
#include "rotor.h"
#include "standprop.h"
#include "validate_motor.h"

#define RPM_PER_RAD_S (60.0 / (2.0 * M_PI))

/* ---- running sums ---------------------------------------------------------- */

struct acc {
	size_t n;
	double s1, s2;
};

static void acc_add(struct acc *a, double e)
{
	a->n++;
	a->s1 += e;
	a->s2 += e * e;
}

static struct vstand_stat acc_stat(const struct acc *a)
{
	double n = a->n ? (double)a->n : 1.0;
	struct vstand_stat s = {a->n, a->n ? sqrt(a->s2 / n) : (double)NAN,
				a->n ? a->s1 / n : (double)NAN};
	return s;
}

/* Every figure's sums. */
struct accs {
	struct acc thr_T, thr_rpm, thr_I, full_T, pw_P, pw_rpm, pr_T, pr_Q, mot_I;
	size_t unreachable;
};

static void accs_figures(const struct accs *a, struct vstand_figures *f)
{
	f->thrust_at_throttle = acc_stat(&a->thr_T);
	f->rpm_at_throttle = acc_stat(&a->thr_rpm);
	f->current_at_throttle = acc_stat(&a->thr_I);
	f->thrust_at_full_throttle = acc_stat(&a->full_T);
	f->power_at_thrust = acc_stat(&a->pw_P);
	f->rpm_at_thrust = acc_stat(&a->pw_rpm);
	f->unreachable = a->unreachable;
	f->prop_thrust = acc_stat(&a->pr_T);
	f->prop_torque = acc_stat(&a->pr_Q);
	f->motor_current = acc_stat(&a->mot_I);
}

/* ---- the drive of a row ---------------------------------------------------- */

static void bench_drive(const struct motor *m, const struct vstand_drive *dc, struct motor *mm,
			struct esc *e)
{
	*mm = *m;
	mm->r_factor = dc->r_factor;
	esc_of_rating(VALIDATE_MOTOR_ESC_RATING_A, e);
	e->pwm_g_s = dc->pwm_g_s;
	e->max_duty = dc->max_duty;
}

/* The model's throttle (duty / d_max) of the bench ESC at a command (0..1):
 * its curve runs from duty0 to d_max (validate_motor.h). */
static double bench_throttle(const struct vstand_drive *dc, double command)
{
	double t = (dc->duty0 + (dc->max_duty - dc->duty0) * command) / dc->max_duty;
	return command > 0 ? fmin(t, 1.0) : 0.0; /* 1 exactly at full command, not 1 + 1 ulp */
}

/* (d) terms at r_factor kR and G = 1: P = A + G B, and the duty. */
static void drive_terms(const struct stand_row *r, const struct motor *m, double kR, double *A,
			double *B, double *duty)
{
	struct vstand_drive dc = {kR, 0, 0, 1};
	struct motor mm;
	struct esc e;
	struct drive_op d;
	bench_drive(m, &dc, &mm, &e);
	drive_at_torque(&mm, &e, r->volts, r->rpm / RPM_PER_RAD_S, r->torque_Nm, &d);
	double x = d.duty * (1.0 - d.duty);
	*A = r->volts * d.duty * d.current_a;
	*B = r->volts * r->volts * x * x;
	*duty = d.duty;
}

struct fit_ctx {
	const struct stand *s;
	bool (*use)(size_t, void *);
	void *ctx;
};

static bool row_in_fit(const struct fit_ctx *f, const struct stand_row *r)
{
	return r->torque_Nm > 0 && r->power_w > 0 && (!f->use || f->use(r->table, f->ctx));
}

/* The best G at kR (closed form) and the sum of squares it leaves. */
static double fit_g(const struct fit_ctx *f, double kR, double *g_out)
{
	size_t nr, nt;
	const struct stand_row *rows = stand_rows(f->s, &nr);
	const struct stand_table *tabs = stand_tables(f->s, &nt);
	double sab = 0, sbb = 0, saa = 0, sa = 0, sb = 0;
	size_t n = 0;
	for (size_t i = 0; i < nr; i++) {
		if (!row_in_fit(f, &rows[i]))
			continue;
		double A, B, d;
		drive_terms(&rows[i], tabs[rows[i].table].motor, kR, &A, &B, &d);
		double a = A / rows[i].power_w - 1.0, b = B / rows[i].power_w;
		sab += a * b, sbb += b * b, saa += a * a, sa += a, sb += b;
		n++;
	}
	double g = sbb > 0 ? -sab / sbb : 0; /* minimises sum (a + g b)^2 */
	if (g_out)
		*g_out = g;
	return saa + 2 * g * sab + g * g * sbb;
}

void vstand_fit_drive(const struct stand *s, bool (*use)(size_t table, void *ctx), void *ctx,
		      struct vstand_drive *out)
{
	struct fit_ctx f = {s, use, ctx};
	/* golden-section search for the resistance factor on [1, 4] */
	const double phi = 0.5 * (sqrt(5.0) - 1.0);
	double lo = 1.0, hi = 4.0;
	double x1 = hi - phi * (hi - lo), x2 = lo + phi * (hi - lo);
	double f1 = fit_g(&f, x1, NULL), f2 = fit_g(&f, x2, NULL);
	while (hi - lo > 1e-7) {
		if (f1 < f2) {
			hi = x2, x2 = x1, f2 = f1;
			x1 = hi - phi * (hi - lo), f1 = fit_g(&f, x1, NULL);
		} else {
			lo = x1, x1 = x2, f1 = f2;
			x2 = lo + phi * (hi - lo), f2 = fit_g(&f, x2, NULL);
		}
	}
	out->r_factor = 0.5 * (lo + hi);
	fit_g(&f, out->r_factor, &out->pwm_g_s);
	/* d_max: the mean duty (d) needs at full throttle; then
	 * duty = d0 + (d_max - d0) t: least squares in d0 */
	size_t nr, nt;
	const struct stand_row *rows = stand_rows(s, &nr);
	const struct stand_table *tabs = stand_tables(s, &nt);
	double sum = 0, num = 0, den = 0;
	size_t nfull = 0;
	for (size_t i = 0; i < nr; i++) {
		double A, B, d;
		if (!row_in_fit(&f, &rows[i]) || rows[i].throttle < 1.0)
			continue;
		drive_terms(&rows[i], tabs[rows[i].table].motor, out->r_factor, &A, &B, &d);
		sum += d;
		nfull++;
	}
	out->max_duty = nfull ? sum / (double)nfull : 1.0;
	for (size_t i = 0; i < nr; i++) {
		if (!row_in_fit(&f, &rows[i]))
			continue;
		double A, B, d, t = rows[i].throttle;
		drive_terms(&rows[i], tabs[rows[i].table].motor, out->r_factor, &A, &B, &d);
		num += (d - out->max_duty * t) * (1.0 - t);
		den += (1.0 - t) * (1.0 - t);
	}
	out->duty0 = den > 0 ? num / den : 0;
}

/* ---- one row ------------------------------------------------------------------ */

struct thrust_ctx {
	const struct prop_model *pm;
	const struct atmosphere *atm;
	double target;
};

static double thrust_residual(double omega, void *vctx)
{
	const struct thrust_ctx *c = vctx;
	struct prop_point pp;
	prop_eval(c->pm, c->atm, omega * RPM_PER_RAD_S, 0, &pp);
	return pp.thrust_N - c->target;
}

/* The propeller's speed for a static thrust (bracketed from the measured rpm). */
static bool speed_for_thrust(const struct prop_model *pm, const struct atmosphere *atm, double thrust_N,
			     double rpm_hint, double *omega)
{
	struct thrust_ctx c = {pm, atm, thrust_N};
	double lo = 1.0 / RPM_PER_RAD_S, hi = 2.0 * rpm_hint / RPM_PER_RAD_S;
	double flo = thrust_residual(lo, &c), fhi = thrust_residual(hi, &c);
	for (int k = 0; k < 10 && fhi < 0; k++)
		fhi = thrust_residual(hi *= 2, &c);
	if (!(flo < 0 && fhi >= 0))
		return false;
	return root_brent(thrust_residual, &c, lo, hi, flo, fhi, 1e-12, 1e-13, 200, omega) == RS_OK;
}

/* The errors of one row (NAN where a figure does not apply). */
struct row_err {
	double thr_T, thr_rpm, thr_I, full_T, pw_P, pw_rpm, pr_T, pr_Q, mot_I;
	bool unreachable;
};

static void row_errors(const struct stand_row *r, const struct motor *m, const struct prop_model *pm,
		       const struct atmosphere *atm, const struct vstand_drive *dc, struct row_err *e)
{
	struct motor mm;
	struct esc esc;
	struct drive_op d;
	bench_drive(m, dc, &mm, &esc);
	e->thr_T = e->thr_rpm = e->thr_I = e->full_T = e->pw_P = e->pw_rpm = e->pr_T = e->pr_Q = e->mot_I = NAN;
	e->unreachable = false;
	if (r->torque_Nm > 0 && r->current_a > 0) { /* (d) */
		drive_at_torque(&mm, &esc, r->volts, r->rpm / RPM_PER_RAD_S, r->torque_Nm, &d);
		e->mot_I = d.bus_current_a / r->current_a - 1.0;
	}
	if (!pm)
		return;
	struct prop_point pp;
	if (prop_eval(pm, atm, r->rpm, 0, &pp) == RS_OK) { /* (c) */
		if (r->thrust_N > 0)
			e->pr_T = pp.thrust_N / r->thrust_N - 1.0;
		if (r->torque_Nm >= STAND_TORQUE_MIN_NM)
			e->pr_Q = pp.torque_Nm / r->torque_Nm - 1.0;
	}
	struct rotor rot = {r->prop, pm, &mm, esc};
	struct rotor_op op;
	if (r->throttle > 0 &&
	    rotor_at_throttle(&rot, atm, r->volts, bench_throttle(dc, r->throttle), 0, &op, NULL) == RS_OK) {
		if (r->thrust_N > 0) /* (a) */
			e->thr_T = op.thrust_N / r->thrust_N - 1.0;
		if (r->throttle >= 1.0)
			e->full_T = e->thr_T;
		e->thr_rpm = op.rpm / r->rpm - 1.0;
		if (r->current_a > 0)
			e->thr_I = op.bus_current_a / r->current_a - 1.0;
	}
	double omega;
	if (r->thrust_N > 0 && speed_for_thrust(pm, atm, r->thrust_N, r->rpm, &omega)) { /* (b) */
		/* the drive at the speed that gives the measured thrust; a row that
		 * needs more than full throttle still has a power, and is counted */
		struct prop_point pb;
		prop_eval(pm, atm, omega * RPM_PER_RAD_S, 0, &pb);
		drive_at_torque(&mm, &esc, r->volts, omega, pb.torque_Nm, &d);
		e->pw_P = d.bus_power_w / r->power_w - 1.0;
		e->pw_rpm = omega * RPM_PER_RAD_S / r->rpm - 1.0;
		e->unreachable = d.throttle > 1.0;
	}
}

static void accs_add(struct accs *a, const struct row_err *e)
{
	struct {
		struct acc *a;
		double v;
	} f[] = {{&a->thr_T, e->thr_T}, {&a->thr_rpm, e->thr_rpm}, {&a->thr_I, e->thr_I},
		 {&a->full_T, e->full_T}, {&a->pw_P, e->pw_P},   {&a->pw_rpm, e->pw_rpm},   {&a->pr_T, e->pr_T},
		 {&a->pr_Q, e->pr_Q},   {&a->mot_I, e->mot_I}};
	for (size_t k = 0; k < sizeof f / sizeof f[0]; k++)
		if (isfinite(f[k].v))
			acc_add(f[k].a, f[k].v);
	a->unreachable += e->unreachable;
}

/* ---- the propeller models --------------------------------------------------- */

/* One model per distinct propeller: with the shipped family, and with the
 * family refitted without that propeller (for generated blades of a fitted
 * family; otherwise the same model). */
struct pmodels {
	size_t n;
	const struct prop **prop;
	struct prop_model **fit, **loo;
};

static void pmodels_free(struct pmodels *p)
{
	for (size_t i = 0; i < p->n; i++) {
		if (p->loo[i] != p->fit[i])
			prop_model_free(p->loo[i]);
		prop_model_free(p->fit[i]);
	}
	free(p->prop);
	free(p->fit);
	free(p->loo);
	memset(p, 0, sizeof *p);
}

static size_t pmodels_index(const struct pmodels *p, const struct prop *pr)
{
	for (size_t i = 0; i < p->n; i++)
		if (p->prop[i] == pr)
			return i;
	return (size_t)-1;
}

static enum rs_status pmodels_build(const struct stand *s, const struct rs_db *db,
				    const struct planet *earth, struct pmodels *p, struct rs_error *err)
{
	size_t nr;
	const struct stand_row *rows = stand_rows(s, &nr);
	memset(p, 0, sizeof *p);
	p->prop = calloc(nr ? nr : 1, sizeof *p->prop);
	p->fit = calloc(nr ? nr : 1, sizeof *p->fit);
	p->loo = calloc(nr ? nr : 1, sizeof *p->loo);
	if (!p->prop || !p->fit || !p->loo) {
		pmodels_free(p);
		return rs_error_set(err, RS_ENOMEM, NULL, 0, 0, "out of memory");
	}
	for (size_t i = 0; i < nr; i++) {
		const struct prop *pr = rows[i].prop;
		if (!pr || pmodels_index(p, pr) != (size_t)-1)
			continue;
		size_t k = p->n++;
		p->prop[k] = pr;
		if (!(p->fit[k] = prop_model_create(pr, "bemt", rs_db_airfoil_dir(db), err)))
			goto fail;
		p->loo[k] = p->fit[k];
		if (pr->geometry[0] || strcmp(pr->family, STAND_PROP_FAMILY) != 0)
			continue; /* measured geometry or a family not fitted on the stands */
		struct prop_family loo;
		if (standprop_family_fit(s, earth, rs_db_airfoil_dir(db), STAND_PROP_FAMILY, pr, &loo, NULL,
					 err) != RS_OK)
			goto fail;
		struct prop_bemt_opts o;
		prop_bemt_opts_default(&o);
		o.family = &loo;
		if (!(p->loo[k] = prop_model_create_opts(pr, "bemt", rs_db_airfoil_dir(db), &o, err)))
			goto fail;
	}
	return RS_OK;
fail:
	pmodels_free(p);
	return err ? err->status : RS_ESOLVE;
}

/* ---- the whole comparison ----------------------------------------------------- */

static bool not_table(size_t table, void *ctx)
{
	return table != *(const size_t *)ctx;
}

enum rs_status vstand_compute(const struct rs_db *db, struct vstand_summary *out,
			      struct rs_error *err)
{
	enum rs_status st = RS_OK;
	size_t nmot, nprops, nt, nr, npl;
	const struct motor *motors = rs_db_motors(db, &nmot);
	const struct prop *props = rs_db_props(db, &nprops);
	const struct planet *planets = rs_db_planets(db, &npl);
	const struct planet *earth = planet_find(planets, npl, "earth");
	struct pmodels pm = {0};
	struct atmosphere *atm = NULL;
	struct row_err *fit = NULL, *loo = NULL;
	memset(out, 0, sizeof *out);
	if (!earth)
		return rs_error_set(err, RS_ENOTFOUND, rs_db_file(db, "planets"), 0, 0,
				    "no planet 'earth' for the test atmosphere");
	struct stand *s = stand_load(rs_db_data_dir(db), motors, nmot, props, nprops, err);
	if (!s)
		return err ? err->status : RS_EIO;
	const struct stand_table *tabs = stand_tables(s, &nt);
	const struct stand_row *rows = stand_rows(s, &nr);
	out->shipped = (struct vstand_drive){MOTOR_R_FACTOR, ESC_PWM_G_S, VALIDATE_MOTOR_ESC_DUTY0, ESC_MAX_DUTY};
	vstand_fit_drive(s, NULL, NULL, &out->fitted);
	out->tables = calloc(nt ? nt : 1, sizeof *out->tables);
	atm = calloc(nt ? nt : 1, sizeof *atm);
	fit = calloc(nr ? nr : 1, sizeof *fit);
	loo = calloc(nr ? nr : 1, sizeof *loo);
	if (!out->tables || !atm || !fit || !loo) {
		st = rs_error_set(err, RS_ENOMEM, NULL, 0, 0, "out of memory");
		goto done;
	}
	out->ntables = nt;
	for (size_t t = 0; t < nt; t++) {
		struct vstand_table *vt = &out->tables[t];
		snprintf(vt->motor_id, sizeof vt->motor_id, "%s", tabs[t].motor->id);
		snprintf(vt->model, sizeof vt->model, "%s", tabs[t].motor->model);
		snprintf(vt->file, sizeof vt->file, "%s", tabs[t].file);
		vstand_fit_drive(s, not_table, &t, &vt->loo_drive);
		if ((st = stand_atmosphere(&tabs[t], earth, &atm[t], err)) != RS_OK)
			goto done;
	}
	if ((st = pmodels_build(s, db, earth, &pm, err)) != RS_OK)
		goto done;
	/* the rows in parallel, each into its own slot; sums in row order below */
#pragma omp parallel for schedule(dynamic, 8)
	for (size_t i = 0; i < nr; i++) {
		const struct stand_row *r = &rows[i];
		size_t k = r->prop ? pmodels_index(&pm, r->prop) : (size_t)-1;
		const struct motor *m = tabs[r->table].motor;
		row_errors(r, m, k != (size_t)-1 ? pm.fit[k] : NULL, &atm[r->table], &out->shipped, &fit[i]);
		row_errors(r, m, k != (size_t)-1 ? pm.loo[k] : NULL, &atm[r->table],
			   &out->tables[r->table].loo_drive, &loo[i]);
	}
	struct accs all = {0}, all_loo = {0};
	for (size_t t = 0; t < nt; t++) {
		struct accs a = {0}, al = {0};
		for (size_t i = tabs[t].first; i < tabs[t].first + tabs[t].n; i++) {
			accs_add(&a, &fit[i]);
			accs_add(&al, &loo[i]);
			accs_add(&all, &fit[i]);
			accs_add(&all_loo, &loo[i]);
			out->rows_without_prop += rows[i].prop == NULL;
		}
		accs_figures(&a, &out->tables[t].fit);
		accs_figures(&al, &out->tables[t].loo);
	}
	if (!(out->points = calloc(nr ? nr : 1, sizeof *out->points))) {
		st = rs_error_set(err, RS_ENOMEM, NULL, 0, 0, "out of memory");
		goto done;
	}
	for (size_t i = 0; i < nr; i++)
		if (isfinite(loo[i].pw_P))
			out->points[out->npoints++] =
				(struct vstand_point){rows[i].table, rows[i].thrust_N, rows[i].power_w,
						      rows[i].power_w * (1.0 + loo[i].pw_P)};
	out->rows = nr;
	accs_figures(&all, &out->overall);
	accs_figures(&all_loo, &out->overall_loo);
done:
	if (st != RS_OK)
		vstand_free(out);
	pmodels_free(&pm);
	free(atm);
	free(fit);
	free(loo);
	stand_free(s);
	return st;
}

void vstand_free(struct vstand_summary *s)
{
	free(s->tables);
	free(s->points);
	s->tables = NULL;
	s->points = NULL;
	s->ntables = s->npoints = 0;
}

/* ---- output ------------------------------------------------------------------------ */

struct named_stat {
	const char *key;
	const struct vstand_stat *s;
};

/* The figures by key, in the order of the table. */
static size_t figure_list(const struct vstand_figures *f, struct named_stat *o)
{
	size_t k = 0;
	o[k++] = (struct named_stat){"thrust_at_throttle", &f->thrust_at_throttle};
	o[k++] = (struct named_stat){"rpm_at_throttle", &f->rpm_at_throttle};
	o[k++] = (struct named_stat){"current_at_throttle", &f->current_at_throttle};
	o[k++] = (struct named_stat){"thrust_at_full_throttle", &f->thrust_at_full_throttle};
	o[k++] = (struct named_stat){"power_at_thrust", &f->power_at_thrust};
	o[k++] = (struct named_stat){"rpm_at_thrust", &f->rpm_at_thrust};
	o[k++] = (struct named_stat){"prop_thrust", &f->prop_thrust};
	o[k++] = (struct named_stat){"prop_torque", &f->prop_torque};
	o[k++] = (struct named_stat){"motor_current", &f->motor_current};
	return k;
}

static void figures_json(cJSON *o, const struct vstand_figures *f, const char *suffix)
{
	struct named_stat l[9];
	size_t n = figure_list(f, l);
	char key[64];
	for (size_t i = 0; i < n; i++) {
		snprintf(key, sizeof key, "%s_rms%s", l[i].key, suffix);
		rs_json_num(o, key, l[i].s->rms);
		snprintf(key, sizeof key, "%s_mean%s", l[i].key, suffix);
		rs_json_num(o, key, l[i].s->mean);
		snprintf(key, sizeof key, "%s_n%s", l[i].key, suffix);
		rs_json_num(o, key, (double)l[i].s->n);
	}
	snprintf(key, sizeof key, "unreachable_thrust_rows%s", suffix);
	rs_json_num(o, key, (double)f->unreachable);
}

static void drive_json(cJSON *o, const struct vstand_drive *d)
{
	rs_json_num(o, "r_factor", d->r_factor);
	rs_json_num(o, "pwm_g_s", d->pwm_g_s);
	rs_json_num(o, "esc_duty0", d->duty0);
	rs_json_num(o, "esc_max_duty", d->max_duty);
}

static enum rs_status print_json(const struct vstand_summary *s, FILE *out, struct rs_error *err)
{
	enum rs_status st = RS_OK;
	cJSON *root = cJSON_CreateObject(), *o, *arr, *c;
	if (!root || !(o = cJSON_AddObjectToObject(root, "overall")))
		goto oom;
	figures_json(o, &s->overall, "");
	figures_json(o, &s->overall_loo, "_loo");
	rs_json_num(o, "rows", (double)s->rows);
	rs_json_num(o, "rows_without_prop", (double)s->rows_without_prop);
	if (!(c = cJSON_AddObjectToObject(root, "constants")))
		goto oom;
	cJSON *sh = cJSON_AddObjectToObject(c, "shipped"), *ft = cJSON_AddObjectToObject(c, "fitted");
	if (!sh || !ft)
		goto oom;
	drive_json(sh, &s->shipped);
	drive_json(ft, &s->fitted);
	rs_json_num(c, "diode_v", ESC_DIODE_V);
	rs_json_num(c, "i0_exponent", MOTOR_I0_EXPONENT);
	rs_json_num(c, "esc_rating_a", VALIDATE_MOTOR_ESC_RATING_A);
	if (!(arr = cJSON_AddArrayToObject(root, "tables")))
		goto oom;
	for (size_t i = 0; i < s->ntables; i++) {
		const struct vstand_table *t = &s->tables[i];
		cJSON *e = cJSON_CreateObject(), *ld;
		if (!e || !cJSON_AddItemToArray(arr, e))
			goto oom;
		cJSON_AddStringToObject(e, "motor", t->motor_id);
		cJSON_AddStringToObject(e, "model", t->model);
		cJSON_AddStringToObject(e, "table", t->file);
		figures_json(e, &t->fit, "");
		figures_json(e, &t->loo, "_loo");
		if (!(ld = cJSON_AddObjectToObject(e, "loo_constants")))
			goto oom;
		drive_json(ld, &t->loo_drive);
	}
	st = rs_json_write_line(out, root, "the JSON report", err);
	goto done;
oom:
	st = rs_error_set(err, RS_ENOMEM, NULL, 0, 0, "out of memory");
done:
	cJSON_Delete(root);
	return st;
}

static void print_cells(FILE *out, const struct vstand_figures *f)
{
	struct named_stat l[9];
	size_t n = figure_list(f, l);
	for (size_t i = 0; i < n; i++)
		fprintf(out, "  %5.1f %5.1f", 100 * l[i].s->rms, 100 * l[i].s->mean);
	fputc('\n', out);
}

static void print_table(const struct vstand_summary *s, FILE *out)
{
	fprintf(out,
		"Propeller + motor + ESC against the KDE Direct test stands: %zu rows of %zu tables "
		"(%zu without a propeller in the database)\n"
		"errors in %% (predicted/measured - 1), rms and mean; torque on rows >= %.2f N m\n"
		"(a) at the measured throttle: thrust, rpm, supply current; (b) at the measured thrust: "
		"supply power, rpm;\n(c) propeller alone at the measured rpm: thrust, torque; (d) motor "
		"and ESC at the measured rpm and torque: supply current\n\n",
		s->rows, s->ntables, s->rows_without_prop, STAND_TORQUE_MIN_NM);
	fprintf(out, "%-16s %-12s %11s %11s %11s %11s %11s %11s %11s %11s %11s\n", "motor", "", "(a) thrust",
		"(a) rpm", "(a) current", "(a) T full", "(b) power", "(b) rpm", "(c) thrust", "(c) torque",
		"(d) current");
	for (size_t i = 0; i < s->ntables; i++) {
		fprintf(out, "%-16s %-12s", s->tables[i].model, "fit");
		print_cells(out, &s->tables[i].fit);
		fprintf(out, "%-16s %-12s", "", "leave-out");
		print_cells(out, &s->tables[i].loo);
	}
	fprintf(out, "%-16s %-12s", "overall", "fit");
	print_cells(out, &s->overall);
	fprintf(out, "%-16s %-12s", "", "leave-out");
	print_cells(out, &s->overall_loo);
	fprintf(out,
		"\n(b) rows whose thrust the model reaches only beyond full throttle: %zu (leave-out %zu)\n"
		"drive constants, shipped / fitted on all tables: R factor %.3f / %.3f, ripple G %.4f / "
		"%.4f S, maximum duty %.3f / %.3f, bench ESC duty0 %.3f / %.3f (freewheel diodes %.1f V)\n",
		s->overall.unreachable, s->overall_loo.unreachable, s->shipped.r_factor,
		s->fitted.r_factor, s->shipped.pwm_g_s, s->fitted.pwm_g_s, s->shipped.max_duty,
		s->fitted.max_duty, s->shipped.duty0, s->fitted.duty0, ESC_DIODE_V);
}

enum rs_status vstand_write_accuracy(const struct vstand_summary *s, FILE *f, struct rs_error *err)
{
	struct named_stat a[9], b[9];
	size_t n = figure_list(&s->overall, a);
	figure_list(&s->overall_loo, b);
	int bad = fprintf(f, "figure,rms,mean,n,rms_loo,mean_loo,n_loo,tables\n") < 0;
	for (size_t i = 0; i < n; i++)
		bad |= fprintf(f, "%s,%.4f,%.4f,%zu,%.4f,%.4f,%zu,%zu\n", a[i].key, a[i].s->rms,
			       a[i].s->mean, a[i].s->n, b[i].s->rms, b[i].s->mean, b[i].s->n,
			       s->ntables) < 0;
	return bad ? rs_error_set(err, RS_EIO, NULL, 0, 0, "cannot write the accuracy table") : RS_OK;
}

enum rs_status vstand_write_accuracy_file(const struct rs_db *db, const char *path,
					  struct rs_error *err)
{
	struct vstand_summary s;
	struct outfile o;
	enum rs_status st = vstand_compute(db, &s, err);
	if (st != RS_OK)
		return st;
	if ((st = outfile_open(&o, path, "w", err)) == RS_OK) {
		if ((st = vstand_write_accuracy(&s, o.f, err)) == RS_OK)
			st = outfile_commit(&o, err);
		else
			outfile_abort(&o);
	}
	vstand_free(&s);
	return st;
}

enum rs_status vstand_run(const struct rs_db *db, bool json, FILE *out, struct rs_error *err)
{
	struct vstand_summary s;
	enum rs_status st = vstand_compute(db, &s, err);
	if (st != RS_OK)
		return st;
	if (json)
		st = print_json(&s, out, err);
	else
		print_table(&s, out);
	vstand_free(&s);
	return st;
}
