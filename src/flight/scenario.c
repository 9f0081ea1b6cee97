/* scenario.c: closed-loop flights with metrics and verdicts. */
#include "scenario.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "ctrl.h"
#include "trim.h"

#define DEG (M_PI / 180.0)
#define RECOVER_TILT_DEG 5.0
#define RECOVER_VZ_MPS 0.3
#define OUTPUT_PERIOD_S 0.01

/* v, or 0 when |v| < half: what would print as "-0.0" prints as "0.0" */
static double unsigned_zero(double v, double half)
{
	return fabs(v) < half ? 0.0 : v;
}

enum rs_status scenario_parse(const char *s, struct scenario *c, struct rs_error *err)
{
	memset(c, 0, sizeof *c);
	snprintf(c->name, sizeof c->name, "%s", s);
	c->t_fail_s = SCENARIO_FAIL_TIME_S;
	char tail;
	double a, b;
	int k;
	if (strcmp(s, "hover") == 0) {
		c->kind = SCN_HOVER;
	} else if (strcmp(s, "climb") == 0) {
		c->kind = SCN_CLIMB;
	} else if (sscanf(s, "tilt:%lf%c", &a, &tail) == 1 && a > 0 && a <= 85) {
		c->kind = SCN_TILT;
		c->value = a;
	} else if (sscanf(s, "forward:%lf%c", &a, &tail) == 1 && a > 0 && a < 200) {
		c->kind = SCN_FORWARD;
		c->value = a;
	} else if (sscanf(s, "rotor-out:%d@%lf%c", &k, &b, &tail) == 2 && k >= 1 && k <= FRAME_MAX_ROTORS &&
		   b >= 0 && b < 1000) {
		c->kind = SCN_ROTOR_OUT;
		c->rotor = k;
		c->t_fail_s = b;
	} else if (sscanf(s, "rotor-out:%d%c", &k, &tail) == 1 && k >= 1 && k <= FRAME_MAX_ROTORS) {
		c->kind = SCN_ROTOR_OUT;
		c->rotor = k;
	} else if (strcmp(s, "free-fall") == 0) {
		c->kind = SCN_FREE_FALL;
	} else if (strcmp(s, "takeoff") == 0) {
		c->kind = SCN_TAKEOFF;
		c->value = 2.0;
	} else if (sscanf(s, "takeoff:%lf%c", &a, &tail) == 1 && a > 0 && a < 100) {
		c->kind = SCN_TAKEOFF;
		c->value = a;
	} else {
		return rs_error_set(err, RS_EINVAL, NULL, 0, 0,
				    "unknown scenario '%s' (expected hover, climb, tilt:DEG, forward:SPEED, rotor-out:N[@T], free-fall or takeoff[:RATE])",
				    s);
	}
	return RS_OK;
}

static double default_duration(const struct scenario *s, double g)
{
	switch (s->kind) {
	case SCN_FORWARD: return 15.0;
	case SCN_ROTOR_OUT: return s->t_fail_s + 16.0; /* long enough to see a loss of control reach the ground */
	case SCN_FREE_FALL: return 2.0 * sqrt(2.0 * SCENARIO_ALTITUDE_M / g) + 10.0;
	default: return 10.0;
	}
}

/* What the output callback watches (aux, NULL without a CSV, only for the CSV). */
struct recorder {
	const struct scenario *s;
	struct scenario_metrics *m;
	struct sim_csv csv;
	bool have_csv;
	double z0, t_end, t_window, t_watch;
	double sum_vz, sum_vh;
	long n_window;
	double sum_yaw;
	long n_yaw;
	double z_min;
	double last_bad_t;
	bool failed_seen;
};

static double tilt_deg(const double *x)
{
	const double *q = x + DYN_Q;
	double c = 1.0 - 2.0 * (q[1] * q[1] + q[2] * q[2]); /* R33: body z . inertial z */
	c = c > 1 ? 1 : c < -1 ? -1 : c;
	return acos(c) / DEG;
}

/* Yaw rate about the inertial vertical: (R(q) w)_z. */
static double yaw_rate_dps(const double *x)
{
	double wi[3];
	dyn_quat_rotate(x + DYN_Q, x + DYN_W, wi);
	return wi[2] / DEG;
}

