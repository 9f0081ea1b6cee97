/* db.c: open every database of the program in one place. */
#include "db.h"

#include <limits.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#ifndef RS_DATADIR_INSTALLED
#define RS_DATADIR_INSTALLED "/usr/local/share/rotorsizer"
#endif

struct rs_db {
	char data_dir[PATH_MAX];
	char airfoil_dir[PATH_MAX + 16];
	char f_motors[PATH_MAX + 32], f_props[PATH_MAX + 32];
	char f_batteries[PATH_MAX + 32], f_planets[PATH_MAX + 32];
	struct motor *motors;
	size_t nmotors;
	struct prop *props;
	size_t nprops;
	struct battery *batteries;
	size_t nbatteries;
	struct planet *planets;
	size_t nplanets;
	char f_frames[PATH_MAX + 32];
	struct frame_layout *layouts;
	size_t nlayouts;
	struct rs_accuracy accuracy;
};

static int file_exists(const char *p)
{
	return access(p, R_OK) == 0;
}

const char *rs_db_default_dir(char *buf, size_t n)
{
	const char *env = getenv("ROTORSIZER_DATA");
	char exe[PATH_MAX];
	char probe[PATH_MAX + 64];
	if (env && *env) {
		snprintf(buf, n, "%s", env);
		return buf;
	}
	if (file_exists("data/planets.csv")) {
		snprintf(buf, n, "data");
		return buf;
	}
	ssize_t k = readlink("/proc/self/exe", exe, sizeof exe - 1);
	if (k > 0) {
		exe[k] = '\0';
		char *slash = strrchr(exe, '/');
		if (slash) {
			*slash = '\0';
			snprintf(probe, sizeof probe, "%s/../share/rotorsizer/data/planets.csv", exe);
			if (file_exists(probe)) {
				snprintf(buf, n, "%s/../share/rotorsizer/data", exe);
				return buf;
			}
		}
	}
	snprintf(buf, n, "%s/data", RS_DATADIR_INSTALLED);
	return buf;
}

/* motors.csv and propellers.csv: in data_dir, else next to it (in its
 * parent folder, written without "..": "data" -> "motors.csv"). */
static void find_top_file(char *out, size_t n, const char *dir, const char *name)
{
	snprintf(out, n, "%s/%s", dir, name);
	if (file_exists(out))
		return;
	size_t len = strlen(dir);
	while (len > 1 && dir[len - 1] == '/')
		len--;
	const char *slash = NULL;
	for (size_t i = 0; i < len; i++)
		if (dir[i] == '/')
			slash = dir + i;
	bool dotdot = len >= 2 && strncmp(dir + len - 2, "..", 2) == 0 &&
		      (len == 2 || dir[len - 3] == '/');
	if (dotdot || (len == 1 && dir[0] == '.'))
		snprintf(out, n, "%.*s/../%s", (int)len, dir, name);
	else if (!slash)
		snprintf(out, n, "%s", name);
	else if (slash == dir)
		snprintf(out, n, "/%s", name);
	else
		snprintf(out, n, "%.*s/%s", (int)(slash - dir), dir, name);
}

struct rs_db *rs_db_open(const struct rs_db_paths *paths, struct rs_error *err)
{
	struct rs_db *db = calloc(1, sizeof *db);
	if (!db) {
		rs_error_set(err, RS_ENOMEM, NULL, 0, 0, "out of memory");
		return NULL;
	}
	snprintf(db->data_dir, sizeof db->data_dir, "%s", paths->data_dir);
	snprintf(db->airfoil_dir, sizeof db->airfoil_dir, "%s/airfoils", db->data_dir);
	if (paths->motors)
		snprintf(db->f_motors, sizeof db->f_motors, "%s", paths->motors);
	else
		find_top_file(db->f_motors, sizeof db->f_motors, db->data_dir, "motors.csv");
	if (paths->props)
		snprintf(db->f_props, sizeof db->f_props, "%s", paths->props);
	else
		find_top_file(db->f_props, sizeof db->f_props, db->data_dir, "propellers.csv");
	snprintf(db->f_batteries, sizeof db->f_batteries, "%s",
		 paths->batteries ? paths->batteries : "");
	if (!paths->batteries)
		snprintf(db->f_batteries, sizeof db->f_batteries, "%s/batteries.csv", db->data_dir);
	if (paths->planets)
		snprintf(db->f_planets, sizeof db->f_planets, "%s", paths->planets);
	else
		snprintf(db->f_planets, sizeof db->f_planets, "%s/planets.csv", db->data_dir);

