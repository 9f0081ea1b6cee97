/* validate_motor.c: motor + ESC model against the KDE test tables. */
#include "validate_motor.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "csvdb.h"
#include "drive.h"
#include "esc.h"
#include "jsonout.h"
#include "root.h"

void validate_motor_defaults(struct validate_motor_opts *o)
{
	o->i0_exponent = MOTOR_I0_EXPONENT;
	o->r_factor = MOTOR_R_FACTOR;
	o->skip_pi_mismatch = false;
	o->min_torque_Nm = 0;
	esc_of_rating(VALIDATE_MOTOR_ESC_RATING_A, &o->esc);
	o->duty0 = VALIDATE_MOTOR_ESC_DUTY0;
}

void validate_motor_ideal(struct validate_motor_opts *o)
{
	validate_motor_defaults(o);
	o->r_factor = 1;
	o->esc.diode_v = 0;
	o->esc.pwm_g_s = 0;
	o->esc.max_duty = 1;
	o->duty0 = 0;
}

/* Running sums of relative errors. */
struct acc {
	size_t n;
	double c2, c1, p2, p1, rp2, rp1, rt2, rt1, worst;
};

static void acc_add(struct acc *a, double ec, double ep, double erp, double ert)
{
	a->n++;
	a->c2 += ec * ec, a->c1 += ec;
	a->p2 += ep * ep, a->p1 += ep;
	a->rp2 += erp * erp, a->rp1 += erp;
	a->rt2 += ert * ert, a->rt1 += ert;
	if (fabs(ep) > a->worst)
		a->worst = fabs(ep);
}

static void acc_stats(const struct acc *a, struct validate_motor_stats *s)
{
	double n = a->n ? (double)a->n : 1.0;
	s->n = a->n;
	s->current_rms = sqrt(a->c2 / n), s->current_mean = a->c1 / n;
	s->power_rms = sqrt(a->p2 / n), s->power_mean = a->p1 / n;
	s->rpm_power_rms = sqrt(a->rp2 / n), s->rpm_power_mean = a->rp1 / n;
	s->rpm_throttle_rms = sqrt(a->rt2 / n), s->rpm_throttle_mean = a->rt1 / n;
	s->power_worst = a->worst;
}

struct model {
	struct motor m;   /* with the options' I0 rule and resistance factor */
	const struct esc *esc;
	double v, q;
};

/* Supply power at speed omega and the measured torque. */
static double input_power(const struct model *c, double omega)
{
	return drive_power(&c->m, c->esc, c->v, omega, c->q, NULL, NULL, NULL);
}

struct invert {
	const struct model *c;
	double target;
};

static double power_residual(double omega, void *ctx)
{
	const struct invert *iv = ctx;
	return input_power(iv->c, omega) - iv->target;
}

/* Duty needed at omega minus the duty target (rises with omega). */
static double throttle_residual(double omega, void *ctx)
{
	const struct invert *iv = ctx;
	struct drive_op d;
	drive_at_torque(&iv->c->m, iv->c->esc, iv->c->v, omega, iv->c->q, &d);
	return d.duty - iv->target;
}

static double solve(root_fn f, struct invert *iv, double hi)
{
	double x = NAN, f0 = f(0, iv), f1 = f(hi, iv);
	for (int k = 0; k < 20 && f1 < 0; k++)
		f1 = f(hi *= 2, iv);
	if (!(f0 <= 0 && f1 >= 0))
		return NAN;
	if (root_brent(f, iv, 0, hi, f0, f1, 1e-9, 1e-12, 200, &x) != RS_OK)
		return NAN;
	return x;
}

