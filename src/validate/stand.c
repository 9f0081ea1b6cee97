/* stand.c: the maker test-stand tables and their test conditions (stand.h). */
#include "stand.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "csvdb.h"

#define IN_M 0.0254
#define FT_M 0.3048
#define G0 9.80665
#define STAND_INDEX "validation/kde/index.csv"

struct stand {
	struct stand_table *tables;
	size_t ntables;
	struct stand_row *rows;
	size_t nrows, cap;
};

const struct prop *stand_find_prop(const struct prop *props, size_t n, double diameter_m,
				   double pitch_m, int blades)
{
	for (size_t i = 0; i < n; i++)
		if (strcmp(props[i].family, STAND_PROP_FAMILY) == 0 && props[i].blades == blades &&
		    fabs(props[i].diameter_m - diameter_m) < 0.05 * IN_M &&
		    fabs(props[i].pitch_m - pitch_m) < 0.05 * IN_M)
			return &props[i];
	return NULL;
}

/* "Temperature: 68 deg F | Elevation: 3500' | ..." -> kelvin and metres. */
static enum rs_status parse_conditions(const char *text, const char *path, long line,
				       double *T_K, double *elev_m, struct rs_error *err)
{
	const char *t = strstr(text, "Temperature:"), *e = strstr(text, "Elevation:");
	double f, ft;
	if (!t || !e || sscanf(t, "Temperature: %lf deg F", &f) != 1 ||
	    sscanf(e, "Elevation: %lf'", &ft) != 1 || !isfinite(f) || !isfinite(ft))
		return rs_error_set(err, RS_EINVAL, path, line, 0,
				    "column 'conditions': no 'Temperature: N deg F' and 'Elevation: N'' in \"%.60s\"",
				    text);
	*T_K = (f - 32.0) * 5.0 / 9.0 + 273.15;
	*elev_m = ft * FT_M;
	return RS_OK;
}

/* The conditions of one table file from index.csv. */
static enum rs_status table_conditions(const struct csvdb *idx, const char *file,
				       struct stand_table *t, struct rs_error *err)
{
	int c_file = csvdb_col(idx, "file", true, err);
	int c_cond = c_file < 0 ? -1 : csvdb_col(idx, "conditions", true, err);
	if (c_cond < 0)
		return err ? err->status : RS_EINVAL;
	const char *base = strrchr(file, '/');
	base = base ? base + 1 : file;
	for (size_t i = 0; i < csvdb_rows(idx); i++)
		if (strcmp(csvdb_str(idx, i, c_file), base) == 0)
			return parse_conditions(csvdb_str(idx, i, c_cond), csvdb_path(idx),
						csvdb_line(idx, i), &t->air_temperature_K,
						&t->elevation_m, err);
	return rs_error_set(err, RS_ENOTFOUND, csvdb_path(idx), 0, 0,
			    "no conditions for test table '%s'", base);
}

static enum rs_status push_row(struct stand *s, const struct stand_row *r, struct rs_error *err)
{
	if (s->nrows == s->cap) {
		size_t cap = s->cap ? 2 * s->cap : 1024;
		struct stand_row *p = realloc(s->rows, cap * sizeof *p);
		if (!p)
			return rs_error_set(err, RS_ENOMEM, NULL, 0, 0, "out of memory");
		s->rows = p;
		s->cap = cap;
	}
	s->rows[s->nrows++] = *r;
	return RS_OK;
}