static int record(double t, const double *x, const double *throttle, const struct dyn_aux *aux,
		  const struct dyn_model *mdl, void *ctx)
{
	struct recorder *r = ctx;
	struct scenario_metrics *m = r->m;
	(void)mdl;
	if (r->have_csv && sim_csv_output(t, x, throttle, aux, mdl, &r->csv) != 0)
		return 1;
	double tilt = tilt_deg(x), z = x[DYN_P + 2];
	m->max_tilt_deg = fmax(m->max_tilt_deg, tilt);
	m->final_altitude_m = z;
	m->final_tilt_deg = tilt;
	if (t >= r->t_watch) {
		r->z_min = fmin(r->z_min, z);
		if (r->s->kind == SCN_ROTOR_OUT) {
			m->peak_attitude_error_deg = fmax(m->peak_attitude_error_deg, tilt);
			if (tilt > RECOVER_TILT_DEG || fabs(x[DYN_V + 2]) > RECOVER_VZ_MPS)
				r->last_bad_t = t;
		}
		if (t >= r->t_watch + 1.0 || r->s->kind == SCN_ROTOR_OUT)
			m->altitude_error_m = fmax(m->altitude_error_m, fabs(z - r->z0));
	}
	if (r->s->kind == SCN_HOVER) {
		double dx = x[DYN_P], dy = x[DYN_P + 1], dz = z - r->z0;
		m->position_error_m = fmax(m->position_error_m, sqrt(dx * dx + dy * dy + dz * dz));
	}
	if (t >= r->t_window) {
		r->sum_vz += x[DYN_V + 2];
		r->sum_vh += hypot(x[DYN_V], x[DYN_V + 1]);
		r->n_window++;
	}
	if (t >= r->t_end - 1.0) {
		r->sum_yaw += yaw_rate_dps(x);
		r->n_yaw++;
	}
	return 0;
}

/* The verdict and its detail from the metrics (out->m) of a run that
 * finished: per kind, what held and by how much. */
static void scenario_verdict(const struct scenario *s, bool ground_contact, struct scenario_result *out)
{
	const struct scenario_metrics *m = &out->m;
	switch (s->kind) {
	case SCN_HOVER:
		snprintf(out->verdict, sizeof out->verdict, m->crashed ? "crashes" : m->position_error_m < 0.05 ? "holds position" : "drifts");
		snprintf(out->detail, sizeof out->detail, "largest position error %.4f m, rotor speeds within %.3f %% of the trim",
			 m->position_error_m, 100 * m->rotor_speed_error);
		break;
	case SCN_CLIMB:
		snprintf(out->verdict, sizeof out->verdict, m->crashed ? "crashes" : "climbs");
		snprintf(out->detail, sizeof out->detail, "steady climb rate %.2f m/s", m->climb_rate_mps);
		break;
	case SCN_TILT:
		snprintf(out->verdict, sizeof out->verdict, m->crashed ? "crashes" : m->altitude_error_m < 0.5 ? "holds altitude" : "loses altitude");
		snprintf(out->detail, sizeof out->detail, "tilt %.1f deg commanded, %.1f deg reached, altitude within %.3f m",
			 s->value, m->max_tilt_deg, m->altitude_error_m);
		break;
	case SCN_FORWARD:
		snprintf(out->verdict, sizeof out->verdict, m->crashed ? "crashes"
			 : fabs(m->final_speed_mps - s->value) < 0.05 * s->value ? "reaches the speed" : "misses the speed");
		snprintf(out->detail, sizeof out->detail, "speed %.2f m/s for %.2f commanded, tilt up to %.1f deg, altitude within %.3f m",
			 m->final_speed_mps, s->value, m->max_tilt_deg, m->altitude_error_m);
		break;
	case SCN_ROTOR_OUT:
		if (m->crashed)
			snprintf(out->verdict, sizeof out->verdict, "crashes");
		else if (!m->recovered)
			snprintf(out->verdict, sizeof out->verdict, "does not recover");
		else if (m->yaw_given_up || fabs(m->final_yaw_rate_dps) > 5.0)
			snprintf(out->verdict, sizeof out->verdict, "recovers, yaw given up");
		else
			snprintf(out->verdict, sizeof out->verdict, "recovers");
		if (m->crashed)
			snprintf(out->detail, sizeof out->detail, "rotor %d out at %.1f s: ground contact %.2f s after the failure",
				 s->rotor, s->t_fail_s, m->time_to_ground_s - s->t_fail_s);
		else {
			char back[96];
			if (!m->recovered)
				snprintf(back, sizeof back, "still beyond %.0f deg or %.1f m/s in the last second",
					 RECOVER_TILT_DEG, RECOVER_VZ_MPS);
			else if (m->time_to_recover_s > 0)
				snprintf(back, sizeof back, "back within %.0f deg and %.1f m/s after %.2f s", RECOVER_TILT_DEG,
					 RECOVER_VZ_MPS, m->time_to_recover_s);
			else
				snprintf(back, sizeof back, "never beyond %.0f deg or %.1f m/s", RECOVER_TILT_DEG,
					 RECOVER_VZ_MPS);
			snprintf(out->detail, sizeof out->detail,
				 "rotor %d out at %.1f s: altitude loss %.3f m, peak tilt %.1f deg, %s, %sfinal yaw rate %.1f deg/s",
				 s->rotor, s->t_fail_s, m->altitude_loss_m, m->peak_attitude_error_deg, back,
				 m->yaw_given_up ? "heading not held (the rotors left cannot control yaw), " : "",
				 unsigned_zero(m->final_yaw_rate_dps, 0.05));
		}
		break;
	case SCN_FREE_FALL:
		snprintf(out->verdict, sizeof out->verdict, ground_contact ? "ground contact" : "still falling");
		snprintf(out->detail, sizeof out->detail, "from %.0f m at rest, rotors stopped: ground after %.3f s",
			 SCENARIO_ALTITUDE_M, m->time_to_ground_s);
		break;
	case SCN_TAKEOFF:
		snprintf(out->verdict, sizeof out->verdict, m->final_altitude_m > 0.5 ? "takes off" : "stays on the ground");
		snprintf(out->detail, sizeof out->detail, "climb %.2f m/s commanded, %.2f m/s reached, %.2f m after %.1f s",
			 s->value, m->climb_rate_mps, m->final_altitude_m, m->duration_s);
		break;
	}
}