static enum rs_status one_motor(const struct motor *m, const char *data_dir,
				const struct validate_motor_opts *o, struct validate_motor_result *r,
				struct acc *all, struct rs_error *err)
{
	char path[1024];
	enum rs_status st = RS_OK;
	struct acc a = {0};
	snprintf(path, sizeof path, "%s/%s", data_dir, m->test_table);
	struct csvdb *t = csvdb_read(path, err);
	if (!t)
		return err ? err->status : RS_EIO;
	static const char *const names[] = {"p_over_i_v", "throttle_pct", "current_a",
					    "power_w",    "rpm",          "torque_nm"};
	int c[6];
	for (int k = 0; k < 6; k++)
		if ((c[k] = csvdb_col(t, names[k], true, err)) < 0) {
			st = RS_ENOTFOUND;
			goto done;
		}
	int c_note = csvdb_col(t, "note", false, err);
	const double kv = m->kv_rad_per_s_per_V;
	for (size_t i = 0; i < csvdb_rows(t); i++) {
		double v, thr, cur, pw, rpm, q;
		if (csvdb_empty(t, i, c[2]) || csvdb_empty(t, i, c[4]) || csvdb_empty(t, i, c[5]) ||
		    (o->skip_pi_mismatch && strstr(csvdb_str(t, i, c_note), "P/I differs"))) {
			r->skipped++;
			continue;
		}
		if ((st = csvdb_double(t, i, c[0], true, 0.1, 1000, NAN, &v, err)) ||
		    (st = csvdb_double(t, i, c[1], true, 0, 100, NAN, &thr, err)) ||
		    (st = csvdb_double(t, i, c[2], true, 1e-3, 1e4, NAN, &cur, err)) ||
		    (st = csvdb_double(t, i, c[3], true, 1e-3, 1e6, NAN, &pw, err)) ||
		    (st = csvdb_double(t, i, c[4], true, 1, 1e6, NAN, &rpm, err)) ||
		    (st = csvdb_double(t, i, c[5], true, 0, 1e4, NAN, &q, err)))
			goto done;
		if (q < o->min_torque_Nm || q <= 0) {
			r->skipped++;
			continue;
		}
		double omega = rpm * 2.0 * M_PI / 60.0;
		struct model md = {*m, &o->esc, v, q};
		md.m.i0_exponent = o->i0_exponent;
		md.m.r_factor = o->r_factor;
		double p_pred = input_power(&md, omega);
		double i_pred = p_pred / v;
		double dmax = o->esc.max_duty > 0 ? o->esc.max_duty : 1.0;
		double duty = thr > 0 ? o->duty0 + (dmax - o->duty0) * thr / 100.0 : 0;
		struct invert ip = {&md, pw}, it = {&md, duty};
		double w_p = solve(power_residual, &ip, kv * v);
		double w_t = solve(throttle_residual, &it, kv * v);
		/* A row the model cannot reach at all counts as -100 %. */
		acc_add(&a, i_pred / cur - 1, p_pred / pw - 1,
			isfinite(w_p) ? w_p / omega - 1 : -1, isfinite(w_t) ? w_t / omega - 1 : -1);
		acc_add(all, i_pred / cur - 1, p_pred / pw - 1,
			isfinite(w_p) ? w_p / omega - 1 : -1, isfinite(w_t) ? w_t / omega - 1 : -1);
	}
	acc_stats(&a, &r->s);
done:
	csvdb_free(t);
	return st;
}

enum rs_status validate_motor_compute(const struct motor *motors, size_t n, const char *data_dir,
				      const struct validate_motor_opts *opts,
				      struct validate_motor_summary *out, struct rs_error *err)
{
	enum rs_status st = RS_OK;
	struct acc all = {0};
	memset(out, 0, sizeof *out);
	if (opts)
		out->opts = *opts;
	else
		validate_motor_defaults(&out->opts);
	size_t k = 0;
	for (size_t i = 0; i < n; i++)
		k += motors[i].test_table[0] != '\0';
	out->motors = calloc(k ? k : 1, sizeof *out->motors);
	if (!out->motors)
		return rs_error_set(err, RS_ENOMEM, NULL, 0, 0, "out of memory");
	for (size_t i = 0; i < n; i++) {
		const struct motor *m = &motors[i];
		if (!m->test_table[0])
			continue;
		struct validate_motor_result *r = &out->motors[out->nmotors++];
		snprintf(r->id, sizeof r->id, "%s", m->id);
		snprintf(r->model, sizeof r->model, "%s", m->model);
		snprintf(r->table, sizeof r->table, "%s", m->test_table);
		if ((st = one_motor(m, data_dir, &out->opts, r, &all, err)) != RS_OK)
			goto fail;
	}
	acc_stats(&all, &out->overall);
	return RS_OK;
fail:
	validate_motor_free(out);
	return st;
}

void validate_motor_free(struct validate_motor_summary *s)
{
	free(s->motors);
	s->motors = NULL;
	s->nmotors = 0;
}

static cJSON *stats_json(const struct validate_motor_stats *s)
{
	cJSON *o = cJSON_CreateObject();
	if (!o)
		return NULL;
	cJSON_AddNumberToObject(o, "n", (double)s->n);
	cJSON_AddNumberToObject(o, "current_rms", s->current_rms);
	cJSON_AddNumberToObject(o, "current_mean", s->current_mean);
	cJSON_AddNumberToObject(o, "power_rms", s->power_rms);
	cJSON_AddNumberToObject(o, "power_mean", s->power_mean);
	cJSON_AddNumberToObject(o, "power_worst", s->power_worst);
	cJSON_AddNumberToObject(o, "rpm_power_rms", s->rpm_power_rms);
	cJSON_AddNumberToObject(o, "rpm_power_mean", s->rpm_power_mean);
	cJSON_AddNumberToObject(o, "rpm_throttle_rms", s->rpm_throttle_rms);
	cJSON_AddNumberToObject(o, "rpm_throttle_mean", s->rpm_throttle_mean);
	return o;
}

