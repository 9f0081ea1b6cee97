/* rotor.c: propeller + motor + ESC operating points on a battery bus. */
#include "rotor.h"

#include <math.h>
#include <string.h>

#include "drive.h"
#include "proptab.h"
#include "root.h"

#define RPM_PER_RAD_S (60.0 / (2.0 * M_PI))
#define ROTOR_RPM_MIN 1.0 /* below this a rotor counts as stopped */
/* A throttle this close above 1 is full throttle: the speed solves are
 * converged to about 1e-12, and the duty inverts them. */
#define THROTTLE_TOL 1e-9
/* Bracket half-width around a guessed speed (doubled while the root is
 * outside, root_bracket_near). */
#define GUESS_DELTA 0.02

struct speed_ctx {
	const struct rotor *r;
	const struct atmosphere *atm;
	double v_bus, throttle;
	double v_axial;
	double target;  /* thrust target (thrust solve) */
	enum rs_status st;
};

static double prop_torque(const struct speed_ctx *c, double omega, struct prop_point *pp)
{
	double rpm = fmax(omega * RPM_PER_RAD_S, ROTOR_RPM_MIN), thrust, torque;
	if (prop_model_table_loads(c->r->model, c->atm, rpm, c->v_axial, &thrust, &torque))
		return torque; /* a table: its torque alone, the same bits */
	enum rs_status st = prop_eval(c->r->model, c->atm, rpm, c->v_axial, pp);
	if (st != RS_OK)
		return NAN;
	return pp->torque_Nm;
}

/* Motor shaft torque (I - I0)/Kv at the throttle, at speed omega. */
static double motor_torque(const struct rotor *r, double v_bus, double throttle, double omega)
{
	const struct motor *m = r->motor;
	double i = drive_current(m, &r->esc, v_bus, throttle, omega);
	return (i - motor_i0(m, omega)) / m->kv_rad_per_s_per_V;
}

/* Motor shaft torque minus prop torque at omega (falls with omega). */
static double torque_balance(double omega, void *vctx)
{
	struct speed_ctx *c = vctx;
	struct prop_point pp;
	return motor_torque(c->r, c->v_bus, c->throttle, omega) - prop_torque(c, omega, &pp);
}

static double thrust_error(double omega, void *vctx)
{
	struct speed_ctx *c = vctx;
	struct prop_point pp;
	double rpm = fmax(omega * RPM_PER_RAD_S, ROTOR_RPM_MIN), thrust, torque;
	if (prop_model_table_loads(c->r->model, c->atm, rpm, c->v_axial, &thrust, &torque))
		return thrust - c->target; /* a table: its thrust alone, the same bits */
	if (prop_eval(c->r->model, c->atm, rpm, c->v_axial, &pp) != RS_OK)
		return NAN;
	return pp.thrust_N - c->target;
}

/* Fill an operating point from the prop point pp at speed omega and the
 * throttle on v_bus. */
static void fill_op_pp(const struct rotor *r, const struct atmosphere *atm, double v_bus, double throttle,
		       double omega, double v_axial, const struct prop_point *pp, struct rotor_op *out)
{
	(void)atm;
	double i = drive_current(r->motor, &r->esc, v_bus, throttle, omega);
	struct motor_op mo = {.current_a = i, .volts = esc_motor_voltage(&r->esc, throttle, v_bus, i)};
	mo.electric_power_w = mo.volts * i;
	memset(out, 0, sizeof *out);
	out->throttle = throttle;
	out->rpm = omega * RPM_PER_RAD_S;
	out->omega_rad_per_s = omega;
	out->speed_mps = v_axial;
	out->thrust_N = pp->thrust_N;
	out->torque_Nm = pp->torque_Nm;
	out->shaft_power_w = pp->power_W;
	out->motor_current_a = mo.current_a;
	out->motor_voltage_v = mo.volts;
	out->motor_input_w = mo.electric_power_w;
	out->bus_current_a = esc_bus_current(&r->esc, throttle, v_bus, mo.current_a);
	out->bus_power_w = out->bus_current_a * v_bus;
	out->motor_efficiency = mo.electric_power_w > 0 ? pp->power_W / mo.electric_power_w : 0;
	out->esc_efficiency = out->bus_power_w > 0 ? mo.electric_power_w / out->bus_power_w : 0;
	out->tip_mach = pp->tip_mach;
	out->stall_fraction = pp->stall_fraction;
	out->ct = pp->ct;
	out->cp = pp->cp;
}

