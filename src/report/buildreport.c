/* buildreport.c: the build report (buildreport.h): collect every analysis
 * of one design, then write HTML, Markdown, SVG plots and their CSV data. */
#define _GNU_SOURCE /* open_memstream */
#include "buildreport.h"

#include <cjson/cJSON.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "jsonout.h"
#include "outdir.h"
#include "plot.h"
#include "point.h"
#include "report.h"
#include "scenario.h"
#include "utf8.h"
#include "validate_motor.h"
#include "validate_prop.h"
#include "validate_stand.h"

#define NTHR 20       /* throttle points, 5 % to 100 % */
#define NPAY 13       /* payload points */
#define NSPEED 13     /* level-flight speeds */
#define NRPM 24       /* propeller curve points */
#define TRACE_MAX 700 /* points of a plotted time series */

/* ---- what is collected ---------------------------------------------------- */

struct trace {
	size_t n;
	double *t, *alt, *roll, *pitch;
	double *rpm[FRAME_MAX_ROTORS];
};

struct rotor_out_run {
	struct scenario scn;
	struct scenario_result res;
	bool ran;                  /* scenario_run returned RS_OK */
	char error[400];           /* when it did not */
	char *csv;                 /* the full time series (sim.h's CSV) */
	size_t csv_len;
	struct trace tr;
};

struct planet_part {
	const struct planet *planet;
	char label[32];            /* "Earth": the id capitalised */
	char key[40];              /* "earth": the id as a file name and XML id ([a-z0-9-], unique) */
	struct point_result pt;
	bool built;
	struct design_build b;
	/* thrust, currents and efficiencies against throttle (static, SOC 50 %) */
	int nthr;
	double thr[NTHR], thrust[NTHR], motor_i[NTHR], bus_i[NTHR], eff_motor[NTHR], fm[NTHR],
		eff_total[NTHR];
	/* flight time and hover power against payload */
	int npay;
	double pay[NPAY], ft_hover[NPAY], ft_mixed[NPAY], hover_w[NPAY];
	/* the level-flight envelope from trims */
	int nspeed;
	double speed[NSPEED], tilt[NSPEED], power[NSPEED];
	char envelope_note[300];
	/* the propeller in this atmosphere, 10-100 % of the full-throttle speed */
	int nrpm;
	double rpm[NRPM], ct[NRPM], cp[NRPM];
	int nout;
	struct rotor_out_run out[FRAME_MAX_ROTORS];
};

struct buildreport {
	struct design d;
	char title[300];
	char note[300];
	char cmdline[8192];
	char data_dir[PATH_MAX];
	int np;
	struct planet_part p[BUILDREPORT_MAX_PLANETS];
	/* the propeller in the UIUC laboratory's air, and its measurements */
	int nlab;
	double lab_rpm[NRPM], lab_ct[NRPM], lab_cp[NRPM];
	struct validate_prop_table meas;
	char meas_error[400];            /* the measurements exist but cannot be read */
	/* accuracy of the models against every shipped measurement */
	bool have_vp, have_prop_row;
	struct validate_prop_summary vp; /* rows freed, counts kept */
	struct validate_prop_row prop_row;
	char vp_error[400], vm_error[400];
	bool have_vm, have_motor_row;
	struct validate_motor_stats vm;
	size_t vm_nmotors;
	struct validate_motor_result motor_row;
	/* the whole drive against the test stands, and the shipped band */
	struct rs_accuracy acc;
	bool have_vs, have_vs_row;
	struct vstand_figures vs, vs_loo;
	size_t vs_rows, vs_tables;
	struct vstand_table vs_row;      /* this motor's table */
	size_t vs_npoints;
	struct vstand_point *vs_points;  /* (b), leave-one-out */
	char vs_motor[64];               /* the id of the motor of each point's table: this one */
	size_t vs_table;                 /* its table index, or (size_t)-1 */
	char vs_error[400];
};


static void linspace(double *x, int n, double a, double b)
{
	for (int i = 0; i < n; i++)
		x[i] = n > 1 ? a + (b - a) * i / (n - 1) : a;
}

/* Thrust, currents and efficiencies at throttles 5..100 %. */
static void collect_throttle(struct planet_part *pp)
{
	const struct design_build *b = &pp->b;
	double area = M_PI * 0.25 * b->d.prop->diameter_m * b->d.prop->diameter_m;
	pp->nthr = NTHR;
	for (int i = 0; i < NTHR; i++) {
		struct rotor_op op;
		struct bus_op bus;
		struct rs_error err;
		double thr = (i + 1.0) / NTHR;
		pp->thr[i] = 100 * thr;
		if (rotor_bus_at_throttle(&b->rotor, b->veh.n, &b->atm, &b->pack, b->v_nom, b->d.avionics_w, thr,
					  0, &op, &bus, &err) != RS_OK) {
			pp->thrust[i] = pp->motor_i[i] = pp->bus_i[i] = NAN;
			pp->eff_motor[i] = pp->fm[i] = pp->eff_total[i] = NAN;
			continue;
		}
		double p_ideal = op.thrust_N > 0 ? pow(op.thrust_N, 1.5) / sqrt(2 * b->atm.rho_kg_per_m3 * area) : 0;
		pp->thrust[i] = op.thrust_N;
		pp->motor_i[i] = op.motor_current_a;
		pp->bus_i[i] = bus.current_a;
		pp->eff_motor[i] = 100 * op.motor_efficiency;
		pp->fm[i] = op.shaft_power_w > 0 ? 100 * p_ideal / op.shaft_power_w : (double)NAN;
		pp->eff_total[i] = bus.power_w > 0 ? 100 * b->veh.n * p_ideal / bus.power_w : (double)NAN;
	}
}

/* Flight times and hover power from payload 0 to the larger of the design's
 * payload and its payload margin at the throttle limit: the point analysis's
 * hover and flight-time integration on the same build with the all-up mass
 * changed by the payload (nothing else in the mass budget depends on it),
 * with the propeller model tabulated in this atmosphere (the flight-time
 * integrations solve the hover at every step; the table agrees with the
 * blade-element model to well under 0.1 %, see proptab.h). */
static enum rs_status collect_payload(struct planet_part *pp, const struct design *d, struct rs_error *err)
{
	const struct design_build *b = &pp->b;
	int n = b->veh.n;
	double top = fmax(d->payload_kg, pp->pt.max_payload_kg);
	if (!(top > 0))
		top = fmax(d->payload_kg, 0.5);
	/* a grid with the design's own payload in it */
	pp->npay = NPAY;
	linspace(pp->pay, NPAY - 1, 0, top);
	pp->pay[NPAY - 1] = d->payload_kg;
	for (int i = NPAY - 1; i > 0 && pp->pay[i] < pp->pay[i - 1]; i--) {
		double t = pp->pay[i];
		pp->pay[i] = pp->pay[i - 1];
		pp->pay[i - 1] = t;
	}
	struct rotor rotor = b->rotor;
	struct prop_model *tab = prop_model_create_table(d->prop, b->pm, &b->atm, 1.1 * pp->pt.max.omega_rad_per_s + 1,
							 1.0, err);
	if (!tab)
		return err ? err->status : RS_ENOMEM;
	rotor.model = tab;
	for (int i = 0; i < NPAY; i++) {
		double mass = pp->pt.mass.total_kg - d->payload_kg + pp->pay[i];
		double t_hover = mass * b->atm.g_mps2 / n, mean_i, t;
		struct rotor_op op;
		struct bus_op bus;
		pp->ft_hover[i] = pp->ft_mixed[i] = pp->hover_w[i] = NAN;
		if (rotor_bus_for_thrust(&rotor, n, &b->atm, &b->pack, b->v_nom, d->avionics_w, t_hover, 0, &op,
					 &bus, NULL) != RS_OK)
			continue;
		pp->hover_w[i] = bus.power_w;
		struct point_load lc = {&rotor, n, &b->atm, &b->pack, d->avionics_w, t_hover, false};
		/* as point does: a hover that cannot be held to the end of the
		 * usable charge counts the time it was held */
		t = NAN;
		battery_flight_time(&b->pack, point_flight_load, &lc, &t, &mean_i);
		pp->ft_hover[i] = isfinite(t) ? t / 60 : (double)NAN;
		lc.mixed = true;
		t = NAN;
		battery_flight_time(&b->pack, point_flight_load, &lc, &t, &mean_i);
		/* 0: the 1.4 x hover thrust of the mixed profile is out of reach */
		pp->ft_mixed[i] = isfinite(t) && t > 0 ? t / 60 : (double)NAN;
	}
	prop_model_free(tab);
	return RS_OK;
}

/* Tilt and electric power of level flight from hover to the maximum speed. */
static void collect_envelope(struct planet_part *pp)
{
	const struct trimset_case *ms = &pp->pt.trims.max_speed;
	pp->nspeed = 0;
	if (!pp->pt.can_hover) {
		snprintf(pp->envelope_note, sizeof pp->envelope_note, "not drawn: the design cannot hover");
		return;
	}
	if (!ms->trim.trimmed || !(ms->trim.speed_mps > 0)) {
		snprintf(pp->envelope_note, sizeof pp->envelope_note,
			 "not drawn: the maximum-speed trim has no solution (%.200s)", ms->trim.reason);
		return;
	}
	pp->nspeed = NSPEED;
	linspace(pp->speed, NSPEED, 0, ms->trim.speed_mps);
	for (int i = 0; i < NSPEED; i++) {
		struct trim_case c;
		struct trim_result r;
		char name[40];
		if (i == NSPEED - 1) {
			pp->tilt[i] = ms->trim.tilt_deg;
			pp->power[i] = ms->trim.electric_power_w;
			continue;
		}
		snprintf(name, sizeof name, i ? "forward:%.6f" : "hover", pp->speed[i]);
		if (trim_case_parse(name, &c, NULL, NULL, NULL) != RS_OK ||
		    trim_solve(&pp->b.tv, &c, &r, NULL) != RS_OK || !r.trimmed) {
			pp->tilt[i] = pp->power[i] = NAN;
			continue;
		}
		pp->tilt[i] = r.tilt_deg;
		pp->power[i] = r.electric_power_w;
	}
}

static void collect_prop(const struct prop_model *pm, const struct atmosphere *atm, double rpm_max, int *n,
			 double *rpm, double *ct, double *cp)
{
	*n = 0;
	if (!(rpm_max > 0))
		return;
	for (int i = 0; i < NRPM; i++) {
		struct prop_point pt;
		double r = rpm_max * (0.1 + 0.9 * i / (NRPM - 1));
		if (prop_eval(pm, atm, r, 0, &pt) != RS_OK)
			continue;
		rpm[*n] = r;
		ct[*n] = pt.ct;
		cp[*n] = pt.cp;
		(*n)++;
	}
}

/* The plotted part of a simulation's CSV: time, altitude, roll, pitch and the
 * rotor speeds, thinned to at most TRACE_MAX rows. */
