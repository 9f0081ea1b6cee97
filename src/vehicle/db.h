/* db.h: the component databases, loaded together.
 *
 * Where the files are: `data_dir` holds planets.csv, batteries.csv,
 * frames.csv, airfoils/, props/, validation/ and missions/; motors.csv and
 * propellers.csv are looked for in data_dir, then in its parent (the source
 * tree keeps them at the top, next to data/). Each may be replaced by an
 * explicit file (the CLI's --motors, --props, --batteries).
 *
 * Ownership: rs_db_open() returns a handle freed by rs_db_close(); the
 * arrays it exposes live as long as the handle.
 *
 * API: stable (kept across versions; examples/hover.c uses it through the
 * installed include/rotorsizer/ and rotorsizer.pc). Other installed headers
 * may change between versions (doc/architecture.md).
 */
#ifndef RS_DB_H
#define RS_DB_H

#include <stddef.h>

#include "accuracy.h"
#include "battery.h"
#include "error.h"
#include "frame.h"
#include "motor.h"
#include "planet.h"
#include "prop.h"

struct rs_db_paths {
	const char *data_dir;      /* required */
	const char *motors;        /* NULL: the shipped file */
	const char *props;
	const char *batteries;
	const char *planets;
};

struct rs_db;

struct rs_db *rs_db_open(const struct rs_db_paths *paths, struct rs_error *err);
void rs_db_close(struct rs_db *db);

/* The data folder the program uses when --data is not given: $ROTORSIZER_DATA,
 * ./data when it holds planets.csv, the installed share/rotorsizer/data next to
 * the executable (../share/rotorsizer/data), then the compiled-in install path.
 * Writes into buf and returns it. */
const char *rs_db_default_dir(char *buf, size_t n);

const char *rs_db_data_dir(const struct rs_db *db);
/* The drive model's measured error band (accuracy.h; known = false when the
 * data folder ships none). */
const struct rs_accuracy *rs_db_accuracy(const struct rs_db *db);
const char *rs_db_airfoil_dir(const struct rs_db *db);
const char *rs_db_file(const struct rs_db *db, const char *which); /* "motors", "props", ... */

const struct motor *rs_db_motors(const struct rs_db *db, size_t *n);
const struct prop *rs_db_props(const struct rs_db *db, size_t *n);
const struct battery *rs_db_batteries(const struct rs_db *db, size_t *n);
const struct planet *rs_db_planets(const struct rs_db *db, size_t *n);
const struct frame_layout *rs_db_layouts(const struct rs_db *db, size_t *n);

/* Look-ups that fill err with "unknown motor 'x' (in FILE; N motors)" on failure. */
const struct motor *rs_db_motor(const struct rs_db *db, const char *id, struct rs_error *err);
const struct prop *rs_db_prop(const struct rs_db *db, const char *id, struct rs_error *err);
const struct battery *rs_db_battery(const struct rs_db *db, const char *id, struct rs_error *err);
const struct planet *rs_db_planet(const struct rs_db *db, const char *id, struct rs_error *err);
const struct frame_layout *rs_db_layout(const struct rs_db *db, const char *id, struct rs_error *err);

#endif