/* The same, evaluating the prop at omega. */
static void fill_op(const struct rotor *r, const struct atmosphere *atm, double v_bus,
		    double throttle, double omega, double v_axial, struct rotor_op *out)
{
	struct prop_point pp;
	double rpm = fmax(omega * RPM_PER_RAD_S, ROTOR_RPM_MIN);
	prop_eval(r->model, atm, rpm, v_axial, &pp);
	fill_op_pp(r, atm, v_bus, throttle, omega, v_axial, &pp, out);
}

enum rs_status rotor_at_throttle(const struct rotor *r, const struct atmosphere *atm,
				 double v_bus, double throttle, double v_axial,
				 struct rotor_op *out, struct rs_error *err)
{
	return rotor_at_throttle_near(r, atm, v_bus, throttle, v_axial, NAN, out, err);
}

enum rs_status rotor_at_throttle_near(const struct rotor *r, const struct atmosphere *atm, double v_bus,
				      double throttle, double v_axial, double omega_guess, struct rotor_op *out,
				      struct rs_error *err)
{
	if (!(throttle >= 0 && throttle <= 1) || !(v_bus > 0))
		return rs_error_set(err, RS_EINVAL, NULL, 0, 0,
				    "rotor: throttle %g or bus voltage %g V out of range", throttle, v_bus);
	struct speed_ctx c = {r, atm, v_bus, throttle, v_axial, 0, RS_OK};
	double hi = r->motor->kv_rad_per_s_per_V * throttle * v_bus; /* no-load bound: Q_motor < 0 there */
	double lo = ROTOR_RPM_MIN / RPM_PER_RAD_S, a, b, fa, fb;
	/* near the guess: the motor ahead at a, behind at b (so it turns) */
	if (!(omega_guess > 0 && hi > lo &&
	      root_bracket_near(torque_balance, &c, omega_guess, GUESS_DELTA, lo, hi, false, &a, &b, &fa, &fb) &&
	      fa > 0 && fb < 0)) {
		a = lo, b = hi;
		fa = hi > lo ? torque_balance(lo, &c) : -1;
		if (!(fa > 0)) {
			/* The motor cannot overcome its own losses: the rotor stands still. */
			memset(out, 0, sizeof *out);
			out->throttle = throttle;
			out->speed_mps = v_axial;
			return RS_OK;
		}
		fb = torque_balance(hi, &c);
	}
	double omega;
	if (root_brent(torque_balance, &c, a, b, fa, fb, 1e-9, 1e-12, 200, &omega) != RS_OK)
		return rs_error_set(err, RS_ESOLVE, NULL, 0, 0,
				    "rotor: no torque balance found at throttle %.3f", throttle);
	fill_op(r, atm, v_bus, throttle, omega, v_axial, out);
	return RS_OK;
}

/* The speed at which the prop gives thrust_N, or RS_ERANGE above omega_max. */
/* The speed at which the prop gives thrust_N, or RS_ERANGE above omega_max;
 * a finite omega_guess (> 0) is where the root is looked for first. */
