/* scenario.h: closed-loop flights of one design with the full dynamics
 * (dyn.h), the CVODE driver (sim.h) and the flight controller (ctrl.h), each
 * returning metrics and a verdict.
 *
 * Scenarios (all start from the NLopt hover trim at SCENARIO_ALTITUDE_M
 * unless said otherwise):
 *   hover           hold position for the duration
 *   climb           full-power climb from hover: achieved rate (mean vertical
 *                   speed over the last quarter of the run)
 *   tilt:DEG        commanded pitch while holding altitude
 *   forward:SPEED   level flight at the commanded speed
 *   rotor-out:N[@T] rotor N fails at time T (default 2 s) from hover
 *   free-fall       rotors stopped, released at rest: time to the ground
 *   takeoff[:RATE]  from the ground at rest, climb at RATE (default 2 m/s)
 *
 * Ownership: caller-owned structs; the design build is only read. The
 * time series goes to csv (may be NULL) as sim.h's standard CSV.
 */
#ifndef RS_SCENARIO_H
#define RS_SCENARIO_H

#include <stdbool.h>
#include <stdio.h>

#include "design.h"
#include "error.h"
#include "sim.h"

#define SCENARIO_ALTITUDE_M 50.0
#define SCENARIO_FAIL_TIME_S 2.0

enum scenario_kind {
	SCN_HOVER, SCN_CLIMB, SCN_TILT, SCN_FORWARD, SCN_ROTOR_OUT, SCN_FREE_FALL, SCN_TAKEOFF
};

struct scenario {
	enum scenario_kind kind;
	double value;           /* tilt (deg), speed or climb rate (m/s) */
	int rotor;              /* 1-based, rotor-out */
	double t_fail_s;
	double duration_s;      /* <= 0: the scenario's default */
	char name[40];
};

enum rs_status scenario_parse(const char *s, struct scenario *out, struct rs_error *err);

struct scenario_metrics {
	double duration_s;
	double altitude_loss_m;     /* start (or failure) altitude minus the lowest after it */
	double max_tilt_deg;        /* largest tilt of the body z axis from vertical */
	double peak_attitude_error_deg; /* largest tilt error after the failure (rotor-out) */
	double final_yaw_rate_dps;  /* mean yaw rate over the last second */
	double climb_rate_mps;      /* mean vertical speed over the last quarter */
	double final_speed_mps;     /* mean horizontal speed over the last quarter */
	double position_error_m;    /* largest distance from the hold point (hover) */
	double altitude_error_m;    /* largest |z - z0| after the first second (tilt, forward) */
	double time_to_recover_s;   /* after the failure, until tilt error < 5 deg and |vz| < 0.3 m/s for good */
	double time_to_ground_s;    /* NAN without ground contact */
	double final_altitude_m;
	double final_tilt_deg;      /* tilt at the end */
	double rotor_speed_error;   /* max |omega - omega_trim| / omega_trim at the end (hover) */
	bool recovered, crashed;
	bool yaw_given_up;          /* rotor out: the controller gave up the heading (no 4-D authority) */
	double wall_s;              /* wall time of the simulation */
	long rhs_evals, steps, reinits;
};

struct scenario_result {
	char verdict[48];
	char detail[320];
	struct scenario_metrics m;
};

enum rs_status scenario_run(const struct design_build *b, const struct scenario *s, FILE *csv,
			    struct scenario_result *out, struct rs_error *err);

#endif