static enum rs_status read_table(struct stand *s, size_t ti, const char *path,
				 const struct prop *props, size_t nprops, struct rs_error *err)
{
	static const char *const names[] = {"p_over_i_v", "prop_diameter_in", "prop_pitch_in",
					    "prop_blades", "throttle_pct", "current_a",
					    "power_w", "thrust_g", "rpm", "torque_nm"};
	enum { NC = sizeof names / sizeof names[0] };
	int c[NC];
	enum rs_status st = RS_OK;
	struct csvdb *t = csvdb_read(path, err);
	if (!t)
		return err ? err->status : RS_EIO;
	for (int k = 0; k < NC; k++)
		if ((c[k] = csvdb_col(t, names[k], true, err)) < 0) {
			st = RS_ENOTFOUND;
			goto done;
		}
	int c_note = csvdb_col(t, "note", false, NULL);
	s->tables[ti].first = s->nrows;
	for (size_t i = 0; i < csvdb_rows(t); i++) {
		if (csvdb_empty(t, i, c[5]) || csvdb_empty(t, i, c[8]))
			continue; /* "Will exceed equipment limits" */
		struct stand_row r = {.table = ti, .line = csvdb_line(t, i)};
		double d_in, p_in, thr, thrust_g;
		long blades;
		if ((st = csvdb_double(t, i, c[0], true, 0.1, 1000, NAN, &r.volts, err)) ||
		    (st = csvdb_double(t, i, c[1], true, 1, 100, NAN, &d_in, err)) ||
		    (st = csvdb_double(t, i, c[2], true, 0.1, 100, NAN, &p_in, err)) ||
		    (st = csvdb_int(t, i, c[3], true, 1, 8, 0, &blades, err)) ||
		    (st = csvdb_double(t, i, c[4], true, 0, 100, NAN, &thr, err)) ||
		    (st = csvdb_double(t, i, c[5], true, 0, 1e4, NAN, &r.current_a, err)) ||
		    (st = csvdb_double(t, i, c[6], true, 0, 1e6, NAN, &r.power_w, err)) ||
		    (st = csvdb_double(t, i, c[7], true, 0, 1e6, NAN, &thrust_g, err)) ||
		    (st = csvdb_double(t, i, c[8], true, 0, 1e6, NAN, &r.rpm, err)) ||
		    (st = csvdb_double(t, i, c[9], true, 0, 1e4, NAN, &r.torque_Nm, err)))
			goto done;
		r.throttle = thr / 100.0;
		r.thrust_N = thrust_g * 1e-3 * G0;
		r.diameter_m = d_in * IN_M;
		r.pitch_m = p_in * IN_M;
		r.blades = (int)blades;
		r.pi_mismatch = strstr(csvdb_str(t, i, c_note), "P/I differs") != NULL;
		r.prop = stand_find_prop(props, nprops, r.diameter_m, r.pitch_m, r.blades);
		if ((st = push_row(s, &r, err)) != RS_OK)
			goto done;
	}
	s->tables[ti].n = s->nrows - s->tables[ti].first;
done:
	csvdb_free(t);
	return st;
}

struct stand *stand_load(const char *data_dir, const struct motor *motors, size_t nmotors,
			 const struct prop *props, size_t nprops, struct rs_error *err)
{
	char path[1024];
	struct csvdb *idx = NULL;
	struct stand *s = calloc(1, sizeof *s);
	size_t k = 0;
	if (!s) {
		rs_error_set(err, RS_ENOMEM, NULL, 0, 0, "out of memory");
		return NULL;
	}
	for (size_t i = 0; i < nmotors; i++)
		k += motors[i].test_table[0] != '\0';
	if (!(s->tables = calloc(k ? k : 1, sizeof *s->tables))) {
		rs_error_set(err, RS_ENOMEM, NULL, 0, 0, "out of memory");
		goto fail;
	}
	if (snprintf(path, sizeof path, "%s/%s", data_dir, STAND_INDEX) >= (int)sizeof path) {
		rs_error_set(err, RS_EINVAL, NULL, 0, 0, "data path too long");
		goto fail;
	}
	if (!(idx = csvdb_read(path, err)))
		goto fail;
	for (size_t i = 0; i < nmotors; i++) {
		if (!motors[i].test_table[0])
			continue;
		struct stand_table *t = &s->tables[s->ntables];
		snprintf(t->file, sizeof t->file, "%s", motors[i].test_table);
		t->motor = &motors[i];
		if (table_conditions(idx, t->file, t, err) != RS_OK)
			goto fail;
		if (snprintf(path, sizeof path, "%s/%s", data_dir, t->file) >= (int)sizeof path) {
			rs_error_set(err, RS_EINVAL, NULL, 0, 0, "data path too long");
			goto fail;
		}
		if (read_table(s, s->ntables, path, props, nprops, err) != RS_OK)
			goto fail;
		s->ntables++;
	}
	csvdb_free(idx);
	return s;
fail:
	csvdb_free(idx);
	stand_free(s);
	return NULL;
}

void stand_free(struct stand *s)
{
	if (!s)
		return;
	free(s->tables);
	free(s->rows);
	free(s);
}

const struct stand_table *stand_tables(const struct stand *s, size_t *n)
{
	*n = s->ntables;
	return s->tables;
}

const struct stand_row *stand_rows(const struct stand *s, size_t *n)
{
	*n = s->nrows;
	return s->rows;
}

enum rs_status stand_atmosphere(const struct stand_table *t, const struct planet *earth,
				struct atmosphere *out, struct rs_error *err)
{
	struct atmosphere std;
	enum rs_status st = planet_atmosphere(earth, t->elevation_m, 0, &std, err);
	if (st != RS_OK)
		return st;
	return planet_atmosphere(earth, t->elevation_m, t->air_temperature_K - std.T_K, out, err);
}