static enum rs_status speed_for_thrust(const struct rotor *r, const struct atmosphere *atm,
				       double thrust_N, double v_axial, double omega_max, double omega_guess,
				       double *omega, struct rs_error *err)
{
	struct speed_ctx c = {r, atm, 0, 0, v_axial, thrust_N, RS_OK};
	double lo = ROTOR_RPM_MIN / RPM_PER_RAD_S, a, b, fa, fb;
	/* near the guess: thrust short at a, reached at b (so it is reached
	 * below omega_max and not at the lowest speed) */
	if (omega_guess > 0 && root_bracket_near(thrust_error, &c, omega_guess, GUESS_DELTA, lo, omega_max, true, &a,
						 &b, &fa, &fb) && fa < 0 && fb >= 0) {
		if (root_brent(thrust_error, &c, a, b, fa, fb, 1e-12, 1e-13, 200, omega) != RS_OK)
			return rs_error_set(err, RS_ESOLVE, NULL, 0, 0, "rotor: thrust solve did not converge");
		return RS_OK;
	}
	double flo = thrust_error(lo, &c), fhi = thrust_error(omega_max, &c);
	if (!(fhi >= 0))
		return rs_error_set(err, RS_ERANGE, NULL, 0, 0,
				    "the propeller gives only %.3g N at the motor's no-load speed (%.0f rpm), %.3g N needed",
				    fhi + thrust_N, omega_max * RPM_PER_RAD_S, thrust_N);
	if (flo >= 0) {
		*omega = lo;
		return RS_OK;
	}
	if (root_brent(thrust_error, &c, lo, omega_max, flo, fhi, 1e-12, 1e-13, 200, omega) != RS_OK)
		return rs_error_set(err, RS_ESOLVE, NULL, 0, 0, "rotor: thrust solve did not converge");
	return RS_OK;
}

/* Throttle needed to run at omega against the prop torque on v_bus. */
static double throttle_for_speed(const struct rotor *r, const struct atmosphere *atm,
				 double v_bus, double omega, double v_axial)
{
	struct prop_point pp;
	prop_eval(r->model, atm, fmax(omega * RPM_PER_RAD_S, ROTOR_RPM_MIN), v_axial, &pp);
	struct drive_op d;
	drive_at_torque(r->motor, &r->esc, v_bus, omega, pp.torque_Nm, &d);
	return d.throttle;
}

enum rs_status rotor_for_thrust(const struct rotor *r, const struct atmosphere *atm,
				double v_bus, double thrust_N, double v_axial,
				struct rotor_op *out, struct rs_error *err)
{
	double omega;
	enum rs_status st = speed_for_thrust(r, atm, thrust_N, v_axial,
					     r->motor->kv_rad_per_s_per_V * v_bus, NAN, &omega, err);
	if (st != RS_OK)
		return st;
	double t = throttle_for_speed(r, atm, v_bus, omega, v_axial);
	if (t > 1.0 + THROTTLE_TOL) {
		struct rotor_op full;
		if (rotor_at_throttle(r, atm, v_bus, 1.0, v_axial, &full, err) != RS_OK)
			return RS_ESOLVE;
		return rs_error_set(err, RS_ERANGE, NULL, 0, 0,
				    "%.3g N per rotor needed, %.3g N at full throttle on %.2f V",
				    thrust_N, full.thrust_N, v_bus);
	}
	fill_op(r, atm, v_bus, fmin(t, 1.0), omega, v_axial, out);
	return RS_OK;
}

enum rs_status rotor_at_rpm(const struct rotor *r, const struct atmosphere *atm,
			    double v_bus, double rpm, double v_axial,
			    struct rotor_op *out, struct rs_error *err)
{
	if (!(rpm > 0) || !isfinite(rpm) || !(v_bus > 0))
		return rs_error_set(err, RS_EINVAL, NULL, 0, 0,
				    "rotor: rpm %g or bus voltage %g V out of range", rpm, v_bus);
	double omega = rpm / RPM_PER_RAD_S;
	double t = throttle_for_speed(r, atm, v_bus, omega, v_axial);
	if (t > 1.0 + THROTTLE_TOL) {
		struct rotor_op full;
		if (rotor_at_throttle(r, atm, v_bus, 1.0, v_axial, &full, err) != RS_OK)
			return RS_ESOLVE;
		return rs_error_set(err, RS_ERANGE, NULL, 0, 0,
				    "%.0f rpm needs more than full throttle: %.0f rpm at full throttle on %.2f V",
				    rpm, full.rpm, v_bus);
	}
	fill_op(r, atm, v_bus, fmin(t, 1.0), omega, v_axial, out);
	return RS_OK;
}