enum rs_status scenario_run(const struct design_build *b, const struct scenario *s, FILE *csv,
			    struct scenario_result *out, struct rs_error *err)
{
	enum rs_status st;
	int n = b->veh.n;
	memset(out, 0, sizeof *out);
	struct scenario_metrics *m = &out->m;
	m->time_to_ground_s = m->time_to_recover_s = NAN;
	if (s->kind == SCN_ROTOR_OUT && s->rotor > n)
		return rs_error_set(err, RS_EINVAL, NULL, 0, 0, "scenario %s: the design has %d rotors", s->name, n);
	/* the hover trim gives the start and the controller's feed-forward */
	struct trim_case hc;
	struct trim_result hover;
	trim_case_parse("hover", &hc, NULL, NULL, NULL);
	if ((st = trim_solve(&b->tv, &hc, &hover, err)) != RS_OK)
		return st;
	if (!hover.trimmed && s->kind != SCN_FREE_FALL) {
		snprintf(out->verdict, sizeof out->verdict, "cannot hover");
		snprintf(out->detail, sizeof out->detail, "no hover trim: %.200s", hover.reason);
		m->crashed = true;
		return RS_OK;
	}
	struct dyn_model model;
	dyn_model_init(b, &model);
	model.esc_tau_s = DYN_ESC_TAU_S; /* continuous throttles: no restart at every controller step */
	double x0[DYN_MAX_STATE], u0[FRAME_MAX_ROTORS], zero3[3] = {0, 0, 0};
	double z0 = s->kind == SCN_TAKEOFF ? 0.0 : SCENARIO_ALTITUDE_M;
	double omega0[FRAME_MAX_ROTORS];
	for (int i = 0; i < n; i++) {
		omega0[i] = s->kind == SCN_FREE_FALL ? 0 : hover.omega[i];
		u0[i] = s->kind == SCN_FREE_FALL ? 0 : hover.throttle[i];
	}
	dyn_state_from_trim(&model, omega0, 0, zero3, z0, x0);

