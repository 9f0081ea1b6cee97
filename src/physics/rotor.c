/* rotor.c: propeller + motor + ESC operating points on a battery bus. */
#include "rotor.h"

#include <math.h>
#include <string.h>

#include "drive.h"
#include "root.h"

#define RPM_PER_RAD_S (60.0 / (2.0 * M_PI))
#define ROTOR_RPM_MIN 1.0 /* below this a rotor counts as stopped */
/* A throttle this close above 1 is full throttle: the speed solves are
 * converged to about 1e-12, and the duty inverts them. */
#define THROTTLE_TOL 1e-9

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
	double rpm = fmax(omega * RPM_PER_RAD_S, ROTOR_RPM_MIN);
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
	double rpm = fmax(omega * RPM_PER_RAD_S, ROTOR_RPM_MIN);
	if (prop_eval(c->r->model, c->atm, rpm, c->v_axial, &pp) != RS_OK)
		return NAN;
	return pp.thrust_N - c->target;
}

/* Fill an operating point from a speed and the throttle on v_bus. */
static void fill_op(const struct rotor *r, const struct atmosphere *atm, double v_bus,
		    double throttle, double omega, double v_axial, struct rotor_op *out)
{
	struct prop_point pp;
	double rpm = fmax(omega * RPM_PER_RAD_S, ROTOR_RPM_MIN);
	prop_eval(r->model, atm, rpm, v_axial, &pp);
	double i = drive_current(r->motor, &r->esc, v_bus, throttle, omega);
	struct motor_op mo = {.current_a = i, .volts = esc_motor_voltage(&r->esc, throttle, v_bus, i)};
	mo.electric_power_w = mo.volts * i;
	memset(out, 0, sizeof *out);
	out->throttle = throttle;
	out->rpm = omega * RPM_PER_RAD_S;
	out->omega_rad_per_s = omega;
	out->speed_mps = v_axial;
	out->thrust_N = pp.thrust_N;
	out->torque_Nm = pp.torque_Nm;
	out->shaft_power_w = pp.power_W;
	out->motor_current_a = mo.current_a;
	out->motor_voltage_v = mo.volts;
	out->motor_input_w = mo.electric_power_w;
	out->bus_current_a = esc_bus_current(&r->esc, throttle, v_bus, mo.current_a);
	out->bus_power_w = out->bus_current_a * v_bus;
	out->motor_efficiency = mo.electric_power_w > 0 ? pp.power_W / mo.electric_power_w : 0;
	out->esc_efficiency = out->bus_power_w > 0 ? mo.electric_power_w / out->bus_power_w : 0;
	out->tip_mach = pp.tip_mach;
	out->stall_fraction = pp.stall_fraction;
	out->ct = pp.ct;
	out->cp = pp.cp;
}

enum rs_status rotor_at_throttle(const struct rotor *r, const struct atmosphere *atm,
				 double v_bus, double throttle, double v_axial,
				 struct rotor_op *out, struct rs_error *err)
{
	if (!(throttle >= 0 && throttle <= 1) || !(v_bus > 0))
		return rs_error_set(err, RS_EINVAL, NULL, 0, 0,
				    "rotor: throttle %g or bus voltage %g V out of range", throttle, v_bus);
	struct speed_ctx c = {r, atm, v_bus, throttle, v_axial, 0, RS_OK};
	double hi = r->motor->kv_rad_per_s_per_V * throttle * v_bus; /* no-load bound: Q_motor < 0 there */
	double lo = ROTOR_RPM_MIN / RPM_PER_RAD_S;
	double flo = hi > lo ? torque_balance(lo, &c) : -1;
	if (!(flo > 0)) {
		/* The motor cannot overcome its own losses: the rotor stands still. */
		memset(out, 0, sizeof *out);
		out->throttle = throttle;
		out->speed_mps = v_axial;
		return RS_OK;
	}
	double omega;
	double fhi = torque_balance(hi, &c);
	if (root_brent(torque_balance, &c, lo, hi, flo, fhi, 1e-9, 1e-12, 200, &omega) != RS_OK)
		return rs_error_set(err, RS_ESOLVE, NULL, 0, 0,
				    "rotor: no torque balance found at throttle %.3f", throttle);
	fill_op(r, atm, v_bus, throttle, omega, v_axial, out);
	return RS_OK;
}

/* The speed at which the prop gives thrust_N, or RS_ERANGE above omega_max. */
static enum rs_status speed_for_thrust(const struct rotor *r, const struct atmosphere *atm,
				       double thrust_N, double v_axial, double omega_max,
				       double *omega, struct rs_error *err)
{
	struct speed_ctx c = {r, atm, 0, 0, v_axial, thrust_N, RS_OK};
	double lo = ROTOR_RPM_MIN / RPM_PER_RAD_S;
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
					     r->motor->kv_rad_per_s_per_V * v_bus, &omega, err);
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
	double omega, thrust_N; /* thrust case: the speed is fixed by the thrust */
	double throttle;        /* throttle case */
};

static enum rs_status thrust_load(double v, void *vctx, struct rotor_op *op, double *current,
				  struct rs_error *err)
{
	const struct bus_ctx *c = vctx;
	double t = throttle_for_speed(c->r, c->atm, v, c->omega, c->v_axial);
	if (t > 1.0 + THROTTLE_TOL)
		return rs_error_set(err, RS_ERANGE, NULL, 0, 0,
				    "%.3g N per rotor needs more than full throttle on the sagging bus (%.2f V)",
				    c->thrust_N, v);
	fill_op(c->r, c->atm, v, fmin(t, 1.0), c->omega, c->v_axial, op);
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

enum rs_status rotor_bus_for_thrust(const struct rotor *r, int n_rotors,
				    const struct atmosphere *atm, const struct pack *pack,
				    double v_oc, double avionics_w, double thrust_N,
				    double v_axial, struct rotor_op *op, struct bus_op *bus,
				    struct rs_error *err)
{
	/* the speed follows from the thrust alone; the bus sets the throttle */
	struct bus_ctx c = {r, n_rotors, atm, avionics_w, v_axial, 0, thrust_N, 0};
	enum rs_status st = speed_for_thrust(r, atm, thrust_N, v_axial,
					     r->motor->kv_rad_per_s_per_V * v_oc, &c.omega, err);
	if (st != RS_OK)
		return st;
	return bus_solve(pack, v_oc, thrust_load, &c, op, bus, err);
}

enum rs_status rotor_bus_at_throttle(const struct rotor *r, int n_rotors,
				     const struct atmosphere *atm, const struct pack *pack,
				     double v_oc, double avionics_w, double throttle,
				     double v_axial, struct rotor_op *op, struct bus_op *bus,
				     struct rs_error *err)
{
	struct bus_ctx c = {r, n_rotors, atm, avionics_w, v_axial, 0, 0, throttle};
	return bus_solve(pack, v_oc, throttle_load, &c, op, bus, err);
}