/* Fixed point on the bus voltage: V = V_oc - R (N I_rotor(V) + P_av / V).
 * Contracts with factor ~ R I / V (the relative sag), a few per cent. */
#define BUS_ITER_MAX 200
#define BUS_RTOL 1e-12

static void fill_bus(const struct pack *pack, double v_oc, double v_bus, double current,
		     struct bus_op *bus)
{
	bus->v_oc = v_oc;
	bus->v_bus = v_bus;
	bus->current_a = current;
	bus->power_w = v_bus * current;
	bus->c_rate = current / pack->capacity_Ah;
}

/* The N rotors' load at a bus voltage: fills op and the total current. */
typedef enum rs_status (*bus_load_fn)(double v_bus, void *ctx, struct rotor_op *op, double *current_a,
				      struct rs_error *err);

/* Solve V = V_oc - R I(V) for the load by fixed-point iteration. */
static enum rs_status bus_solve(const struct pack *pack, double v_oc, bus_load_fn load, void *ctx,
				struct rotor_op *op, struct bus_op *bus, struct rs_error *err)
{
	double v = v_oc;
	for (int it = 0; it < BUS_ITER_MAX; it++) {
		double current;
		enum rs_status st = load(v, ctx, op, &current, err);
		if (st != RS_OK)
			return st;
		double vn = v_oc - current * pack->r_ohm;
		if (!(vn > 0.05 * v_oc))
			return rs_error_set(err, RS_ERANGE, NULL, 0, 0,
					    "the pack cannot deliver %.1f A: the bus collapses", current);
		if (fabs(vn - v) <= BUS_RTOL * v_oc) {
			fill_bus(pack, v_oc, v, current, bus);
			return RS_OK;
		}
		v = vn;
	}
	return rs_error_set(err, RS_ESOLVE, NULL, 0, 0, "bus voltage did not converge");
}

struct bus_ctx {
	const struct rotor *r;
	int n;
	const struct atmosphere *atm;
	double avionics_w, v_axial;
	const struct rotor_hold *hold; /* thrust case: the speed is fixed by the thrust */
	double throttle;               /* throttle case */
};

static enum rs_status thrust_load(double v, void *vctx, struct rotor_op *op, double *current,
				  struct rs_error *err)
{
	const struct bus_ctx *c = vctx;
	const struct rotor_hold *h = c->hold;
	struct drive_op d;
	drive_at_torque(c->r->motor, &c->r->esc, v, h->omega, h->pp.torque_Nm, &d);
	if (d.throttle > 1.0 + THROTTLE_TOL)
		return rs_error_set(err, RS_ERANGE, NULL, 0, 0,
				    "%.3g N per rotor needs more than full throttle on the sagging bus (%.2f V)",
				    h->thrust_N, v);
	fill_op_pp(c->r, c->atm, v, fmin(d.throttle, 1.0), h->omega, h->v_axial, &h->pp, op);
	*current = c->n * op->bus_current_a + c->avionics_w / v;
	return RS_OK;
}

static enum rs_status throttle_load(double v, void *vctx, struct rotor_op *op, double *current,
				    struct rs_error *err)
{
	const struct bus_ctx *c = vctx;
	enum rs_status st = rotor_at_throttle(c->r, c->atm, v, c->throttle, c->v_axial, op, err);
	*current = c->n * op->bus_current_a + c->avionics_w / v;
	return st;
}