static enum rs_status print_json(const struct validate_motor_summary *s, FILE *out,
				 struct rs_error *err)
{
	enum rs_status st = RS_OK;
	cJSON *root = cJSON_CreateObject(), *ov = NULL, *arr = NULL, *rules = NULL;
	if (!root || !(ov = stats_json(&s->overall)))
		goto oom;
	cJSON_AddItemToObject(root, "overall", ov);
	if (!(arr = cJSON_AddArrayToObject(root, "motors")))
		goto oom;
	for (size_t i = 0; i < s->nmotors; i++) {
		const struct validate_motor_result *r = &s->motors[i];
		cJSON *o = stats_json(&r->s);
		if (!o)
			goto oom;
		cJSON_AddStringToObject(o, "id", r->id);
		cJSON_AddStringToObject(o, "model", r->model);
		cJSON_AddStringToObject(o, "table", r->table);
		cJSON_AddNumberToObject(o, "skipped", (double)r->skipped);
		cJSON_AddItemToArray(arr, o);
	}
	if (!(rules = cJSON_AddObjectToObject(root, "rules")))
		goto oom;
	cJSON_AddNumberToObject(rules, "i0_exponent", s->opts.i0_exponent);
	cJSON_AddNumberToObject(rules, "i0_default_voltage_v", MOTOR_I0_DEFAULT_VOLTAGE_V);
	cJSON_AddNumberToObject(rules, "r_factor", s->opts.r_factor);
	cJSON_AddNumberToObject(rules, "r_esc_ohm", s->opts.esc.r_ohm);
	cJSON_AddNumberToObject(rules, "diode_v", s->opts.esc.diode_v);
	cJSON_AddNumberToObject(rules, "pwm_g_s", s->opts.esc.pwm_g_s);
	cJSON_AddNumberToObject(rules, "esc_duty0", s->opts.duty0);
	cJSON_AddNumberToObject(rules, "min_torque_nm", s->opts.min_torque_Nm);
	cJSON_AddBoolToObject(rules, "skip_pi_mismatch", s->opts.skip_pi_mismatch);
	cJSON_AddStringToObject(rules, "supply_voltage", "p_over_i_v");
	st = rs_json_write_line(out, root, "the JSON report", err);
	goto done;
oom:
	st = rs_error_set(err, RS_ENOMEM, NULL, 0, 0, "out of memory");
done:
	cJSON_Delete(root);
	return st;
}

static void print_row(FILE *out, const char *name, const struct validate_motor_stats *s)
{
	fprintf(out, "%-18s %5zu  %6.1f %6.1f  %6.1f %6.1f %6.1f  %6.1f %6.1f  %6.1f %6.1f\n", name,
		s->n, 100 * s->current_rms, 100 * s->current_mean, 100 * s->power_rms,
		100 * s->power_mean, 100 * s->power_worst, 100 * s->rpm_power_rms,
		100 * s->rpm_power_mean, 100 * s->rpm_throttle_rms, 100 * s->rpm_throttle_mean);
}

static void print_table(const struct validate_motor_summary *s, FILE *out)
{
	fprintf(out,
		"Motor model against the KDE test tables (supply = P/I, I0 ~ omega^%g, "
		"I0 voltage %g V when unknown,\nR = %g Rm, R_esc %.2g ohm, freewheel diodes %g V, "
		"ripple loss G %g S)\n"
		"relative errors in %% (predicted/measured - 1): current and power from measured "
		"rpm and torque;\nrpm(P) at the measured power and torque; rpm(thr) at the duty "
		"%g + %g x the throttle command\n\n",
		s->opts.i0_exponent, MOTOR_I0_DEFAULT_VOLTAGE_V, s->opts.r_factor, s->opts.esc.r_ohm,
		s->opts.esc.diode_v, s->opts.esc.pwm_g_s, s->opts.duty0,
		(s->opts.esc.max_duty > 0 ? s->opts.esc.max_duty : 1.0) - s->opts.duty0);
	fprintf(out, "%-18s %5s  %13s  %20s  %13s  %13s\n", "", "", "current", "power", "rpm(P)",
		"rpm(thr)");
	fprintf(out, "%-18s %5s  %6s %6s  %6s %6s %6s  %6s %6s  %6s %6s\n", "motor", "rows", "rms",
		"mean", "rms", "mean", "worst", "rms", "mean", "rms", "mean");
	for (size_t i = 0; i < s->nmotors; i++)
		print_row(out, s->motors[i].model[0] ? s->motors[i].model : s->motors[i].id,
			  &s->motors[i].s);
	print_row(out, "overall", &s->overall);
}

enum rs_status validate_motor_run(const struct motor *motors, size_t n, const char *data_dir,
				  bool json, FILE *out, struct rs_error *err)
{
	struct validate_motor_summary s;
	enum rs_status st = validate_motor_compute(motors, n, data_dir, NULL, &s, err);
	if (st != RS_OK)
		return st;
	if (json)
		st = print_json(&s, out, err);
	else
		print_table(&s, out);
	validate_motor_free(&s);
	return st;
}
