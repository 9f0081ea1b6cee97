/* validate_motor.h: the motor + ESC model against the KDE Direct maker test
 * tables (data/validation/kde, DESIGN.md section 8, doc/components.md).
 *
 * For every data row of a motor's test table (supply voltage V = p_over_i_v,
 * measured rpm, torque, throttle, current, power):
 *   current, power:  from measured rpm and torque through motor and ESC with
 *                    their losses (drive.h: I = I0(omega) + Q Kv, the duty
 *                    with the freewheel diodes, I_bus with the ripple loss);
 *   rpm_power:       the speed at which the model, at the measured torque,
 *                    draws the measured input power (inverts the above);
 *   rpm_throttle:    the speed at the measured torque at the duty that the
 *                    bench ESC's command curve (VALIDATE_MOTOR_ESC_DUTY0)
 *                    gives for the throttle command.
 * Errors are relative, predicted/measured - 1. Rows without data are skipped.
 *
 * Ownership: validate_motor_compute() fills a summary whose motors array the
 * caller frees with validate_motor_free().
 */
#ifndef RS_VALIDATE_MOTOR_H
#define RS_VALIDATE_MOTOR_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#include "error.h"
#include "esc.h"
#include "motor.h"

/* The ESC of the KDE bench: KDE-UAS125UVC, 125 A (index.csv). */
#define VALIDATE_MOTOR_ESC_RATING_A 125.0
/* Its command curve: duty = d0 + (d_max - d0) command (esc.h: ESC_MAX_DUTY). The firmware's mapping
 * is not published; d0 is fitted on the tables (rotorsizer validate stand:
 * the duty the drive model needs at the measured rpm and torque, against
 * the command), one value for the one ESC of every table. It is a property
 * of that ESC's firmware, used only to compare with the tables: throttle in
 * the rest of the program is the PWM duty. */
#define VALIDATE_MOTOR_ESC_DUTY0 0.152

struct validate_motor_opts {
	double i0_exponent;      /* I0 speed rule (MOTOR_I0_EXPONENT by default) */
	double r_factor;         /* winding resistance factor (MOTOR_R_FACTOR) */
	bool skip_pi_mismatch;   /* leave out the "P/I differs from voltage label"
				    blocks (default false: p_over_i_v is the supply) */
	double min_torque_Nm;    /* leave out rows below this torque (default 0) */
	struct esc esc;          /* the bench ESC (default esc_of_rating(125 A)) */
	double duty0;            /* command curve (VALIDATE_MOTOR_ESC_DUTY0) */
};
/* The ideal model of earlier versions, for comparison: catalogue Rm, an
 * ESC with resistance only, the command taken as the duty. */
void validate_motor_ideal(struct validate_motor_opts *o);

struct validate_motor_stats {
	size_t n;
	double current_rms, current_mean;   /* relative errors */
	double power_rms, power_mean;
	double rpm_power_rms, rpm_power_mean;
	double rpm_throttle_rms, rpm_throttle_mean;
	double power_worst;                 /* the largest |relative error| of power */
};

struct validate_motor_result {
	char id[64];
	char model[96];
	char table[128];
	size_t skipped;                     /* rows without data or left out */
	struct validate_motor_stats s;
};

struct validate_motor_summary {
	struct validate_motor_opts opts;
	size_t nmotors;
	struct validate_motor_result *motors;
	struct validate_motor_stats overall; /* pooled over all rows */
};

void validate_motor_defaults(struct validate_motor_opts *o);

/* Every motor with a test_table, tables read from data_dir/<test_table>. */
enum rs_status validate_motor_compute(const struct motor *motors, size_t n, const char *data_dir,
				      const struct validate_motor_opts *opts,
				      struct validate_motor_summary *out, struct rs_error *err);
void validate_motor_free(struct validate_motor_summary *s);

/* Compute with the defaults and print a table, or one JSON object
 * {"overall":{...},"motors":[{...}],"rules":{...}} when json is true. */
enum rs_status validate_motor_run(const struct motor *motors, size_t n, const char *data_dir,
				  bool json, FILE *out, struct rs_error *err);

#endif