	snprintf(db->f_frames, sizeof db->f_frames, "%s/frames.csv", db->data_dir);
	if (!(db->planets = planet_load(db->f_planets, &db->nplanets, err)))
		goto fail;
	if (!(db->layouts = frame_load(db->f_frames, &db->nlayouts, err)))
		goto fail;
	if (!(db->motors = motor_load(db->f_motors, &db->nmotors, err)))
		goto fail;
	if (!(db->props = prop_load(db->f_props, &db->nprops, err)))
		goto fail;
	if (!(db->batteries = battery_load(db->f_batteries, &db->nbatteries, err)))
		goto fail;
	char acc[PATH_MAX + 64];
	snprintf(acc, sizeof acc, "%s/%s", db->data_dir, ACCURACY_FILE);
	if (accuracy_load(acc, &db->accuracy, err) != RS_OK)
		goto fail;
	return db;
fail:
	rs_db_close(db);
	return NULL;
}

void rs_db_close(struct rs_db *db)
{
	if (!db)
		return;
	free(db->motors);
	free(db->props);
	free(db->batteries);
	free(db->planets);
	free(db->layouts);
	free(db);
}

const char *rs_db_data_dir(const struct rs_db *db) { return db->data_dir; }
const struct rs_accuracy *rs_db_accuracy(const struct rs_db *db) { return &db->accuracy; }
const char *rs_db_airfoil_dir(const struct rs_db *db) { return db->airfoil_dir; }

const char *rs_db_file(const struct rs_db *db, const char *which)
{
	if (strcmp(which, "motors") == 0) return db->f_motors;
	if (strcmp(which, "props") == 0) return db->f_props;
	if (strcmp(which, "batteries") == 0) return db->f_batteries;
	if (strcmp(which, "planets") == 0) return db->f_planets;
	if (strcmp(which, "frames") == 0) return db->f_frames;
	return "";
}

const struct motor *rs_db_motors(const struct rs_db *db, size_t *n) { *n = db->nmotors; return db->motors; }
const struct prop *rs_db_props(const struct rs_db *db, size_t *n) { *n = db->nprops; return db->props; }
const struct battery *rs_db_batteries(const struct rs_db *db, size_t *n) { *n = db->nbatteries; return db->batteries; }
const struct planet *rs_db_planets(const struct rs_db *db, size_t *n) { *n = db->nplanets; return db->planets; }
const struct frame_layout *rs_db_layouts(const struct rs_db *db, size_t *n) { *n = db->nlayouts; return db->layouts; }

const struct frame_layout *rs_db_layout(const struct rs_db *db, const char *id, struct rs_error *err)
{
	const struct frame_layout *l = frame_find(db->layouts, db->nlayouts, id);
	if (!l) {
		char known[512] = "";
		for (size_t i = 0; i < db->nlayouts; i++) {
			size_t len = strlen(known);
			snprintf(known + len, sizeof known - len, "%s%s", i ? ", " : "", db->layouts[i].id);
		}
		rs_error_set(err, RS_ENOTFOUND, NULL, 0, 0, "unknown frame layout '%s' (expected one of: %s)", id, known);
	}
	return l;
}

const struct motor *rs_db_motor(const struct rs_db *db, const char *id, struct rs_error *err)
{
	const struct motor *m = motor_find(db->motors, db->nmotors, id);
	if (!m)
		rs_error_set(err, RS_ENOTFOUND, NULL, 0, 0, "unknown motor '%s' (not among the %zu motors of %s)",
			     id, db->nmotors, db->f_motors);
	return m;
}

const struct prop *rs_db_prop(const struct rs_db *db, const char *id, struct rs_error *err)
{
	const struct prop *p = prop_find(db->props, db->nprops, id);
	if (!p)
		rs_error_set(err, RS_ENOTFOUND, NULL, 0, 0, "unknown propeller '%s' (not among the %zu propellers of %s)",
			     id, db->nprops, db->f_props);
	return p;
}

const struct battery *rs_db_battery(const struct rs_db *db, const char *id, struct rs_error *err)
{
	const struct battery *b = battery_find(db->batteries, db->nbatteries, id);
	if (!b)
		rs_error_set(err, RS_ENOTFOUND, NULL, 0, 0, "unknown battery '%s' (not among the %zu batteries of %s)",
			     id, db->nbatteries, db->f_batteries);
	return b;
}

const struct planet *rs_db_planet(const struct rs_db *db, const char *id, struct rs_error *err)
{
	const struct planet *p = planet_find(db->planets, db->nplanets, id);
	if (!p)
		rs_error_set(err, RS_ENOTFOUND, NULL, 0, 0, "unknown planet '%s' (not among the %zu planets of %s)",
			     id, db->nplanets, db->f_planets);
	return p;
}