	struct ctrl c;
	struct ctrl_run run;
	memset(&run, 0, sizeof run);
	struct sim_config cfg;
	sim_config_defaults(&cfg);
	cfg.t_end_s = s->duration_s > 0 ? s->duration_s : default_duration(s, b->atm.g_mps2);
	cfg.output_period_s = OUTPUT_PERIOD_S;
	cfg.rtol = 1e-6; /* scenario metrics need mm, not the 1e-10 of the conservation tests */
	cfg.atol_scale = 1e3; /* position 1 um, rates 1e-7 rad/s, rotor speeds 1e-4 rad/s */
	cfg.ground_stop = true;
	cfg.ground_z_m = s->kind == SCN_TAKEOFF ? -0.05 : 0.0;
	if (s->kind != SCN_FREE_FALL) {
		ctrl_init(&c, &model, hover.omega, cfg.ctrl_period_s);
		run.c = &c;
		run.sp.pos[2] = z0;
		run.sp.hold_position = true;
		switch (s->kind) {
		case SCN_CLIMB:
			run.sp.hold_position = false;
			run.sp.full_climb = true;
			run.sp.climb_mps = 1.0; /* any positive rate: full power */
			break;
		case SCN_TILT:
			run.sp.hold_position = false;
			run.sp.tilt_cmd_rad = s->value * DEG;
			break;
		case SCN_FORWARD:
			run.sp.hold_position = false;
			run.sp.vel[0] = s->value;
			break;
		case SCN_TAKEOFF:
			run.sp.hold_position = false;
			run.sp.vel[2] = s->value;
			break;
		default:
			break;
		}
		cfg.controller = ctrl_sim_step;
		cfg.ctrl_ctx = &run;
	}
	if (s->kind == SCN_ROTOR_OUT) {
		cfg.events[0].t_s = s->t_fail_s;
		cfg.events[0].fail_rotor = s->rotor - 1;
		cfg.n_events = 1;
	}
	struct recorder rec;
	memset(&rec, 0, sizeof rec);
	rec.s = s;
	rec.m = m;
	rec.z0 = z0;
	rec.t_end = cfg.t_end_s;
	rec.t_window = 0.75 * cfg.t_end_s;
	rec.t_watch = s->kind == SCN_ROTOR_OUT ? s->t_fail_s : 0;
	rec.z_min = INFINITY;
	rec.last_bad_t = rec.t_watch;
	rec.have_csv = csv != NULL;
	rec.csv.f = csv;
	cfg.output = record;
	cfg.output_ctx = &rec;
	cfg.output_no_aux = csv == NULL; /* the metrics need the state only */
	struct sim_result res;
	if ((st = sim_run(&model, &cfg, x0, u0, &res, err)) != RS_OK)
		return st;
	m->duration_s = res.t_end_s;
	m->wall_s = res.wall_s;
	m->rhs_evals = res.rhs_evals;
	m->steps = res.steps;
	m->reinits = res.reinits;
	m->crashed = res.ground_contact && s->kind != SCN_TAKEOFF;
	if (res.ground_contact)
		m->time_to_ground_s = res.t_ground_s;
	m->climb_rate_mps = rec.n_window ? rec.sum_vz / (double)rec.n_window : (double)NAN;
	m->final_speed_mps = rec.n_window ? rec.sum_vh / (double)rec.n_window : (double)NAN;
	m->final_yaw_rate_dps = rec.n_yaw ? rec.sum_yaw / (double)rec.n_yaw : (double)NAN;
	m->altitude_loss_m = isfinite(rec.z_min) ? fmax(0, z0 - rec.z_min) : 0;
	for (int i = 0; i < n; i++)
		if (hover.omega[i] > 0 && !model.failed[i])
			m->rotor_speed_error = fmax(m->rotor_speed_error,
						    fabs(res.x[DYN_R + i] - hover.omega[i]) / hover.omega[i]);
	if (s->kind == SCN_ROTOR_OUT) {
		m->time_to_recover_s = rec.last_bad_t - s->t_fail_s;
		m->recovered = !m->crashed && rec.last_bad_t < res.t_end_s - 1.0;
		m->yaw_given_up = c.yaw_given_up;
	} else {
		m->recovered = !m->crashed;
	}
	scenario_verdict(s, res.ground_contact, out);
	return RS_OK;
}