enum rs_status rotor_hold_for_thrust(const struct rotor *r, const struct atmosphere *atm, double thrust_N,
				     double v_axial, double omega_max, double omega_guess, struct rotor_hold *h,
				     struct rs_error *err)
{
	enum rs_status st = speed_for_thrust(r, atm, thrust_N, v_axial, omega_max, omega_guess, &h->omega, err);
	if (st != RS_OK)
		return st;
	h->thrust_N = thrust_N;
	h->v_axial = v_axial;
	return prop_eval(r->model, atm, fmax(h->omega * RPM_PER_RAD_S, ROTOR_RPM_MIN), v_axial, &h->pp);
}

/* The bus of N held rotors by Newton's method on
 *   h(V) = V - V_oc + R_pack (N I_bus(V) + P_av / V)
 * from V_oc, with the slope of the drive's supply current at fixed speed and
 * torque (the duty falls as V rises). The load draws less as the bus rises,
 * so h is convex and Newton from V_oc descends onto the upper root, the
 * state the fixed point V <- V_oc - R I(V) converges to from V_oc. False
 * (the fixed point decides) on anything else: no root, a slope <= 0, a
 * state below 5 % of V_oc. */
static bool held_bus_newton(const struct rotor *r, const struct rotor_hold *h, int n, const struct pack *pack,
			    double v_oc, double avionics_w, double *v_out)
{
	const struct esc *e = &r->esc;
	double Rp = pack->r_ohm, v = v_oc;
	/* the motor's current and terminal voltage do not depend on the bus:
	 * drive_at_torque's, once; only the duty follows V */
	struct drive_op d0;
	drive_at_torque(r->motor, e, v_oc, h->omega, h->pp.torque_Nm, &d0);
	double i = d0.current_a, vm = d0.motor_voltage_v, vf = i > 0 ? e->diode_v : 0.0;
	for (int it = 0; it < 30; it++) {
		double t = esc_throttle(e, v, vm, i), dc = esc_duty(e, t), ib = esc_bus_current(e, t, v, i);
		double dd = -dc / (v + vf), q = dc * (1 - dc), G = e->pwm_g_s;
		double dIb = i * dd + G * q * q + 2 * G * v * q * (1 - 2 * dc) * dd;
		double hv = v - v_oc + Rp * (n * ib + avionics_w / v);
		double dh = 1 + Rp * (n * dIb - avionics_w / (v * v));
		if (!(dh > 0))
			return false;
		double vn = v - hv / dh;
		if (!(vn > 0.05 * v_oc) || !(vn <= v_oc))
			return false;
		if (fabs(vn - v) <= 1e-13 * v_oc) {
			*v_out = vn;
			return true;
		}
		v = vn;
	}
	return false;
}

enum rs_status rotor_bus_held(const struct rotor *r, const struct rotor_hold *h, int n_rotors,
			      const struct atmosphere *atm, const struct pack *pack, double v_oc,
			      double avionics_w, struct rotor_op *op, struct bus_op *bus, struct rs_error *err)
{
	double omega_max = r->motor->kv_rad_per_s_per_V * v_oc;
	if (h->omega > omega_max) /* what speed_for_thrust would find below omega_max */
		return rs_error_set(err, RS_ERANGE, NULL, 0, 0,
				    "%.3g N per rotor needs %.0f rpm, above the motor's no-load speed (%.0f rpm)",
				    h->thrust_N, h->omega * RPM_PER_RAD_S, omega_max * RPM_PER_RAD_S);
	double v;
	if (held_bus_newton(r, h, n_rotors, pack, v_oc, avionics_w, &v)) {
		struct drive_op d;
		drive_at_torque(r->motor, &r->esc, v, h->omega, h->pp.torque_Nm, &d);
		if (d.throttle > 1.0 + THROTTLE_TOL)
			return rs_error_set(err, RS_ERANGE, NULL, 0, 0,
					    "%.3g N per rotor needs more than full throttle on the sagging bus (%.2f V)",
					    h->thrust_N, v);
		fill_op_pp(r, atm, v, fmin(d.throttle, 1.0), h->omega, h->v_axial, &h->pp, op);
		fill_bus(pack, v_oc, v, n_rotors * op->bus_current_a + avionics_w / v, bus);
		return RS_OK;
	}
	struct bus_ctx c = {r, n_rotors, atm, avionics_w, h->v_axial, h, 0};
	return bus_solve(pack, v_oc, thrust_load, &c, op, bus, err);
}