static enum rs_status trace_parse(const char *csv, int n_rotors, struct trace *tr, struct rs_error *err)
{
	enum { MAXC = 64 };
	int col_t = -1, col_z = -1, col_roll = -1, col_pitch = -1, col_rpm[FRAME_MAX_ROTORS];
	size_t rows = 0;
	memset(tr, 0, sizeof *tr);
	for (int i = 0; i < n_rotors; i++)
		col_rpm[i] = -1;
	const char *nl = strchr(csv, '\n');
	if (!nl)
		return rs_error_set(err, RS_EINVAL, NULL, 0, 0, "simulation time series without a header");
	{
		int c = 0;
		for (const char *s = csv; s < nl; c++) {
			const char *e = memchr(s, ',', (size_t)(nl - s));
			size_t len = (size_t)((e ? e : nl) - s);
			char name[32];
			snprintf(name, sizeof name, "%.*s", (int)(len < 31 ? len : 31), s);
			if (!strcmp(name, "t_s"))
				col_t = c;
			else if (!strcmp(name, "z_m"))
				col_z = c;
			else if (!strcmp(name, "roll_deg"))
				col_roll = c;
			else if (!strcmp(name, "pitch_deg"))
				col_pitch = c;
			else if (!strncmp(name, "rpm_", 4)) {
				int k = atoi(name + 4);
				if (k >= 1 && k <= n_rotors)
					col_rpm[k - 1] = c;
			}
			s = e ? e + 1 : nl;
		}
	}
	if (col_t < 0 || col_z < 0 || col_roll < 0 || col_pitch < 0)
		return rs_error_set(err, RS_EINVAL, NULL, 0, 0, "simulation time series without its columns");
	for (const char *s = nl + 1; *s; s++)
		if (*s == '\n')
			rows++;
	size_t step = rows > TRACE_MAX ? (rows + TRACE_MAX - 1) / TRACE_MAX : 1;
	size_t cap = rows / step + 2;
	tr->t = calloc(cap, sizeof *tr->t);
	tr->alt = calloc(cap, sizeof *tr->alt);
	tr->roll = calloc(cap, sizeof *tr->roll);
	tr->pitch = calloc(cap, sizeof *tr->pitch);
	bool ok = tr->t && tr->alt && tr->roll && tr->pitch;
	for (int i = 0; i < n_rotors && ok; i++)
		ok = (tr->rpm[i] = calloc(cap, sizeof *tr->rpm[i])) != NULL;
	if (!ok)
		return rs_error_set(err, RS_ENOMEM, NULL, 0, 0, "out of memory");
	size_t row = 0;
	for (const char *s = nl + 1; *s; row++) {
		double v[MAXC];
		int c = 0;
		const char *end = strchr(s, '\n');
		if (!end)
			end = s + strlen(s);
		bool last = !*end || !end[1];
		if (row % step == 0 || last) {
			for (const char *q = s; q < end && c < MAXC; c++) {
				char *e;
				v[c] = strtod(q, &e);
				q = e < end && *e == ',' ? e + 1 : end;
			}
			size_t k = tr->n;
			if (k < cap && c > col_t && c > col_z && c > col_roll && c > col_pitch) {
				tr->t[k] = v[col_t];
				tr->alt[k] = v[col_z];
				tr->roll[k] = v[col_roll];
				tr->pitch[k] = v[col_pitch];
				for (int i = 0; i < n_rotors; i++)
					tr->rpm[i][k] = col_rpm[i] >= 0 && col_rpm[i] < c ? v[col_rpm[i]] : (double)NAN;
				tr->n++;
			}
		}
		s = *end ? end + 1 : end;
	}
	return RS_OK;
}

static void trace_free(struct trace *tr)
{
	free(tr->t);
	free(tr->alt);
	free(tr->roll);
	free(tr->pitch);
	for (int i = 0; i < FRAME_MAX_ROTORS; i++)
		free(tr->rpm[i]);
	memset(tr, 0, sizeof *tr);
}

/* Every single rotor failure with the full dynamics (as `sim --scenario
 * rotor-out:N`), the time series kept. */
static enum rs_status collect_rotor_out(struct planet_part *pp, struct rs_error *err)
{
	pp->nout = pp->b.veh.n;
	for (int i = 0; i < pp->nout; i++) {
		struct rotor_out_run *ro = &pp->out[i];
		char name[32];
		snprintf(name, sizeof name, "rotor-out:%d", i + 1);
		if (scenario_parse(name, &ro->scn, err) != RS_OK)
			return err ? err->status : RS_EINVAL;
		FILE *f = open_memstream(&ro->csv, &ro->csv_len);
		if (!f)
			return rs_error_set(err, RS_ENOMEM, NULL, 0, 0, "out of memory");
		struct rs_error e;
		rs_error_clear(&e);
		enum rs_status st = scenario_run(&pp->b, &ro->scn, f, &ro->res, &e);
		if (fclose(f) != 0)
			return rs_error_set(err, RS_ENOMEM, NULL, 0, 0, "out of memory");
		if (st != RS_OK) {
			snprintf(ro->error, sizeof ro->error, "%.390s", e.msg);
			continue;
		}
		ro->ran = true;
		if (ro->csv_len && (st = trace_parse(ro->csv, pp->nout, &ro->tr, err)) != RS_OK)
			return st;
	}
	return RS_OK;
}

static void collect_accuracy(struct buildreport *r, const struct rs_db *db)
{
	size_t n;
	const struct prop *props = rs_db_props(db, &n);
	struct rs_error err;
	rs_error_clear(&err);
	if (validate_prop_compute(props, n, r->data_dir, "bemt", NULL, &r->vp, &err) == RS_OK) {
		r->have_vp = r->vp.n_points > 0;
		for (size_t i = 0; i < r->vp.nrows; i++)
			if (!strcmp(r->vp.rows[i].id, r->d.prop->id) && r->vp.rows[i].n_static) {
				r->prop_row = r->vp.rows[i];
				r->have_prop_row = true;
			}
		validate_prop_summary_free(&r->vp);
	} else {
		snprintf(r->vp_error, sizeof r->vp_error, "%.390s", err.msg);
	}
	const struct motor *motors = rs_db_motors(db, &n);
	struct validate_motor_summary vm;
	rs_error_clear(&err);
	if (validate_motor_compute(motors, n, r->data_dir, NULL, &vm, &err) == RS_OK) {
		r->have_vm = vm.overall.n > 0;
		r->vm = vm.overall;
		r->vm_nmotors = vm.nmotors;
		for (size_t i = 0; i < vm.nmotors; i++)
			if (!strcmp(vm.motors[i].id, r->d.motor->id) && vm.motors[i].s.n) {
				r->motor_row = vm.motors[i];
				r->have_motor_row = true;
			}
		validate_motor_free(&vm);
	} else {
		snprintf(r->vm_error, sizeof r->vm_error, "%.390s", err.msg);
	}
	r->acc = *rs_db_accuracy(db);
	struct vstand_summary vs;
	rs_error_clear(&err);
	r->vs_table = (size_t)-1;
	if (vstand_compute(db, &vs, &err) == RS_OK) {
		r->have_vs = vs.rows > 0;
		r->vs = vs.overall;
		r->vs_loo = vs.overall_loo;
		r->vs_rows = vs.rows;
		r->vs_tables = vs.ntables;
		for (size_t i = 0; i < vs.ntables; i++)
			if (!strcmp(vs.tables[i].motor_id, r->d.motor->id)) {
				r->vs_row = vs.tables[i];
				r->have_vs_row = true;
				r->vs_table = i;
			}
		r->vs_points = vs.points;
		r->vs_npoints = vs.npoints;
		vs.points = NULL;
		vs.npoints = 0;
		vstand_free(&vs);
	} else {
		snprintf(r->vs_error, sizeof r->vs_error, "%.390s", err.msg);
	}
}

static void collect_measured(struct buildreport *r)
{
	char path[PATH_MAX + 512];
	struct rs_error err;
	memset(&r->meas, 0, sizeof r->meas);
	if ((size_t)snprintf(path, sizeof path, "%s/validation/uiuc/%s_static.csv", r->data_dir, r->d.prop->id) >=
	    sizeof path) {
		snprintf(r->meas_error, sizeof r->meas_error, "the path of its measurements is too long");
		return;
	}
	if (access(path, F_OK) != 0)
		return;
	rs_error_clear(&err);
	if (validate_prop_table_read(path, false, &r->meas, &err) != RS_OK) {
		snprintf(r->meas_error, sizeof r->meas_error, "%.390s", err.msg);
		memset(&r->meas, 0, sizeof r->meas);
	}
}

/* The label ("Earth") and the key ("earth": letters, digits and '-' only,
 * unique among the report's planets) of planet i, from its id. */
