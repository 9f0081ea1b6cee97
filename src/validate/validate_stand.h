/* validate_stand.h: the whole drive (propeller, motor, ESC) against the
 * maker test-stand tables (stand.h), end to end, from the database entries
 * alone: the motor's Kv, Rm and I0, the propeller's diameter, pitch and
 * blades (or its geometry). Per row, on the bench's supply voltage, in the
 * test atmosphere, with the bench ESC (VALIDATE_MOTOR_ESC_RATING_A):
 *
 *   (a) at the measured throttle: rpm, thrust and supply current (the
 *       command through the bench ESC's curve, VALIDATE_MOTOR_ESC_DUTY0);
 *   (b) at the measured thrust: supply power and rpm (the drive at the speed
 *       the propeller needs for that thrust, even where that takes more than
 *       full throttle: such rows are counted);
 *   (c) the propeller alone at the measured rpm: thrust and torque;
 *   (d) motor and ESC alone at the measured rpm and torque: supply current.
 *
 * Errors are predicted/measured - 1; torque figures leave out rows below
 * STAND_TORQUE_MIN_NM. The global constants of the drive (MOTOR_R_FACTOR,
 * ESC_PWM_G_S, VALIDATE_MOTOR_ESC_DUTY0) are refitted here on the tables
 * (vstand_fit_drive) and, for the leave-one-out figures, refitted with each
 * table left out and applied to that table; the carbon propeller family is
 * refitted with each propeller left out (standprop.h) and applied to that
 * propeller's rows.
 *
 * Ownership: vstand_compute() fills a summary the caller releases with
 * vstand_free().
 */
#ifndef RS_VALIDATE_STAND_H
#define RS_VALIDATE_STAND_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#include "db.h"
#include "error.h"
#include "stand.h"

struct vstand_stat {
	size_t n;
	double rms, mean;              /* relative errors */
};

struct vstand_figures {
	struct vstand_stat thrust_at_throttle, rpm_at_throttle, current_at_throttle; /* (a) */
	struct vstand_stat thrust_at_full_throttle;                                   /* (a), 100 % rows */
	struct vstand_stat power_at_thrust, rpm_at_thrust;                            /* (b) */
	size_t unreachable;            /* (b) rows whose thrust the model reaches only beyond
					  full throttle (their power is in the figure) */
	struct vstand_stat prop_thrust, prop_torque;                                  /* (c) */
	struct vstand_stat motor_current;                                             /* (d) */
};

/* The drive's global constants. */
struct vstand_drive {
	double r_factor;               /* MOTOR_R_FACTOR */
	double pwm_g_s;                /* ESC_PWM_G_S */
	double duty0;                  /* VALIDATE_MOTOR_ESC_DUTY0 */
	double max_duty;               /* ESC_MAX_DUTY */
};

struct vstand_table {
	char motor_id[64], model[96], file[128];
	struct vstand_figures fit;     /* with the shipped constants */
	struct vstand_figures loo;     /* with the constants fitted without this table */
	struct vstand_drive loo_drive;
};

/* (b) row by row, leave-one-out: for the plot of measured against predicted. */
struct vstand_point {
	size_t table;
	double thrust_N, measured_w, predicted_w;
};

struct vstand_summary {
	size_t rows, rows_without_prop;
	size_t npoints;
	struct vstand_point *points;   /* the (b) rows the model reaches */
	struct vstand_drive shipped;   /* the constants the program uses */
	struct vstand_drive fitted;    /* refitted on every table */
	struct vstand_figures overall, overall_loo;
	size_t ntables;
	struct vstand_table *tables;
};

/* Least-squares fit of the drive constants on the rows for which
 * use(table index) is true (NULL: all): r_factor and pwm_g_s on the supply
 * power of (d); max_duty on the duty that (d) needs at full throttle, then
 * duty0 on the duty it needs against the command. */
void vstand_fit_drive(const struct stand *s, bool (*use)(size_t table, void *ctx), void *ctx,
		      struct vstand_drive *out);

enum rs_status vstand_compute(const struct rs_db *db, struct vstand_summary *out,
			      struct rs_error *err);
void vstand_free(struct vstand_summary *s);

/* The shipped error band (accuracy.h): one line per figure,
 * figure,rms,mean,n,rms_loo,mean_loo,n_loo,tables (fractions to 1e-4). */
enum rs_status vstand_write_accuracy(const struct vstand_summary *s, FILE *f, struct rs_error *err);

/* Compute and print a table per motor and overall, or with json one object
 * {"overall":{...},"overall_loo":{...},"tables":[...],"constants":{...}};
 * overall holds the flat keys of the issue (thrust_at_throttle_rms, ...,
 * and the same with _loo). */
enum rs_status vstand_run(const struct rs_db *db, bool json, FILE *out, struct rs_error *err);
/* Compute and write the accuracy file to path (whole or not at all). */
enum rs_status vstand_write_accuracy_file(const struct rs_db *db, const char *path,
					  struct rs_error *err);

#endif