enum rs_status rotor_bus_for_thrust(const struct rotor *r, int n_rotors,
				    const struct atmosphere *atm, const struct pack *pack,
				    double v_oc, double avionics_w, double thrust_N,
				    double v_axial, struct rotor_op *op, struct bus_op *bus,
				    struct rs_error *err)
{
	/* the speed follows from the thrust alone; the bus sets the throttle */
	struct rotor_hold h;
	enum rs_status st = rotor_hold_for_thrust(r, atm, thrust_N, v_axial, r->motor->kv_rad_per_s_per_V * v_oc,
						  NAN, &h, err);
	if (st != RS_OK)
		return st;
	return rotor_bus_held(r, &h, n_rotors, atm, pack, v_oc, avionics_w, op, bus, err);
}

/* ---- N rotors at a throttle on the sagging bus, solved jointly ----------
 *
 * The speed is the one unknown: at a speed omega the bus voltage follows
 * from
 *   h(V) = V - V_oc + R_pack (N I_bus(V, t, omega) + P_av / V) = 0
 * (arithmetic only: the drive, no propeller), and Brent's method finds the
 * speed where the motor's torque on that bus equals the propeller's.
 *
 * The bus collapses when there is no such state above 5 % of V_oc, or when
 * the pack works past its maximum-power point: the sag feeds back with a
 * gain R_pack |dI/dV| >= 1 along the torque balance (for a resistive load,
 * the load resistance below the pack's, the bus below half of V_oc). The
 * earlier fixed point V <- V_oc - R I(V) failed to converge at the same gain,
 * and re-solved the speed on every iterate; it remains for a rotor that
 * stands still at full sag (the motor cannot overcome its losses there). */
struct joint_ctx {
	const struct rotor *r;
	int n;
	const struct atmosphere *atm;
	const struct pack *pack;
	double v_oc, avionics_w, throttle, v_axial;
	double v;              /* the bus voltage at the last speed */
	double last_omega;     /* that speed */
	bool collapsed;        /* no bus voltage above 5 % of v_oc there */
};

/* One drive's supply current and its slope in V at (V, t, omega). */
static double drive_bus_current(const struct rotor *r, double v, double t, double omega, double *dI_dV)
{
	const struct esc *e = &r->esc;
	double d = esc_duty(e, t), g = e->pwm_g_s * (d * (1 - d)) * (d * (1 - d));
	double i = drive_current(r->motor, e, v, t, omega);
	double di = i != 0 ? d / (motor_r_ohm(r->motor) + e->r_ohm) : 0.0;
	*dI_dV = d * di + g;
	return d * i + g * v;
}

/* The bus voltage at speed omega. On each branch of drive_current (the
 * diode branch, the regenerating branch, the band where neither conducts)
 * the supply current is linear in V, so h(V) V = a V^2 - b V + c is a
 * quadratic; its upper root is the state (the lower one is past the
 * maximum-power point). False when no branch has a root above 5 % of V_oc. */
