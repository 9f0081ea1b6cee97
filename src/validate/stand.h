/* stand.h: maker test-stand tables (data/validation/kde), read whole.
 *
 * Each motor of motors.csv with a `test_table` has a table of rows: one
 * propeller at one supply voltage, swept in throttle. Per row the stand
 * measures the supply voltage and current, the throttle command, rpm, shaft
 * torque and thrust. The test conditions (air temperature, field elevation)
 * come from the folder's index.csv; the test atmosphere is the planet's
 * standard atmosphere at that elevation with the stated air temperature
 * (stand_atmosphere).
 *
 * Each row is matched to a propeller of propellers.csv by maker family
 * (STAND_PROP_FAMILY), diameter, pitch and blade count; a row whose
 * propeller is not in the database has prop == NULL.
 *
 * Ownership: stand_load() returns a handle freed by stand_free(); it keeps
 * pointers into the motor and propeller arrays passed to it, which must
 * outlive it.
 */
#ifndef RS_STAND_H
#define RS_STAND_H

#include <stdbool.h>
#include <stddef.h>

#include "error.h"
#include "motor.h"
#include "planet.h"
#include "prop.h"

#define STAND_PROP_FAMILY "kdecf" /* the KDE Direct carbon propellers of the tables */
/* Torque is printed to 0.01 N m: rows below this stay out of torque figures. */
#define STAND_TORQUE_MIN_NM 0.2

struct stand_table {
	char file[128];                /* as in motors.csv test_table */
	const struct motor *motor;
	double air_temperature_K;
	double elevation_m;
	size_t first, n;               /* its rows in stand_rows() */
};

struct stand_row {
	size_t table;                  /* index into stand_tables() */
	long line;                     /* line in the table file */
	double volts;                  /* supply voltage: the block's power/current */
	double throttle;               /* ESC command, 0..1 */
	double current_a;              /* supply current */
	double power_w;                /* supply power */
	double thrust_N;
	double rpm;
	double torque_Nm;
	double diameter_m, pitch_m;
	int blades;
	bool pi_mismatch;              /* the block's P/I differs from its voltage label */
	const struct prop *prop;       /* the matched propeller, or NULL */
};

struct stand;

/* Read every table named in motors[] (paths relative to data_dir) and the
 * conditions in data_dir/validation/kde/index.csv. Rows without
 * measurements ("Will exceed equipment limits") are left out. */
struct stand *stand_load(const char *data_dir, const struct motor *motors, size_t nmotors,
			 const struct prop *props, size_t nprops, struct rs_error *err);
void stand_free(struct stand *s);

const struct stand_table *stand_tables(const struct stand *s, size_t *n);
const struct stand_row *stand_rows(const struct stand *s, size_t *n);

/* The air of a table's test: Earth (pl) at the elevation, with the
 * temperature offset that gives the stated air temperature. */
enum rs_status stand_atmosphere(const struct stand_table *t, const struct planet *earth,
				struct atmosphere *out, struct rs_error *err);

/* The propeller of family STAND_PROP_FAMILY with this diameter, pitch
 * (within 0.05 in) and blade count, or NULL. */
const struct prop *stand_find_prop(const struct prop *props, size_t n, double diameter_m,
				   double pitch_m, int blades);

#endif