static void planet_names(struct buildreport *r, int i, const struct planet *pl)
{
	struct planet_part *pp = &r->p[i];
	snprintf(pp->label, sizeof pp->label, "%s", pl->id);
	plot_text_clean(pp->label);
	if (pp->label[0] >= 'a' && pp->label[0] <= 'z')
		pp->label[0] = (char)(pp->label[0] - 'a' + 'A');
	size_t k = 0;
	for (const char *c = pl->id; *c && k < 24; c++, k++) {
		char ch = *c >= 'A' && *c <= 'Z' ? (char)(*c - 'A' + 'a') : *c;
		pp->key[k] = (ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') ? ch : '-';
	}
	pp->key[k] = '\0';
	if (!k)
		snprintf(pp->key, sizeof pp->key, "planet");
	for (int j = 0; j < i; j++)
		if (!strcmp(r->p[j].key, pp->key)) {
			size_t len = strlen(pp->key);
			snprintf(pp->key + len, sizeof pp->key - len, "-%d", i + 1);
			j = -1;
		}
}

enum rs_status buildreport_collect(const struct design *d, const struct planet *const *planets, int np,
				   const struct rs_db *db, const struct buildreport_opts *o,
				   struct buildreport **out, struct rs_error *err)
{
	enum rs_status st = RS_OK;
	*out = NULL;
	if (np < 1 || np > BUILDREPORT_MAX_PLANETS)
		return rs_error_set(err, RS_EINVAL, NULL, 0, 0, "a report takes 1 to %d planets, got %d",
				    BUILDREPORT_MAX_PLANETS, np);
	struct buildreport *r = calloc(1, sizeof *r);
	if (!r)
		return rs_error_set(err, RS_ENOMEM, NULL, 0, 0, "out of memory");
	r->d = *d;
	if (strlen(rs_db_data_dir(db)) >= sizeof r->data_dir) {
		free(r);
		return rs_error_set(err, RS_EINVAL, rs_db_data_dir(db), 0, 0, "the data folder's path is too long");
	}
	snprintf(r->data_dir, sizeof r->data_dir, "%s", rs_db_data_dir(db));
	if (o && o->title)
		snprintf(r->title, sizeof r->title, "%s", o->title);
	else
		snprintf(r->title, sizeof r->title, "%d x %s with %s, %s", d->layout ? d->layout->n : d->rotors,
			 d->motor->model, d->prop->model, d->battery->model);
	if (o && o->note)
		snprintf(r->note, sizeof r->note, "%s", o->note);
	if (o && o->cmdline)
		snprintf(r->cmdline, sizeof r->cmdline, "%s", o->cmdline);
	if ((st = design_same_vehicle(&r->d, planets, np, db, err)) != RS_OK)
		goto done;
	r->np = np;
	for (int i = 0; i < np; i++) {
		struct planet_part *pp = &r->p[i];
		struct design dd = r->d;
		pp->planet = planets[i];
		planet_names(r, i, planets[i]);
		dd.planet = planets[i];
		if ((st = design_build(&dd, db, &pp->b, err)) != RS_OK)
			goto done;
		pp->built = true;
		if ((st = point_analyse_build(&pp->b, &pp->pt, err)) != RS_OK)
			goto done;
		collect_throttle(pp);
		if ((st = collect_payload(pp, &r->d, err)) != RS_OK)
			goto done;
		collect_envelope(pp);
		collect_prop(pp->b.pm, &pp->b.atm, pp->pt.max.rpm, &pp->nrpm, pp->rpm, pp->ct, pp->cp);
		if ((st = collect_rotor_out(pp, err)) != RS_OK)
			goto done;
	}
	collect_measured(r);
	{
		struct atmosphere lab;
		double top = 0;
		validate_prop_lab_atmosphere(&lab);
		for (size_t k = 0; k < r->meas.n; k++)
			top = fmax(top, r->meas.rpm[k]);
		for (int i = 0; i < np; i++)
			top = fmax(top, r->p[i].pt.max.rpm);
		collect_prop(r->p[0].b.pm, &lab, top, &r->nlab, r->lab_rpm, r->lab_ct, r->lab_cp);
	}
	collect_accuracy(r, db);
done:
	if (st != RS_OK) {
		buildreport_free(r);
		return st;
	}
	*out = r;
	return RS_OK;
}

void buildreport_free(struct buildreport *r)
{
	if (!r)
		return;
	for (int i = 0; i < BUILDREPORT_MAX_PLANETS; i++) {
		struct planet_part *pp = &r->p[i];
		for (int k = 0; k < FRAME_MAX_ROTORS; k++) {
			free(pp->out[k].csv);
			trace_free(&pp->out[k].tr);
		}
		if (pp->built)
			design_build_free(&pp->b);
	}
	validate_prop_table_free(&r->meas);
	free(r->vs_points);
	free(r);
}

/* ---- the document: one call writes Markdown and HTML ---------------------- */

struct doc {
	FILE *md, *html;
};

/* The byte length of the valid UTF-8 character at s that is not a control
 * character (tab and newline allowed), or 0. */
static size_t text_char(const unsigned char *s)
{
	if (s[0] < 0x80)
		return (s[0] >= 0x20 && s[0] != 0x7F) || s[0] == '\t' || s[0] == '\n' ? 1 : 0;
	return utf8_char_len(s);
}

/* Text from data files and the command line, escaped for XHTML; a byte that
 * is not valid UTF-8 or a control character becomes U+FFFD. */
static void html_text(FILE *f, const char *s)
{
	for (const unsigned char *p = (const unsigned char *)s; *p;) {
		size_t k = text_char(p);
		if (!k) {
			fputs("\xEF\xBF\xBD", f);
			p++;
			continue;
		}
		switch (*p) {
		case '&': fputs("&amp;", f); break;
		case '<': fputs("&lt;", f); break;
		case '>': fputs("&gt;", f); break;
		case '"': fputs("&quot;", f); break;
		default: fwrite(p, 1, k, f);
		}
		p += k;
	}
}

enum md_mode {
	MD_TEXT, /* running text: inline markup escaped, so that names stay names */
	MD_CELL, /* a table cell: also '|' escaped and newlines as spaces */
	MD_CODE  /* an indented code block: the bytes as they are */
};

static bool is_alnum(unsigned char c)
{
	return (c >= '0' && c <= '9') || (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c >= 0x80;
}

/* The same for Markdown. Text from data files and the command line must not
 * turn into emphasis, links, HTML or entities: \ ` * [ ] < are escaped, a
 * '_' where it could open or close emphasis (not inside a word such as
 * apce_11x5.5), a '&' that could start an entity. A byte that is not valid
 * UTF-8 or a control character becomes U+FFFD (in code too: the file is
 * text). */
static void md_text(FILE *f, const char *s, enum md_mode mode)
{
	const unsigned char *start = (const unsigned char *)s;
	for (const unsigned char *p = start; *p;) {
		size_t k = text_char(p);
		unsigned char c = *p, prev = p > start ? p[-1] : ' ', next = k ? p[k] : 0;
		if (!k)
			fputs("\xEF\xBF\xBD", f);
		else if (mode == MD_CODE && c == '\n')
			fputs("\n    ", f);
		else if (mode == MD_CELL && c == '\n')
			fputc(' ', f);
		else if (mode != MD_CODE &&
			 (strchr("\\`*[]<", c) || (mode == MD_CELL && c == '|') ||
			  (c == '_' && !(is_alnum(prev) && is_alnum(next))) ||
			  (c == '&' && (is_alnum(next) || next == '#'))))
			fprintf(f, "\\%c", c);
		else
			fwrite(p, 1, k, f);
		p += k ? k : 1;
	}
}

static void vfmt(char *buf, size_t n, const char *fmt, va_list ap)
{
	vsnprintf(buf, n, fmt, ap);
}

static void doc_h(struct doc *d, int level, const char *id, const char *fmt, ...)
	__attribute__((format(printf, 4, 5)));
static void doc_h(struct doc *d, int level, const char *id, const char *fmt, ...)
{
	char buf[512];
	va_list ap;
	va_start(ap, fmt);
	vfmt(buf, sizeof buf, fmt, ap);
	va_end(ap);
	fprintf(d->md, "\n%.*s ", level, "######");
	md_text(d->md, buf, MD_TEXT);
	fputs("\n\n", d->md);
	fprintf(d->html, "<h%d id=\"%s\">", level, id);
	html_text(d->html, buf);
	fprintf(d->html, "</h%d>\n", level);
}

static void doc_p(struct doc *d, const char *cls, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static void doc_p(struct doc *d, const char *cls, const char *fmt, ...)
{
	char buf[4096];
	va_list ap;
	va_start(ap, fmt);
	vfmt(buf, sizeof buf, fmt, ap);
	va_end(ap);
	if (cls && !strcmp(cls, "alert"))
		fputs("> **", d->md);
	md_text(d->md, buf, MD_TEXT);
	if (cls && !strcmp(cls, "alert"))
		fputs("**", d->md);
	fputs("\n\n", d->md);
	if (cls)
		fprintf(d->html, "<p class=\"%s\">", cls);
	else
		fputs("<p>", d->html);
	html_text(d->html, buf);
	fputs("</p>\n", d->html);
}

static void doc_list(struct doc *d, bool open)
{
	fputs(open ? "<ul>\n" : "</ul>\n", d->html);
	if (!open)
		fputc('\n', d->md);
}

static void doc_item(struct doc *d, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void doc_item(struct doc *d, const char *fmt, ...)
{
	char buf[4096];
	va_list ap;
	va_start(ap, fmt);
	vfmt(buf, sizeof buf, fmt, ap);
	va_end(ap);
	fputs("- ", d->md);
	md_text(d->md, buf, MD_TEXT);
	fputc('\n', d->md);
	fputs("<li>", d->html);
	html_text(d->html, buf);
	fputs("</li>\n", d->html);
}

/* align: one letter per column, 'l' or 'r'. */
static void doc_table(struct doc *d, const char *cls, const char *align, const char *const *head)
{
	int n = (int)strlen(align);
	fputc('|', d->md);
	for (int i = 0; i < n; i++) {
		fputc(' ', d->md);
		md_text(d->md, head[i], MD_CELL);
		fputs(" |", d->md);
	}
	fputs("\n|", d->md);
	for (int i = 0; i < n; i++)
		fputs(align[i] == 'r' ? "---:|" : "---|", d->md);
	fputc('\n', d->md);
	fprintf(d->html, "<table class=\"%s\">\n<thead><tr>", cls ? cls : "data");
	for (int i = 0; i < n; i++) {
		fprintf(d->html, "<th class=\"%s\">", align[i] == 'r' ? "r" : "l");
		html_text(d->html, head[i]);
		fputs("</th>", d->html);
	}
	fputs("</tr></thead>\n<tbody>\n", d->html);
}

/* A table row; where hrefs (may be NULL) gives a target, the cell's text
 * links to it. */
static void doc_row_links(struct doc *d, const char *align, const char *const *cells, const char *const *hrefs)
{
	int n = (int)strlen(align);
	fputc('|', d->md);
	fputs("<tr>", d->html);
	for (int i = 0; i < n; i++) {
		const char *href = hrefs ? hrefs[i] : NULL;
		fputs(href ? " [" : " ", d->md);
		md_text(d->md, cells[i], MD_CELL);
		if (href) {
			fputs("](", d->md);
			md_text(d->md, href, MD_CELL);
			fputc(')', d->md);
		}
		fputs(" |", d->md);
		fprintf(d->html, "<td class=\"%s\">", align[i] == 'r' ? "r" : "l");
		if (href) {
			fputs("<a href=\"", d->html);
			html_text(d->html, href);
			fputs("\">", d->html);
		}
		html_text(d->html, cells[i]);
		fputs(href ? "</a></td>" : "</td>", d->html);
	}
	fputc('\n', d->md);
	fputs("</tr>\n", d->html);
}

static void doc_row(struct doc *d, const char *align, const char *const *cells)
{
	doc_row_links(d, align, cells, NULL);
}

static void doc_table_end(struct doc *d)
{
	fputc('\n', d->md);
	fputs("</tbody>\n</table>\n", d->html);
}

static void doc_figure(struct doc *d, const char *base, const char *caption)
{
	fputs("![", d->md);
	md_text(d->md, caption, MD_CELL);
	fprintf(d->md, "](plots/%s.svg)\n\n*", base);
	md_text(d->md, caption, MD_CELL);
	fprintf(d->md, "* (data: [data/%s.csv](data/%s.csv))\n\n", base, base);
	fprintf(d->html, "<figure><img src=\"plots/%s.svg\" alt=\"", base);
	html_text(d->html, caption);
	fputs("\"/><figcaption>", d->html);
	html_text(d->html, caption);
	fprintf(d->html, " (data: <a href=\"data/%s.csv\">%s.csv</a>)</figcaption></figure>\n", base, base);
}

/* text has nothing that the report must show as U+FFFD. */
static bool shown_exactly(const char *text)
{
	for (const unsigned char *p = (const unsigned char *)text; *p;) {
		size_t k = text_char(p);
		if (!k)
			return false;
		p += k;
	}
	return true;
}

/* A command: as code, with a note when it cannot be shown byte for byte. */
static void doc_code(struct doc *d, const char *text)
{
	if (!shown_exactly(text))
		doc_p(d, "note", "The command holds bytes that are not printable UTF-8 text; they are shown as U+FFFD "
				 "below, so the line does not reproduce the report as it stands.");
	fputs("    ", d->md);
	md_text(d->md, text, MD_CODE);
	fputs("\n\n", d->md);
	fputs("<pre>", d->html);
	html_text(d->html, text);
	fputs("</pre>\n", d->html);
}

/* ---- plots ------------------------------------------------------------------ */

static struct plot_series series(const char *label, const double *x, const double *y, size_t n,
				 enum plot_style style, int color)
{
	struct plot_series s = {label, x, y, n, style, color};
	return s;
}

struct out_dir {
	char path[PATH_MAX];
};

static enum rs_status write_chart(const struct out_dir *o, const char *base, const struct plot_chart *c,
				  struct rs_error *err)
{
	char svg[PATH_MAX + 160], csv[PATH_MAX + 160];
	snprintf(svg, sizeof svg, "%s/plots/%s.svg", o->path, base);
	snprintf(csv, sizeof csv, "%s/data/%s.csv", o->path, base);
	return plot_chart_write(c, svg, csv, err);
}

static enum rs_status plot_mass(const struct buildreport *r, const struct out_dir *o, struct rs_error *err)
{
	const struct mass_budget *m = &r->p[0].pt.mass;
	const char *labels[] = {"battery", "payload", "motors", "frame", "ESCs", "avionics", "propellers", "wiring"};
	double v[] = {m->battery_kg, m->payload_kg, m->motors_kg, m->frame_kg, m->escs_kg, m->avionics_kg,
		      m->props_kg, m->wiring_kg};
	/* largest first */
	for (int i = 0; i < 8; i++)
		for (int k = i + 1; k < 8; k++)
			if (v[k] > v[i]) {
				double t = v[i];
				const char *l = labels[i];
				v[i] = v[k];
				labels[i] = labels[k];
				v[k] = t;
				labels[k] = l;
			}
	char svg[PATH_MAX + 64], csv[PATH_MAX + 64], title[128];
	snprintf(svg, sizeof svg, "%s/plots/mass-budget.svg", o->path);
	snprintf(csv, sizeof csv, "%s/data/mass-budget.csv", o->path);
	snprintf(title, sizeof title, "Mass budget: all-up mass %.3f kg", m->total_kg);
	return plot_bars_write(title, "mass (kg)", labels, v, 8, "%.3f kg", svg, csv, err);
}

static enum rs_status plot_throttle(const struct planet_part *pp, const struct out_dir *o, const char *base,
				    struct rs_error *err)
{
	struct plot_chart c;
	static double hover_x[2] = {5, 100};
	double hover_y[2];
	plot_chart_init(&c);
	char title[160];
	snprintf(title, sizeof title, "Thrust, current and efficiency against throttle (%s)",
		 pp->label);
	c.title = title;
	c.xlabel = "throttle (%)";
	c.npanels = 3;
	hover_y[0] = hover_y[1] = pp->pt.weight_N / pp->b.veh.n;
	struct plot_panel *p = &c.panel[0];
	p->ylabel = "thrust per rotor (N)";
	p->series[p->nseries++] = series("thrust", pp->thr, pp->thrust, (size_t)pp->nthr, PLOT_LINE, 0);
	p->series[p->nseries++] = series("weight / rotors", hover_x, hover_y, 2, PLOT_DASHED, 7);
	p = &c.panel[1];
	p->ylabel = "current (A)";
	p->series[p->nseries++] = series("motor", pp->thr, pp->motor_i, (size_t)pp->nthr, PLOT_LINE, 0);
	p->series[p->nseries++] = series("battery (all rotors)", pp->thr, pp->bus_i, (size_t)pp->nthr, PLOT_LINE, 1);
	p = &c.panel[2];
	p->ylabel = "efficiency (%)";
	p->ymin = 0;
	p->series[p->nseries++] = series("motor", pp->thr, pp->eff_motor, (size_t)pp->nthr, PLOT_LINE, 0);
	p->series[p->nseries++] = series("prop figure of merit", pp->thr, pp->fm, (size_t)pp->nthr, PLOT_LINE, 2);
	p->series[p->nseries++] = series("overall (ideal / electric)", pp->thr, pp->eff_total, (size_t)pp->nthr,
					 PLOT_DASHED, 1);
	return write_chart(o, base, &c, err);
}

static enum rs_status plot_prop(const struct buildreport *r, const struct out_dir *o, struct rs_error *err)
{
	struct plot_chart c;
	char title[200], labels[BUILDREPORT_MAX_PLANETS][80];
	plot_chart_init(&c);
	snprintf(title, sizeof title, "%s: static CT and CP", r->d.prop->model);
	plot_text_clean(title);
	c.title = title;
	c.xlabel = "speed (rpm)";
	c.npanels = 2;
	c.panel[0].ylabel = "CT (thrust / rho n^2 D^4)";
	c.panel[1].ylabel = "CP (power / rho n^3 D^5)";
	for (int k = 0; k < 2; k++) {
		struct plot_panel *p = &c.panel[k];
		p->series[p->nseries++] = series("model, UIUC laboratory air", r->lab_rpm, k ? r->lab_cp : r->lab_ct,
						 (size_t)r->nlab, PLOT_LINE, 0);
		if (r->meas.n)
			p->series[p->nseries++] = series("measured (UIUC)", r->meas.rpm, k ? r->meas.cp : r->meas.ct,
							 r->meas.n, PLOT_MARKERS, 1);
		for (int i = 0; i < r->np && p->nseries < PLOT_MAX_SERIES; i++) {
			const struct planet_part *pp = &r->p[i];
			snprintf(labels[i], sizeof labels[i], "model, %s", pp->label);
			p->series[p->nseries++] = series(labels[i], pp->rpm, k ? pp->cp : pp->ct, (size_t)pp->nrpm,
							 PLOT_DASHED, 2 + i);
		}
	}
	return write_chart(o, "propeller", &c, err);
}

static enum rs_status plot_payload(const struct buildreport *r, const struct planet_part *pp,
				   const struct out_dir *o, const char *base, struct rs_error *err)
{
	struct plot_chart c;
	char title[160];
	double px = r->d.payload_kg, py = pp->pt.can_hover ? pp->pt.flight_time_hover_s / 60 : (double)NAN;
	plot_chart_init(&c);
	snprintf(title, sizeof title, "Flight time against payload (%s)", pp->label);
	c.title = title;
	c.xlabel = "payload (kg)";
	c.npanels = 1;
	struct plot_panel *p = &c.panel[0];
	p->ylabel = "flight time (min)";
	p->ymin = 0;
	p->series[p->nseries++] = series("hover", pp->pay, pp->ft_hover, (size_t)pp->npay, PLOT_LINE, 0);
	p->series[p->nseries++] = series("mixed flight", pp->pay, pp->ft_mixed, (size_t)pp->npay, PLOT_DASHED, 1);
	p->series[p->nseries++] = series("this design", &px, &py, 1, PLOT_MARKERS, 7);
	return write_chart(o, base, &c, err);
}

static enum rs_status plot_envelope(const struct planet_part *pp, const struct out_dir *o, const char *base,
				    struct rs_error *err)
{
	struct plot_chart c;
	char title[160];
	plot_chart_init(&c);
	snprintf(title, sizeof title, "Level flight up to the maximum speed (%s)",
		 pp->label);
	c.title = title;
	c.xlabel = "airspeed (m/s)";
	c.npanels = 2;
	c.panel[0].ylabel = "tilt (deg)";
	c.panel[0].ymin = 0;
	c.panel[0].series[c.panel[0].nseries++] = series("tilt", pp->speed, pp->tilt, (size_t)pp->nspeed, PLOT_LINE, 0);
	c.panel[1].ylabel = "electric power (W)";
	c.panel[1].series[c.panel[1].nseries++] =
		series("electric power", pp->speed, pp->power, (size_t)pp->nspeed, PLOT_LINE, 1);
	return write_chart(o, base, &c, err);
}

static enum rs_status plot_rotor_out(const struct planet_part *pp, const struct rotor_out_run *ro,
				     const struct out_dir *o, const char *base, struct rs_error *err)
{
	struct plot_chart c;
	char title[200], labels[FRAME_MAX_ROTORS][24];
	const struct trace *t = &ro->tr;
	plot_chart_init(&c);
	snprintf(title, sizeof title, "Rotor %d fails at %.1f s (%s)", ro->scn.rotor, ro->scn.t_fail_s, pp->label);
	c.title = title;
	c.xlabel = "time (s)";
	c.npanels = 3;
	c.height_px = 900;
	c.panel[0].ylabel = "altitude (m)";
	c.panel[0].series[c.panel[0].nseries++] = series("altitude", t->t, t->alt, t->n, PLOT_LINE, 0);
	c.panel[1].ylabel = "attitude (deg)";
	c.panel[1].series[c.panel[1].nseries++] = series("roll", t->t, t->roll, t->n, PLOT_LINE, 0);
	c.panel[1].series[c.panel[1].nseries++] = series("pitch", t->t, t->pitch, t->n, PLOT_LINE, 1);
	c.panel[2].ylabel = "rotor speed (rpm)";
	for (int i = 0; i < pp->nout && i < PLOT_MAX_SERIES; i++) {
		snprintf(labels[i], sizeof labels[i], "rotor %d", i + 1);
		c.panel[2].series[c.panel[2].nseries++] =
			series(labels[i], t->t, t->rpm[i], t->n, i + 1 == ro->scn.rotor ? PLOT_DASHED : PLOT_LINE,
			       i % PLOT_MAX_SERIES);
	}
	return write_chart(o, base, &c, err);
}

/* The stand comparison: (b) of validate stand, supply power at the measured
 * thrust, predicted (leave-one-out) against measured, with the diagonal;
 * below, the relative error. This motor's rows apart. */
static enum rs_status plot_stand(const struct buildreport *r, const struct out_dir *o, struct rs_error *err)
{
	size_t n = r->vs_npoints, na = 0, nb = 0;
	double *buf = calloc(6 * (n ? n : 1), sizeof *buf);
	if (!buf)
		return rs_error_set(err, RS_ENOMEM, NULL, 0, 0, "out of memory");
	double *xa = buf, *ya = buf + n, *ea = buf + 2 * n, *xb = buf + 3 * n, *yb = buf + 4 * n, *eb = buf + 5 * n;
	double top = 0;
	for (size_t i = 0; i < n; i++) {
		const struct vstand_point *p = &r->vs_points[i];
		bool mine = p->table == r->vs_table;
		double *x = mine ? xb : xa, *y = mine ? yb : ya, *e = mine ? eb : ea;
		size_t *k = mine ? &nb : &na;
		x[*k] = p->measured_w;
		y[*k] = p->predicted_w;
		e[*k] = 100 * (p->predicted_w / p->measured_w - 1);
		(*k)++;
		top = fmax(top, fmax(p->measured_w, p->predicted_w));
	}
	double dx[2] = {0, top}, zero[2] = {0, 0};
	char mine[96];
	snprintf(mine, sizeof mine, "this motor (%s)", r->d.motor->id);
	plot_text_clean(mine);
	struct plot_chart c;
	plot_chart_init(&c);
	c.title = "Drive model against test stands: power at the measured thrust";
	c.xlabel = "measured supply power (W)";
	c.xmin = 0;
	c.xmax = top;
	c.height_px = 720;
	c.npanels = 2;
	c.panel[0].ylabel = "predicted supply power (W)";
	c.panel[0].ymin = 0;
	c.panel[0].ymax = top;
	c.panel[0].series[c.panel[0].nseries++] = series("other motors (left out of the fit)", xa, ya, na, PLOT_MARKERS, 8);
	if (nb)
		c.panel[0].series[c.panel[0].nseries++] = series(mine, xb, yb, nb, PLOT_MARKERS, 1);
	c.panel[0].series[c.panel[0].nseries++] = series("predicted = measured", dx, dx, 2, PLOT_DASHED, 0);
	c.panel[1].ylabel = "predicted / measured - 1 (%)";
	c.panel[1].series[c.panel[1].nseries++] = series(NULL, xa, ea, na, PLOT_MARKERS, 8);
	if (nb)
		c.panel[1].series[c.panel[1].nseries++] = series(NULL, xb, eb, nb, PLOT_MARKERS, 1);
	c.panel[1].series[c.panel[1].nseries++] = series(NULL, dx, zero, 2, PLOT_DASHED, 0);
	enum rs_status st = write_chart(o, "stand-power", &c, err);
	free(buf);
	return st;
}

static enum rs_status plot_compare(const struct buildreport *r, const struct out_dir *o, struct rs_error *err)
{
	struct plot_chart c;
	char labels[BUILDREPORT_MAX_PLANETS][64];
	plot_chart_init(&c);
	c.title = "Hover electric power against payload";
	c.xlabel = "payload (kg)";
	c.npanels = 1;
	c.panel[0].ylabel = "hover electric power (W)";
	c.panel[0].ymin = 0;
	for (int i = 0; i < r->np; i++) {
		snprintf(labels[i], sizeof labels[i], "%s", r->p[i].label);
		c.panel[0].series[c.panel[0].nseries++] =
			series(labels[i], r->p[i].pay, r->p[i].hover_w, (size_t)r->p[i].npay, PLOT_LINE, i);
	}
	return write_chart(o, "compare-hover-power", &c, err);
}

static enum rs_status write_text_file(const char *path, const char *data, size_t len, struct rs_error *err)
{
	FILE *f = fopen(path, "w");
	if (!f)
		return rs_error_set(err, RS_EIO, path, 0, 0, "cannot write: %s", strerror(errno));
	size_t w = fwrite(data, 1, len, f);
	if (fclose(f) != 0 || w != len)
		return rs_error_set(err, RS_EIO, path, 0, 0, "cannot write: %s", strerror(errno));
	return RS_OK;
}

/* ---- the sections ------------------------------------------------------------ */

static const char *planet_key(const struct planet_part *pp)
{
	return pp->key;
}

static void section_card(struct doc *d, const struct buildreport *r)
{
	const char *head[1 + BUILDREPORT_MAX_PLANETS + 2];
	char align[BUILDREPORT_MAX_PLANETS + 4];
	char cells[BUILDREPORT_MAX_PLANETS + 3][160];
	const char *cp[BUILDREPORT_MAX_PLANETS + 3];
	int nc = r->np + 3;
	char band_power[80] = "", band_time[80] = "", band_thrust[80] = "";
	head[0] = "quantity";
	head[1] = "unit";
	for (int i = 0; i < r->np; i++)
		head[2 + i] = r->p[i].label;
	head[2 + r->np] = "measured accuracy";
	memset(align, 0, sizeof align);
	align[0] = 'l';
	align[1] = 'l';
	for (int i = 0; i < r->np; i++)
		align[2 + i] = 'r';
	align[2 + r->np] = 'l';
	if (r->acc.known) {
		accuracy_band(r->acc.power_mean, r->acc.power_rms, band_power, sizeof band_power);
		/* flight time scales as 1 / power: -e / (1 + e) */
		accuracy_band(-r->acc.power_mean / (1 + r->acc.power_mean),
			      r->acc.power_rms / (1 + r->acc.power_mean), band_time, sizeof band_time);
		accuracy_band(r->acc.thrust_mean, r->acc.thrust_rms, band_thrust, sizeof band_thrust);
	}
	for (int i = 0; i < nc; i++)
		cp[i] = cells[i];
	doc_h(d, 2, "summary", "Summary");
	for (int i = 0; i < r->np; i++)
		if (!r->p[i].pt.can_hover)
			doc_p(d, "alert", "%s: %s.", r->p[i].label, r->p[i].pt.hover_reason);
	doc_table(d, "card", align, head);
#define CARDA(label, unit, fmt, expr, band)                                                \
	do {                                                                               \
		snprintf(cells[0], sizeof cells[0], "%s", label);                          \
		snprintf(cells[1], sizeof cells[1], "%s", unit);                           \
		for (int i_ = 0; i_ < r->np; i_++) {                                       \
			const struct planet_part *pp = &r->p[i_];                          \
			(void)pp;                                                          \
			report_number(cells[2 + i_], sizeof cells[2 + i_], fmt, (expr));             \
		}                                                                          \
		snprintf(cells[2 + r->np], sizeof cells[2 + r->np], "%s", band);          \
		doc_row(d, align, cp);                                                     \
	} while (0)
#define CARD(label, unit, fmt, expr) CARDA(label, unit, fmt, expr, "")
#define HOV(x) (pp->pt.can_hover ? (x) : (double)NAN)
#define TRIMV(tc, field) ((tc).trim.trimmed ? (tc).trim.field : (double)NAN)
	CARD("all-up mass", "kg", "%.3f", pp->pt.mass.total_kg);
	CARD("thrust-to-weight", "", "%.2f", pp->pt.thrust_to_weight);
	CARD("hover throttle", "%", "%.1f", HOV(100 * pp->pt.hover.throttle));
	CARD("hover speed", "rpm", "%.0f", HOV(pp->pt.hover.rpm));
	CARDA("hover electric power (all)", "W", "%.1f", HOV(pp->pt.hover_bus.power_w), band_power);
	CARDA("hover battery current", "A", "%.2f", HOV(pp->pt.hover_bus.current_a), band_power);
	CARDA("full-throttle thrust per rotor", "N", "%.3f", pp->pt.max.thrust_N, band_thrust);
	CARD("full-throttle battery current", "A", "%.2f", pp->pt.max_bus.current_a);
	CARD("full-throttle electric power", "W", "%.1f", pp->pt.max_bus.power_w);
	CARDA("flight time, hover", "min", "%.1f", pp->pt.flight_time_hover_s / 60, band_time);
	CARDA("flight time, mixed", "min", "%.1f", pp->pt.flight_time_mixed_s / 60, band_time);
	CARD("maximum tilt (static)", "deg", "%.1f", TRIMV(pp->pt.trims.max_tilt, tilt_deg));
	CARD("maximum climb rate", "m/s", "%.2f", TRIMV(pp->pt.trims.max_climb, climb_mps));
	CARD("maximum level speed", "m/s", "%.2f", TRIMV(pp->pt.trims.max_speed, speed_mps));
#undef CARD
#undef CARDA
	int nmax = 0;
	for (int i = 0; i < r->np; i++)
		if (r->p[i].nout > nmax)
			nmax = r->p[i].nout;
	for (int k = 0; k < nmax; k++) {
		snprintf(cells[0], sizeof cells[0], "rotor %d out (simulated)", k + 1);
		snprintf(cells[1], sizeof cells[1], "%s", "");
		for (int i = 0; i < r->np; i++) {
			const struct rotor_out_run *ro = &r->p[i].out[k];
			snprintf(cells[2 + i], sizeof cells[2 + i], "%s",
				 k >= r->p[i].nout ? "-" : ro->ran ? ro->res.verdict : "simulation failed");
		}
		cells[2 + r->np][0] = '\0';
		doc_row(d, align, cp);
	}
	doc_table_end(d);
	doc_p(d, "small",
	      "Hover and full-throttle figures at 50 %% charge on the sagging bus (rotorsizer point); "
	      "maximum tilt, climb and speed from the NLopt trims (rotorsizer trim --case max-tilt,max-climb,max-speed); "
	      "rotor-out verdicts from closed-loop 6-DOF simulations of each single failure at %.0f s from hover "
	      "(rotorsizer sim --scenario rotor-out:N). Mixed flight: 60 %% of the time hovering, 30 %% at 1.4 x "
	      "and 10 %% at 0.6 x hover thrust.",
	      SCENARIO_FAIL_TIME_S);
	for (int i = 0; i < r->np; i++) {
		const struct trimset_case *mt = &r->p[i].pt.trims.max_tilt;
		if (mt->trim.trimmed && mt->trim.tilt_deg > TRIM_TILT_BOUND_DEG - 0.01)
			doc_p(d, "small",
			      "%s: the maximum tilt is the trims' bound of %.0f deg, not the vehicle's limit: "
			      "at that tilt thrust is left over.",
			      r->p[i].label, TRIM_TILT_BOUND_DEG);
	}
}

static void bom_row(struct doc *d, const char *item, const char *part, int qty, double total_kg,
		    const char *source)
{
	char q[16], unit[32], tot[32];
	const char *cells[6] = {item, part, q, unit, tot, source};
	snprintf(q, sizeof q, "%d", qty);
	report_number(unit, sizeof unit, "%.1f", qty > 0 ? 1000 * total_kg / qty : (double)NAN);
	report_number(tot, sizeof tot, "%.1f", 1000 * total_kg);
	doc_row(d, "llrrrl", cells);
}

static void section_bom(struct doc *d, const struct buildreport *r)
{
	const struct point_result *pt = &r->p[0].pt;
	const struct design *de = &r->d;
	int n = r->p[0].b.veh.n;
	char part[512], src[700];
	static const char *const head[] = {"item", "part", "qty", "each (g)", "total (g)", "source"};
	doc_h(d, 2, "bom", "Bill of materials");
	doc_table(d, "data", "llrrrl", head);
	snprintf(part, sizeof part, "%s %s (%s), Kv %.0f rpm/V, %.3f ohm", de->motor->manufacturer, de->motor->model,
		 de->motor->id, de->motor->kv_rad_per_s_per_V * 60 / (2 * M_PI), de->motor->rm_ohm);
	bom_row(d, "motor", part, n, pt->mass.motors_kg, de->motor->source);
	snprintf(part, sizeof part, "%s %s (%s), %.1f x %.1f in, %d blades", de->prop->manufacturer, de->prop->model,
		 de->prop->id, de->prop->diameter_m / 0.0254, de->prop->pitch_m / 0.0254, de->prop->blades);
	snprintf(src, sizeof src, "%s%s", de->prop->source,
		 pt->mass.props_estimated ? "; mass estimated from the diameter (rule in doc/components.md)" : "");
	bom_row(d, "propeller", part, n, pt->mass.props_kg, src);
	double imax = 0;
	int at = 0;
	for (int i = 0; i < r->np; i++)
		if (r->p[i].pt.max.motor_current_a > imax) {
			imax = r->p[i].pt.max.motor_current_a;
			at = i;
		}
	if (isfinite(de->motor->max_current_a))
		snprintf(part, sizeof part, "ESC, %.0f A continuous (full throttle at 50 %% charge draws up to %.1f A per motor, on %s; "
			 "the motor is rated %.1f A)", pt->esc.max_current_a, imax, r->p[at].label,
			 de->motor->max_current_a);
	else
		snprintf(part, sizeof part, "ESC, %.0f A continuous (full throttle at 50 %% charge draws up to %.1f A per motor, on %s)",
			 pt->esc.max_current_a, imax, r->p[at].label);
	bom_row(d, "ESC", part, n, pt->mass.escs_kg,
		"rating: the next standard size above the full-throttle current on a full pack on any planet, capped at "
		"the motor's rating; mass from the rating (doc/components.md)");
	snprintf(part, sizeof part, "%s %s (%s), %dS%dP, %.0f mAh, %.0f C", de->battery->manufacturer,
		 de->battery->model, de->battery->id, pt->pack.ns, pt->pack.np, 1000 * de->battery->capacity_Ah,
		 de->battery->c_cont);
	bom_row(d, "battery", part, pt->pack.np, pt->mass.battery_kg, de->battery->source);
	snprintf(part, sizeof part, "%s, arms %.3f m", r->p[0].b.layout.description, pt->mass.arm_length_m);
	bom_row(d, "frame", part, 1, pt->mass.frame_kg,
		pt->mass.frame_estimated ? "estimated: a line through the DJI F450/F550 frame masses (data/frames.md)"
					 : "given");
	bom_row(d, "avionics", "flight controller, GPS, receiver", 1, pt->mass.avionics_kg, "allowance (design.h)");
	bom_row(d, "wiring", "wires and connectors", 1, pt->mass.wiring_kg,
		"allowance: 5 % of motors, ESCs and battery");
	bom_row(d, "payload", "", 1, pt->mass.payload_kg, "mission");
	bom_row(d, "total", "all-up mass", 1, pt->mass.total_kg, "");
	doc_table_end(d);
}

_Static_assert(BUILDREPORT_MAX_PLANETS <= REPORT_MAX_PLANETS, "the point tables hold every planet of a report");

static void section_point_tables(struct doc *d, const struct buildreport *r)
{
	struct point_result res[REPORT_MAX_PLANETS];
	struct report_table tb[REPORT_MAX_TABLES];
	const char *head[2 + REPORT_MAX_PLANETS];
	char align[3 + REPORT_MAX_PLANETS], cells[2 + REPORT_MAX_PLANETS][64];
	const char *cp[2 + REPORT_MAX_PLANETS];
	for (int i = 0; i < r->np; i++)
		res[i] = r->p[i].pt;
	struct report_point rp = {&r->d, res, r->np, NULL, NULL, NULL};
	memset(tb, 0, sizeof tb);
	int nt = report_point_tables(&rp, tb);
	memset(align, 0, sizeof align);
	align[0] = align[1] = 'l';
	head[0] = "quantity";
	head[1] = "unit";
	for (int i = 0; i < r->np; i++) {
		align[2 + i] = 'r';
		head[2 + i] = r->p[i].label;
	}
	for (int i = 0; i < 2 + r->np; i++)
		cp[i] = cells[i];
	doc_h(d, 2, "figures", "Figures in detail");
	for (int k = 0; k < nt; k++) {
		char id[16];
		snprintf(id, sizeof id, "table-%d", k + 1);
		doc_h(d, 3, id, "%s", tb[k].title);
		doc_table(d, "data", align, head);
		for (int j = 0; j < tb[k].n; j++) {
			snprintf(cells[0], sizeof cells[0], "%s", tb[k].rows[j].label);
			snprintf(cells[1], sizeof cells[1], "%s", tb[k].rows[j].unit);
			for (int i = 0; i < r->np; i++)
				report_cell(cells[2 + i], sizeof cells[2 + i], &tb[k].rows[j], i);
			doc_row(d, align, cp);
		}
		doc_table_end(d);
	}
}

static enum rs_status section_planet(struct doc *d, const struct buildreport *r, const struct planet_part *pp,
				     const struct out_dir *o, struct rs_error *err)
{
	enum rs_status st;
	char base[96], id[64], cap[1024];
	const char *key = planet_key(pp);
	snprintf(id, sizeof id, "planet-%s", key);
	doc_h(d, 2, id, "%s", pp->label);
	doc_p(d, NULL, "%s at %.0f m: %.1f K, %.0f Pa, air density %.4g kg/m3, speed of sound %.1f m/s, gravity %.3f m/s2; weight %.2f N.",
	      pp->planet->name, r->d.altitude_m, pp->pt.atm.T_K, pp->pt.atm.p_Pa, pp->pt.atm.rho_kg_per_m3, pp->pt.atm.a_mps,
	      pp->pt.atm.g_mps2, pp->pt.weight_N);
	if (!pp->pt.can_hover)
		doc_p(d, "alert", "%s.", pp->pt.hover_reason);

	snprintf(id, sizeof id, "%s-throttle", key);
	doc_h(d, 3, id, "Thrust, current and efficiency against throttle");
	snprintf(base, sizeof base, "%s-throttle", key);
	if ((st = plot_throttle(pp, o, base, err)) != RS_OK)
		return st;
	snprintf(cap, sizeof cap, "Static operating points of one rotor on the sagging bus (%s, 50 %% charge); "
		 "the dashed line in the thrust panel is the thrust each rotor gives in hover.", pp->label);
	doc_figure(d, base, cap);

	snprintf(id, sizeof id, "%s-payload", key);
	doc_h(d, 3, id, "Flight time against payload");
	snprintf(base, sizeof base, "%s-payload", key);
	if ((st = plot_payload(r, pp, o, base, err)) != RS_OK)
		return st;
	bool gaps = false, mixed_gaps = false;
	for (int i = 0; i < pp->npay; i++) {
		gaps |= !isfinite(pp->hover_w[i]);
		mixed_gaps |= isfinite(pp->ft_hover[i]) && !isfinite(pp->ft_mixed[i]);
	}
	snprintf(cap, sizeof cap, "Flight time to %.0f %% of the charge, hovering and in mixed flight, for payloads "
		 "from 0 to %.3f kg (%s)%s%s", 100 * r->d.usable_fraction, pp->pay[pp->npay - 1], pp->label,
		 gaps ? "; where the curves stop, the design cannot hover with that payload" : "",
		 mixed_gaps ? "; the mixed-flight curve stops where its 1.4 x hover thrust is out of reach." : ".");
	doc_figure(d, base, cap);

	snprintf(id, sizeof id, "%s-envelope", key);
	doc_h(d, 3, id, "Tilt and speed envelope");
	if (pp->nspeed) {
		snprintf(base, sizeof base, "%s-envelope", key);
		if ((st = plot_envelope(pp, o, base, err)) != RS_OK)
			return st;
		char tilt[32], climb[32];
		report_number(tilt, sizeof tilt, "%.1f", TRIMV(pp->pt.trims.max_tilt, tilt_deg));
		report_number(climb, sizeof climb, "%.2f", TRIMV(pp->pt.trims.max_climb, climb_mps));
		snprintf(cap, sizeof cap, "Level-flight trims from hover to the maximum level speed %.2f m/s at %.1f deg "
			 "(%s). Static maximum tilt holding altitude at zero airspeed: %s deg; maximum climb rate %s m/s.",
			 pp->pt.trims.max_speed.trim.speed_mps, pp->pt.trims.max_speed.trim.tilt_deg, pp->label,
			 tilt, climb);
		if (pp->pt.trims.max_speed.trim.tilt_deg > TRIM_TILT_BOUND_DEG - 0.01) {
			size_t len = strlen(cap);
			snprintf(cap + len, sizeof cap - len,
				 " The trims bound the tilt at %.0f deg: here the speed is that bound's, thrust is left over.",
				 TRIM_TILT_BOUND_DEG);
		}
		doc_figure(d, base, cap);
	} else {
		doc_p(d, "note", "%s.", pp->envelope_note);
	}

	snprintf(id, sizeof id, "%s-rotor-out", key);
	doc_h(d, 3, id, "Rotor failures (6-DOF simulation, closed loop)");
	{
		static const char *const head[] = {"rotor", "verdict", "altitude loss (m)", "peak tilt error (deg)",
						   "final yaw rate (deg/s)", "ground contact after failure (s)"};
		doc_table(d, "data", "rlrrrr", head);
		for (int k = 0; k < pp->nout; k++) {
			const struct rotor_out_run *ro = &pp->out[k];
			char c0[8], c2[32], c3[32], c4[32], c5[32];
			const char *cells[6] = {c0, ro->ran ? ro->res.verdict : "simulation failed", c2, c3, c4, c5};
			snprintf(c0, sizeof c0, "%d", k + 1);
			const struct scenario_metrics *m = &ro->res.m;
			bool v = ro->ran && strcmp(ro->res.verdict, "cannot hover") != 0;
			report_number(c2, sizeof c2, "%.3f", v ? m->altitude_loss_m : (double)NAN);
			report_number(c3, sizeof c3, "%.1f", v ? m->peak_attitude_error_deg : (double)NAN);
			report_number(c4, sizeof c4, "%.1f", v ? m->final_yaw_rate_dps : (double)NAN);
			report_number(c5, sizeof c5, "%.2f", v ? m->time_to_ground_s - ro->scn.t_fail_s : (double)NAN);
			doc_row(d, "rlrrrr", cells);
		}
		doc_table_end(d);
	}
	for (int k = 0; k < pp->nout; k++) {
		const struct rotor_out_run *ro = &pp->out[k];
		char csvpath[PATH_MAX + 160];
		if (!ro->ran) {
			doc_p(d, "note", "Rotor %d: the simulation failed: %s", k + 1, ro->error);
			continue;
		}
		if (ro->tr.n < 2) {
			doc_p(d, "note", "Rotor %d: %s (%s); no time series to draw.", k + 1, ro->res.verdict, ro->res.detail);
			continue;
		}
		snprintf(base, sizeof base, "%s-rotor-out-%d", key, k + 1);
		if ((st = plot_rotor_out(pp, ro, o, base, err)) != RS_OK)
			return st;
		snprintf(csvpath, sizeof csvpath, "%s/data/%s-sim.csv", o->path, base);
		if ((st = write_text_file(csvpath, ro->csv, ro->csv_len, err)) != RS_OK)
			return st;
		const char *detail = strstr(ro->res.detail, ": ");
		snprintf(cap, sizeof cap, "Rotor %d fails at %.1f s (%s, closed loop): %s; %s.", k + 1, ro->scn.t_fail_s,
			 pp->label, ro->res.verdict, detail ? detail + 2 : ro->res.detail);
		doc_figure(d, base, cap);
		fprintf(d->md, "Full time series: [data/%s-sim.csv](data/%s-sim.csv)\n\n", base, base);
		fprintf(d->html, "<p class=\"small\">Full time series: <a href=\"data/%s-sim.csv\">%s-sim.csv</a></p>\n",
			base, base);
	}
	return RS_OK;
}

static enum rs_status section_compare(struct doc *d, const struct buildreport *r, const struct out_dir *o,
				      struct rs_error *err)
{
	if (r->np < 2)
		return RS_OK;
	const struct planet_part *a = &r->p[0];
	char title[200];
	int len = snprintf(title, sizeof title, "%s", a->label);
	for (int i = 1; i < r->np && len < (int)sizeof title - 40; i++)
		len += snprintf(title + len, sizeof title - (size_t)len, " vs %s", r->p[i].label);
	doc_h(d, 2, "compare", "%s", title);
	doc_p(d, NULL, "The same vehicle (the same parts and ESC ratings) on each planet.");
	doc_list(d, true);
	for (int i = 1; i < r->np; i++) {
		const struct planet_part *b = &r->p[i];
		if (!a->pt.can_hover || !b->pt.can_hover) {
			doc_item(d, "%s / %s: no hover ratio (%s cannot hover).", a->label, b->label,
				 a->pt.can_hover ? b->label : a->label);
			continue;
		}
		double pa = a->b.veh.n * a->pt.hover.shaft_power_w, pb = b->b.veh.n * b->pt.hover.shaft_power_w;
		doc_item(d, "Hover shaft power, %s / %s: %.1f (momentum theory for the same discs: %.1f; the difference is the "
			    "propeller's figure of merit, %.3f on %s and %.3f on %s).",
			 a->label, b->label, pa / pb, report_momentum_power_ratio(&a->pt, &b->pt),
			 a->pt.hover_figure_of_merit, a->label, b->pt.hover_figure_of_merit, b->label);
		doc_item(d, "Hover electric power: %.1f W on %s, %.1f W on %s; hover speed %.0f and %.0f rpm; flight time "
			    "%.1f and %.1f min.",
			 a->pt.hover_bus.power_w, a->label, b->pt.hover_bus.power_w, b->label,
			 a->pt.hover.rpm, b->pt.hover.rpm, a->pt.flight_time_hover_s / 60, b->pt.flight_time_hover_s / 60);
		doc_item(d, "Thrust-to-weight %.2f on %s and %.2f on %s; full-throttle tip Mach %.3f and %.3f (speed of "
			    "sound %.1f and %.1f m/s).",
			 a->pt.thrust_to_weight, a->label, b->pt.thrust_to_weight, b->label,
			 a->pt.max.tip_mach, b->pt.max.tip_mach, a->pt.atm.a_mps, b->pt.atm.a_mps);
	}
	doc_list(d, false);
	enum rs_status st = plot_compare(r, o, err);
	if (st != RS_OK)
		return st;
	doc_figure(d, "compare-hover-power", "Hover electric power against payload on each planet (the same vehicle).");
	return RS_OK;
}

static void section_warnings(struct doc *d, const struct buildreport *r)
{
	int total = 0;
	doc_h(d, 2, "warnings", "Warnings");
	doc_list(d, true);
	for (int i = 0; i < r->np; i++)
		for (int k = 0; k < r->p[i].pt.nwarnings; k++, total++)
			doc_item(d, "%s: %s", r->p[i].label, r->p[i].pt.warnings[k]);
	if (!total)
		doc_item(d, "none");
	doc_list(d, false);
}

static void section_models(struct doc *d, const struct buildreport *r)
{
	doc_h(d, 2, "models", "Models, data and their measured accuracy");
	doc_list(d, true);
	doc_item(d, "Propeller: blade-element momentum theory (Prandtl tip and hub loss, Reynolds number and Mach number per "
		    "station, airfoil polars extrapolated past stall by Viterna's method; doc/prop-model.md). "
		    "Geometry: %s.",
		 r->d.prop->geometry[0] ? "measured (UIUC)" : "generated from diameter, pitch and blade count");
	if (r->have_vp)
		doc_item(d, "Propeller model against the UIUC measurements of %zu propellers (%zu static points), no "
			    "per-propeller tuning: static RMS error CT %.1f %%, CP %.1f %% (commercial propellers: CT %.1f %%, "
			    "CP %.1f %%); advance ratio up to %.1f: CT %.1f %%, CP %.1f %%.",
			 r->vp.n_props, r->vp.n_points, 100 * r->vp.ct_rms, 100 * r->vp.cp_rms, 100 * r->vp.commercial_ct_rms,
			 100 * r->vp.commercial_cp_rms, VALIDATE_PROP_J_MAX, 100 * r->vp.advance_ct_rms,
			 100 * r->vp.advance_cp_rms);
	else if (r->vp_error[0])
		doc_item(d, "The propeller model's accuracy could not be computed: %s", r->vp_error);
	else
		doc_item(d, "No UIUC measurement is shipped with this propeller database: the propeller model's accuracy "
			    "is not known here.");
	if (r->have_prop_row)
		doc_item(d, "This propeller (%s) against its own UIUC static data, %zu points: CT RMS %.1f %% (mean %+.1f %%), "
			    "CP RMS %.1f %% (mean %+.1f %%).",
			 r->prop_row.id, r->prop_row.n_static, 100 * r->prop_row.ct_rms, 100 * r->prop_row.ct_mean,
			 100 * r->prop_row.cp_rms, 100 * r->prop_row.cp_mean);
	else if (r->meas_error[0])
		doc_item(d, "The measurements of this propeller could not be read: %s", r->meas_error);
	else
		doc_item(d, "No measurement of this propeller is shipped: its accuracy is that of the model overall.");
	doc_item(d, "Motor and ESC: Kv, winding resistance in operation (%.2f x the catalogue figure), no-load current "
		    "growing with the square root of speed; the ESC as a resistance, freewheeling through the MOSFET body "
		    "diodes (%.1f V) and PWM ripple losses (G %.3f S); the constants are global, fitted on the maker test "
		    "stands (doc/components.md).",
		 MOTOR_R_FACTOR, ESC_DIODE_V, ESC_PWM_G_S);
	if (r->have_vs) {
		doc_item(d, "The whole drive (propeller, motor and ESC, from the database entries alone) against %zu rows of "
			    "%zu maker test tables, leave-one-out (each motor's table left out of the fit of the constants, "
			    "each propeller out of its family's): supply power at the measured thrust RMS %.1f %% (mean "
			    "%+.1f %%); thrust at full throttle RMS %.1f %% (mean %+.1f %%); thrust at the measured throttle "
			    "RMS %.1f %%; the propeller alone at the measured rpm: thrust RMS %.1f %% (mean %+.1f %%), torque "
			    "RMS %.1f %%; motor and ESC alone: supply current RMS %.1f %% (mean %+.1f %%).",
			 r->vs_rows, r->vs_tables, 100 * r->vs_loo.power_at_thrust.rms, 100 * r->vs_loo.power_at_thrust.mean,
			 100 * r->vs_loo.thrust_at_full_throttle.rms, 100 * r->vs_loo.thrust_at_full_throttle.mean,
			 100 * r->vs_loo.thrust_at_throttle.rms, 100 * r->vs_loo.prop_thrust.rms,
			 100 * r->vs_loo.prop_thrust.mean, 100 * r->vs_loo.prop_torque.rms,
			 100 * r->vs_loo.motor_current.rms, 100 * r->vs_loo.motor_current.mean);
		if (r->vs_loo.unreachable)
			doc_item(d, "%zu stand rows ask for more thrust than the model reaches at their supply voltage and are "
				    "left out of the power figure.",
				 r->vs_loo.unreachable);
	} else if (r->vs_error[0]) {
		doc_item(d, "The drive's accuracy against the test stands could not be computed: %s", r->vs_error);
	} else {
		doc_item(d, "No maker test table is shipped with this database: the drive's accuracy is not known here.");
	}
	if (r->have_vs_row)
		doc_item(d, "This motor (%s) on its own table, %zu rows, leave-one-out: supply power at the measured thrust "
			    "RMS %.1f %% (mean %+.1f %%), motor and ESC supply current RMS %.1f %% (mean %+.1f %%).",
			 r->vs_row.motor_id, r->vs_row.loo.motor_current.n, 100 * r->vs_row.loo.power_at_thrust.rms,
			 100 * r->vs_row.loo.power_at_thrust.mean, 100 * r->vs_row.loo.motor_current.rms,
			 100 * r->vs_row.loo.motor_current.mean);
	else
		doc_item(d, "No maker test table of this motor is shipped: its accuracy is that of the drive model overall.");
	if (r->acc.known)
		doc_item(d, "The accuracy column of the summary is the shipped band (%s).", r->acc.source);
	else
		doc_item(d, "This data folder ships no accuracy band (%s): the summary claims none.", ACCURACY_FILE);
	doc_item(d, "Battery: LiPo open-circuit voltage against charge, internal resistance from the datasheet or the cell "
		    "rule, the discharge integrated to the usable fraction (%.0f %%).",
		 100 * r->d.usable_fraction);
	doc_item(d, "Trims: NLopt SLSQP (COBYLA fallback) with analytic gradients, residuals below 1e-8 N and N m; "
		    "control margins by the available control authority index (Du et al. 2015).");
	doc_item(d, "Dynamics: rigid-body 6-DOF with rotor, ESC and battery states, integrated by SUNDIALS CVODE (Adams); "
		    "a cascaded flight controller at 250 Hz with reallocation after a failure (doc/dynamics.md).");
	for (int i = 0; i < r->np; i++)
		doc_item(d, "%s atmosphere: %s", r->p[i].label, r->p[i].planet->source);
	doc_list(d, false);
}

static const char css[] =
	"body{font-family:'DejaVu Sans',Helvetica,Arial,sans-serif;color:#222;background:#fff;max-width:1100px;"
	"margin:2em auto;padding:0 1em;line-height:1.45}"
	"h1{font-size:1.7em;margin-bottom:.2em}h2{border-bottom:2px solid #0072B2;padding-bottom:.2em;margin-top:2em}"
	"h3{margin-top:1.6em;color:#333}"
	"table{border-collapse:collapse;margin:1em 0;font-size:.92em}"
	"th,td{border:1px solid #ccc;padding:.3em .6em;vertical-align:top}th{background:#f0f4f8}"
	"td.r,th.r{text-align:right;font-variant-numeric:tabular-nums}"
	"table.card{font-size:1em;border:2px solid #0072B2}table.card th{background:#dcebf7}"
	"figure{margin:1.2em 0}figure img{max-width:100%;height:auto;border:1px solid #ddd}"
	"figcaption{font-size:.9em;color:#444;margin-top:.3em}"
	"p.alert{background:#fde8e0;border-left:5px solid #D55E00;padding:.6em .8em;font-weight:bold}"
	"p.note{background:#f4f4f4;border-left:5px solid #999;padding:.5em .8em}"
	"p.small{font-size:.88em;color:#444}pre{background:#f6f6f6;padding:.7em;overflow-x:auto;white-space:pre-wrap}"
	"nav ul{columns:2;font-size:.95em}";

static void html_open(FILE *f, const char *title)
{
	fputs("<!DOCTYPE html>\n<html xmlns=\"http://www.w3.org/1999/xhtml\" lang=\"en\">\n<head>\n"
	      "<meta charset=\"utf-8\"/>\n<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"/>\n<title>",
	      f);
	html_text(f, title);
	fprintf(f, "</title>\n<style>%s</style>\n</head>\n<body>\n", css);
}

static void html_close(FILE *f)
{
	fputs("</body>\n</html>\n", f);
}

/* Open dir/report.md and dir/index.html and write their headings. */
static enum rs_status doc_open(struct doc *d, const char *dir, const char *title, struct rs_error *err)
{
	char path[PATH_MAX + 32];
	snprintf(path, sizeof path, "%s/report.md", dir);
	if (!(d->md = fopen(path, "w")))
		return rs_error_set(err, RS_EIO, path, 0, 0, "cannot write: %s", strerror(errno));
	snprintf(path, sizeof path, "%s/index.html", dir);
	if (!(d->html = fopen(path, "w")))
		return rs_error_set(err, RS_EIO, path, 0, 0, "cannot write: %s", strerror(errno));
	html_open(d->html, title);
	fputs("# ", d->md);
	md_text(d->md, title, MD_TEXT);
	fputs("\n", d->md);
	fputs("<h1 id=\"top\">", d->html);
	html_text(d->html, title);
	fputs("</h1>\n", d->html);
	return RS_OK;
}

/* Close both (the HTML closed first); st, or the first write error. */
static enum rs_status doc_close(struct doc *d, const char *dir, enum rs_status st, struct rs_error *err)
{
	if (d->html && st == RS_OK)
		html_close(d->html);
	if (d->md && (ferror(d->md) | (fclose(d->md) != 0)) && st == RS_OK)
		st = rs_error_set(err, RS_EIO, dir, 0, 0, "cannot write report.md: %s", strerror(errno));
	if (d->html && (ferror(d->html) | (fclose(d->html) != 0)) && st == RS_OK)
		st = rs_error_set(err, RS_EIO, dir, 0, 0, "cannot write index.html: %s", strerror(errno));
	d->md = d->html = NULL;
	return st;
}

static void design_line(char *buf, size_t n, const struct buildreport *r)
{
	const struct design *d = &r->d;
	snprintf(buf, n, "%s frame, %d x %s %s, propeller %s %s (%.1f x %.1f in), battery %s %s as %dS%dP, payload %.3f kg",
		 r->p[0].b.layout.id, r->p[0].b.veh.n, d->motor->manufacturer, d->motor->model, d->prop->manufacturer,
		 d->prop->model, d->prop->diameter_m / 0.0254, d->prop->pitch_m / 0.0254, d->battery->manufacturer,
		 d->battery->model, r->p[0].pt.pack.ns, r->p[0].pt.pack.np, d->payload_kg);
}

static enum rs_status write_card_json(const struct buildreport *r, const char *dir, struct rs_error *err)
{
	cJSON *root = cJSON_CreateObject(), *arr = root ? cJSON_AddArrayToObject(root, "planets") : NULL;
	enum rs_status st = RS_OK;
	char path[PATH_MAX + 32], *text = NULL;
	for (int i = 0; i < r->np && arr; i++) {
		const struct planet_part *pp = &r->p[i];
		cJSON *j = cJSON_CreateObject();
		if (!j || !cJSON_AddItemToArray(arr, j)) {
			cJSON_Delete(j);
			arr = NULL;
			break;
		}
		cJSON_AddStringToObject(j, "planet", pp->planet->id);
		cJSON_AddBoolToObject(j, "can_hover", pp->pt.can_hover);
		rs_json_num(j, "auw_kg", pp->pt.mass.total_kg);
		rs_json_num(j, "thrust_to_weight", pp->pt.thrust_to_weight);
		cJSON *h = cJSON_AddObjectToObject(j, "hover");
		rs_json_num(h, "throttle", HOV(pp->pt.hover.throttle));
		rs_json_num(h, "rpm", HOV(pp->pt.hover.rpm));
		rs_json_num(h, "electric_power_w", HOV(pp->pt.hover_bus.power_w));
		rs_json_num(h, "battery_current_a", HOV(pp->pt.hover_bus.current_a));
		cJSON *m = cJSON_AddObjectToObject(j, "max");
		rs_json_num(m, "thrust_n", pp->pt.max.thrust_N);
		rs_json_num(m, "battery_current_a", pp->pt.max_bus.current_a);
		rs_json_num(m, "electric_power_w", pp->pt.max_bus.power_w);
		rs_json_num(j, "flight_time_hover_min", pp->pt.flight_time_hover_s / 60);
		rs_json_num(j, "flight_time_mixed_min", pp->pt.flight_time_mixed_s / 60);
		rs_json_num(j, "max_tilt_deg", TRIMV(pp->pt.trims.max_tilt, tilt_deg));
		rs_json_num(j, "climb_rate_mps", TRIMV(pp->pt.trims.max_climb, climb_mps));
		rs_json_num(j, "max_speed_mps", TRIMV(pp->pt.trims.max_speed, speed_mps));
		cJSON *ro = cJSON_AddArrayToObject(j, "rotor_out");
		for (int k = 0; k < pp->nout; k++) {
			cJSON *o = cJSON_CreateObject();
			cJSON_AddNumberToObject(o, "rotor", k + 1);
			cJSON_AddStringToObject(o, "verdict", pp->out[k].ran ? pp->out[k].res.verdict : "simulation failed");
			rs_json_num(o, "altitude_loss_m",
				    pp->out[k].ran && strcmp(pp->out[k].res.verdict, "cannot hover") != 0
					    ? pp->out[k].res.m.altitude_loss_m
					    : (double)NAN);
			cJSON_AddItemToArray(ro, o);
		}
	}
	if (arr && r->acc.known) {
		cJSON *a = cJSON_AddObjectToObject(root, "accuracy");
		if (a) {
			rs_json_num(a, "power_rms", r->acc.power_rms);
			rs_json_num(a, "power_mean", r->acc.power_mean);
			rs_json_num(a, "full_throttle_thrust_rms", r->acc.thrust_rms);
			rs_json_num(a, "full_throttle_thrust_mean", r->acc.thrust_mean);
			cJSON_AddStringToObject(a, "source", r->acc.source);
		}
	}
	snprintf(path, sizeof path, "%s/card.json", dir);
	text = arr ? cJSON_Print(root) : NULL;
	if (!text)
		st = rs_error_set(err, RS_ENOMEM, NULL, 0, 0, "out of memory");
	else
		st = write_text_file(path, text, strlen(text), err);
	cJSON_free(text);
	cJSON_Delete(root);
	return st;
}

static enum rs_status mkdir_in(const char *dir, const char *sub, struct rs_error *err)
{
	char path[PATH_MAX + 32];
	snprintf(path, sizeof path, "%s/%s", dir, sub);
	if (mkdir(path, 0777) != 0 && errno != EEXIST)
		return rs_error_set(err, RS_EIO, path, 0, 0, "cannot create folder: %s", strerror(errno));
	return RS_OK;
}

/* One report into the existing folder dir. */
static enum rs_status write_one(const struct buildreport *r, const char *dir, struct rs_error *err)
{
	enum rs_status st;
	struct out_dir o;
	struct doc d = {NULL, NULL};
	char line[1024];
	snprintf(o.path, sizeof o.path, "%s", dir);
	if ((st = mkdir_in(dir, "plots", err)) || (st = mkdir_in(dir, "data", err)))
		return st;
	if ((st = doc_open(&d, dir, r->title, err)) != RS_OK)
		goto done;
	if (r->note[0])
		doc_p(&d, "small", "%s", r->note);
	design_line(line, sizeof line, r);
	char where[256] = "";
	for (int i = 0; i < r->np; i++)
		snprintf(where + strlen(where), sizeof where - strlen(where), "%s%s",
			 i == 0 ? "" : i == r->np - 1 ? " and " : ", ", r->p[i].label);
	doc_p(&d, NULL, "%s. Evaluated on %s.", line, where);
	fputs("<nav><ul><li><a href=\"#summary\">Summary</a></li><li><a href=\"#bom\">Bill of materials</a></li>"
	      "<li><a href=\"#mass\">Mass budget</a></li><li><a href=\"#propeller\">Propeller</a></li>",
	      d.html);
	for (int i = 0; i < r->np; i++) {
		fprintf(d.html, "<li><a href=\"#planet-%s\">", planet_key(&r->p[i]));
		html_text(d.html, r->p[i].label);
		fputs("</a></li>", d.html);
	}
	if (r->np > 1)
		fputs("<li><a href=\"#compare\">Comparison</a></li>", d.html);
	fputs("<li><a href=\"#warnings\">Warnings</a></li><li><a href=\"#models\">Models and accuracy</a></li>"
	      "<li><a href=\"#figures\">Figures in detail</a></li><li><a href=\"#reproduce\">Reproduce</a></li></ul></nav>\n",
	      d.html);
	section_card(&d, r);
	section_bom(&d, r);
	doc_h(&d, 2, "mass", "Mass budget");
	if ((st = plot_mass(r, &o, err)) != RS_OK)
		goto done;
	doc_figure(&d, "mass-budget", "Mass budget by component, largest first.");
	doc_h(&d, 2, "propeller", "Propeller");
	if ((st = plot_prop(r, &o, err)) != RS_OK)
		goto done;
	doc_figure(&d, "propeller",
		   r->meas.n ? "Static CT and CP against rpm: the model in the UIUC laboratory's air against the UIUC "
			       "measurements of this propeller, and the model in each planet's atmosphere (10-100 % of "
			       "the full-throttle speed)."
			     : "Static CT and CP against rpm: the model in the UIUC laboratory's air and in each planet's "
			       "atmosphere (no measurement of this propeller is shipped).");
	if (r->meas_error[0])
		doc_p(&d, "note", "The UIUC measurements of this propeller could not be read: %s", r->meas_error);
	for (int i = 0; i < r->np; i++)
		if ((st = section_planet(&d, r, &r->p[i], &o, err)) != RS_OK)
			goto done;
	if ((st = section_compare(&d, r, &o, err)) != RS_OK)
		goto done;
	section_warnings(&d, r);
	section_models(&d, r);
	if (r->have_vs && r->vs_npoints) {
		if ((st = plot_stand(r, &o, err)) != RS_OK)
			goto done;
		doc_figure(&d, "stand-power",
			   "The whole drive against the maker test stands: the supply power the model needs for each "
			   "row's measured thrust at the row's supply voltage, against the measured power; each "
			   "prediction made with the constants fitted without that row's motor table and propeller "
			   "(leave-one-out). The dashed line is a perfect prediction.");
	}
	section_point_tables(&d, r);
	doc_h(&d, 2, "reproduce", "Reproduce");
	if (r->cmdline[0]) {
		doc_p(&d, NULL, "This report was made by:");
		doc_code(&d, r->cmdline);
	} else {
		doc_p(&d, "note", "The command that made this report was not recorded (made through the library, or too "
				  "long a command line).");
	}
	doc_p(&d, "small", "rotorsizer; every number above is computed from the shipped data, none is typed in.");
	if ((st = write_card_json(r, dir, err)) != RS_OK)
		goto done;
done:
	return doc_close(&d, dir, st, err);
}

/* The ranking page of several builds. */
static enum rs_status write_index(const struct buildreport *const *r, int n, const char *dir, const char *cmdline,
				  struct rs_error *err)
{
	enum rs_status st = RS_OK;
	struct doc d = {NULL, NULL};
	static const char *const head[] = {"rank", "frame", "motor", "propeller", "battery", "all-up mass (kg)",
					   "flight time, hover (min)", "thrust-to-weight", "rotor out", "report"};
	if ((st = doc_open(&d, dir, "The best builds", err)) != RS_OK)
		goto done;
	doc_p(&d, NULL, "%d builds, in the order of the results file; each has its full report.", n);
	doc_table(&d, "data", "rllllrrrll", head);
	for (int k = 0; k < n; k++) {
		const struct buildreport *b = r[k];
		const struct planet_part *pp = &b->p[0];
		char rank[16], auw[32], ft[32], tw[32], ro[96], link[64], name[32];
		int ok = 0, noyaw = 0;
		for (int i = 0; i < pp->nout; i++) {
			ok += pp->out[i].ran && !strcmp(pp->out[i].res.verdict, "recovers");
			noyaw += pp->out[i].ran && !strcmp(pp->out[i].res.verdict, "recovers, yaw given up");
		}
		snprintf(rank, sizeof rank, "%d", k + 1);
		report_number(auw, sizeof auw, "%.3f", pp->pt.mass.total_kg);
		report_number(ft, sizeof ft, "%.1f", pp->pt.flight_time_hover_s / 60);
		report_number(tw, sizeof tw, "%.2f", pp->pt.thrust_to_weight);
		if (noyaw)
			snprintf(ro, sizeof ro, "%d of %d recover, %d more giving up yaw (%s)", ok, pp->nout, noyaw,
				 pp->label);
		else
			snprintf(ro, sizeof ro, "%d of %d recover (%s)", ok, pp->nout, pp->label);
		snprintf(link, sizeof link, "build-%d/index.html", k + 1);
		snprintf(name, sizeof name, "build %d", k + 1);
		const char *cells[] = {rank, pp->b.layout.id, b->d.motor->id, b->d.prop->id, b->d.battery->id, auw, ft, tw, ro,
				       name};
		const char *hrefs[] = {NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, link};
		doc_row_links(&d, "rllllrrrll", cells, hrefs);
	}
	doc_table_end(&d);
	if (cmdline) {
		doc_h(&d, 2, "reproduce", "Reproduce");
		doc_code(&d, cmdline);
	}
done:
	return doc_close(&d, dir, st, err);
}

enum rs_status buildreport_write(const struct buildreport *const *r, int n, const char *dir, const char *cmdline,
				 struct rs_error *err)
{
	struct outdir od;
	enum rs_status st;
	if (n < 1)
		return rs_error_set(err, RS_EINVAL, NULL, 0, 0, "no build to report");
	if ((st = outdir_begin(&od, dir, err)) != RS_OK)
		return st;
	if (n == 1) {
		st = write_one(r[0], od.tmp, err);
	} else {
		st = write_index(r, n, od.tmp, cmdline, err);
		for (int k = 0; k < n && st == RS_OK; k++) {
			char sub[PATH_MAX + 48];
			snprintf(sub, sizeof sub, "%s/build-%d", od.tmp, k + 1);
			if (mkdir(sub, 0777) != 0)
				st = rs_error_set(err, RS_EIO, sub, 0, 0, "cannot create folder: %s", strerror(errno));
			else
				st = write_one(r[k], sub, err);
		}
	}
	if (st != RS_OK) {
		outdir_abort(&od);
		return st;
	}
	return outdir_commit(&od, err);
}