static bool joint_bus(struct joint_ctx *c, double omega, double *v_out)
{
	const struct esc *e = &c->r->esc;
	double d = esc_duty(e, c->throttle), g = e->pwm_g_s * (d * (1 - d)) * (d * (1 - d));
	double R = motor_r_ohm(c->r->motor) + e->r_ohm, emf = omega / c->r->motor->kv_rad_per_s_per_V;
	double k = c->pack->r_ohm * c->n, cc = c->pack->r_ohm * c->avionics_w;
	/* branch currents I = (p V - q) / R: diode (p = d, q = e + (1 - d) V_f), regenerating (p = d, q = e), none */
	const double p[3] = {d, d, 0}, q[3] = {emf + (1 - d) * e->diode_v, emf, 0};
	for (int br = 0; br < 3; br++) {
		double a = 1 + k * (d * p[br] / R + g), b = c->v_oc + k * d * q[br] / R;
		double disc = b * b - 4 * a * cc;
		if (!(disc >= 0))
			continue;
		double v = (b + sqrt(disc)) / (2 * a);
		if (!(v > 0.05 * c->v_oc))
			continue;
		double i = drive_current(c->r->motor, e, v, c->throttle, omega);
		bool on_branch = br == 0 ? i > 0 : br == 1 ? i < 0 : i == 0;
		if (on_branch) {
			*v_out = v;
			return true;
		}
	}
	return false;
}

/* Motor torque on the bus at omega minus the propeller's (falls with omega). */
static double joint_balance(double omega, void *vctx)
{
	struct joint_ctx *c = vctx;
	double v;
	c->collapsed = !joint_bus(c, omega, &v) || !(v > 0.05 * c->v_oc);
	if (c->collapsed)
		v = 0.05 * c->v_oc;
	c->v = v;
	c->last_omega = omega;
	struct speed_ctx sc = {c->r, c->atm, v, c->throttle, c->v_axial, 0, RS_OK};
	struct prop_point pp;
	return motor_torque(c->r, v, c->throttle, omega) - prop_torque(&sc, omega, &pp);
}

/* |dV_next/dV| of the fixed point at the solution (omega, V): the supply
 * current's slope along the torque balance, times the pack resistance. */
static double joint_gain(struct joint_ctx *c, double omega, double v)
{
	const struct rotor *r = c->r;
	const struct motor *m = r->motor;
	double kv = m->kv_rad_per_s_per_V, R = motor_r_ohm(m) + r->esc.r_ohm, d = esc_duty(&r->esc, c->throttle);
	double h = 1e-6 * omega;
	struct speed_ctx sc = {r, c->atm, v, c->throttle, c->v_axial, 0, RS_OK};
	struct prop_point pp;
	double dq = (prop_torque(&sc, omega + h, &pp) - prop_torque(&sc, omega - h, &pp)) / (2 * h);
	double di0 = (motor_i0(m, omega + h) - motor_i0(m, omega - h)) / (2 * h);
	double fV = d / (R * kv), fw = (-1.0 / (R * kv) - di0) / kv - dq;
	double dw_dV = -fV / fw;
	double di, dummy;
	drive_bus_current(r, v, c->throttle, omega, &di);
	double dIb_dw = (drive_bus_current(r, v, c->throttle, omega + h, &dummy) -
			 drive_bus_current(r, v, c->throttle, omega - h, &dummy)) / (2 * h);
	double dI = c->n * (di + dIb_dw * dw_dV) - c->avionics_w / (v * v);
	return fabs(c->pack->r_ohm * dI);
}

/* The joint solve; false when the fixed point must decide (see above),
 * *collapse when the bus collapses (op and bus then hold the state found). */
static bool joint_solve(const struct rotor *r, int n, const struct atmosphere *atm, const struct pack *pack,
			double v_oc, double avionics_w, double throttle, double v_axial, double omega_guess,
			struct rotor_op *op, struct bus_op *bus, bool *collapse)
{
	struct joint_ctx c = {r, n, atm, pack, v_oc, avionics_w, throttle, v_axial, v_oc, NAN, false};
	*collapse = false;
	double lo = ROTOR_RPM_MIN / RPM_PER_RAD_S, hi = r->motor->kv_rad_per_s_per_V * throttle * v_oc;
	if (!(hi > lo) || !(throttle > 0))
		return false;
	double a, b, fa, fb;
	/* near the guess: the motor ahead at a, behind at b (so it turns) */
	if (!(omega_guess > 0 && root_bracket_near(joint_balance, &c, omega_guess, GUESS_DELTA, lo, hi, false, &a, &b,
						   &fa, &fb) && fa > 0 && fb < 0)) {
		a = lo, b = hi;
		fa = joint_balance(lo, &c);
		if (!(fa > 0))
			return false; /* a standstill */
		fb = joint_balance(hi, &c);
		if (!(fb < 0))
			return false;
	}
	double omega;
	if (root_brent(joint_balance, &c, a, b, fa, fb, 1e-9, 1e-12, 200, &omega) != RS_OK)
		return false;
	if (c.last_omega != omega) /* the bus at the root (Brent's last call is usually there) */
		joint_balance(omega, &c);
	double v = c.v;
	fill_op(r, atm, v, throttle, omega, v_axial, op);
	fill_bus(pack, v_oc, v, n * op->bus_current_a + avionics_w / v, bus);
	if (op->motor_current_a <= 0)
		return false; /* not driving: the gain below is the conduction branch's */
	/* Along the torque balance the supply current's slope lies between
	 * N g - P_av/V^2 and the fixed-speed N dI/dV (the speed rises with V,
	 * which lowers the current), so a small bound settles the gain. */
	double di, bound;
	drive_bus_current(r, v, throttle, omega, &di);
	bound = pack->r_ohm * fmax(n * di, avionics_w / (v * v));
	double gain = bound < 0.9 ? bound : joint_gain(&c, omega, v);
	*collapse = c.collapsed || !(gain < 1.0);
	return true;
}

enum rs_status rotor_bus_at_throttle(const struct rotor *r, int n_rotors,
				     const struct atmosphere *atm, const struct pack *pack,
				     double v_oc, double avionics_w, double throttle,
				     double v_axial, struct rotor_op *op, struct bus_op *bus,
				     struct rs_error *err)
{
	return rotor_bus_at_throttle_near(r, n_rotors, atm, pack, v_oc, avionics_w, throttle, v_axial, NAN, op, bus,
					  err);
}

enum rs_status rotor_bus_at_throttle_near(const struct rotor *r, int n_rotors, const struct atmosphere *atm,
					  const struct pack *pack, double v_oc, double avionics_w, double throttle,
					  double v_axial, double omega_guess, struct rotor_op *op, struct bus_op *bus,
					  struct rs_error *err)
{
	bool collapse;
	if (throttle >= 0 && throttle <= 1 && v_oc > 0 &&
	    joint_solve(r, n_rotors, atm, pack, v_oc, avionics_w, throttle, v_axial, omega_guess, op, bus, &collapse)) {
		if (!collapse)
			return RS_OK;
		return rs_error_set(err, RS_ERANGE, NULL, 0, 0,
				    "the pack cannot deliver %.1f A: the bus collapses (%.0f %% sag, past peak power)",
				    bus->current_a, 100 * (1 - bus->v_bus / v_oc));
	}
	return rotor_bus_at_throttle_fixed_point(r, n_rotors, atm, pack, v_oc, avionics_w, throttle, v_axial, op, bus,
						 err);
}

enum rs_status rotor_bus_at_throttle_fixed_point(const struct rotor *r, int n_rotors, const struct atmosphere *atm,
						 const struct pack *pack, double v_oc, double avionics_w,
						 double throttle, double v_axial, struct rotor_op *op,
						 struct bus_op *bus, struct rs_error *err)
{
	struct bus_ctx c = {r, n_rotors, atm, avionics_w, v_axial, NULL, throttle};
	return bus_solve(pack, v_oc, throttle_load, &c, op, bus, err);
}
