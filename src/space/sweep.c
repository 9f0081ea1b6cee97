/* sweep.c: design-space files, enumeration, the parallel sweep, rankings
 * and their outputs (sweep.h, doc/sweep.md). */
#include "sweep.h"

#include <cjson/cJSON.h>
#include <ctype.h>
#include <ini.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#ifdef _OPENMP
#include <omp.h>
#endif
#ifdef RS_MPI
#include <mpi.h>
#endif

#include "csvdb.h"
#include "inilines.h"
#include "jsonout.h"
#include "scenario.h"
#include "units.h"

#define RPM_PER_RAD_S (60.0 / (2.0 * M_PI))
#define CHUNK_TARGET 1024          /* candidates per chunk (whole groups) */
#define CHUNKS_PER_THREAD 8        /* chunks per block and thread */
#define MAX_LIST 64                /* cells, parallel, payloads, altitudes, planets */

static double now_s(void)
{
	struct timespec t;
	clock_gettime(CLOCK_MONOTONIC, &t);
	return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

const char *sweep_objective_name(enum sweep_objective o)
{
	static const char *const names[SWEEP_NOBJ] = {"flight_time", "auw", "hover_power", "rotor_out_margin"};
	return o < SWEEP_NOBJ ? names[o] : "?";
}

/* ---- the space ------------------------------------------------------------ */

void sweep_space_free(struct sweep_space *s)
{
	free(s->motors);
	free(s->props);
	free(s->batteries);
	free(s->layouts);
	free(s->cells);
	free(s->parallel);
	free(s->payloads_kg);
	free(s->altitudes_m);
	free(s->planets);
	memset(s, 0, sizeof *s);
}

uint64_t sweep_size(const struct sweep_space *s)
{
	return (uint64_t)s->npayload * s->nlayout * s->nmotor * s->nprop * s->nbattery * s->ncells *
	       s->nparallel * s->naltitude * s->nplanet;
}

size_t sweep_group(const struct sweep_space *s)
{
	return s->naltitude * s->nplanet;
}

void sweep_decode(const struct sweep_space *s, uint64_t i, struct sweep_digits *d)
{
	d->planet = (size_t)(i % s->nplanet), i /= s->nplanet;
	d->altitude = (size_t)(i % s->naltitude), i /= s->naltitude;
	d->parallel = (size_t)(i % s->nparallel), i /= s->nparallel;
	d->cells = (size_t)(i % s->ncells), i /= s->ncells;
	d->battery = (size_t)(i % s->nbattery), i /= s->nbattery;
	d->prop = (size_t)(i % s->nprop), i /= s->nprop;
	d->motor = (size_t)(i % s->nmotor), i /= s->nmotor;
	d->layout = (size_t)(i % s->nlayout), i /= s->nlayout;
	d->payload = (size_t)i;
}

uint64_t sweep_encode(const struct sweep_space *s, const struct sweep_digits *d)
{
	uint64_t i = d->payload;
	i = i * s->nlayout + d->layout;
	i = i * s->nmotor + d->motor;
	i = i * s->nprop + d->prop;
	i = i * s->nbattery + d->battery;
	i = i * s->ncells + d->cells;
	i = i * s->nparallel + d->parallel;
	i = i * s->naltitude + d->altitude;
	i = i * s->nplanet + d->planet;
	return i;
}

static char *trim_ws(char *s)
{
	while (isspace((unsigned char)*s))
		s++;
	size_t n = strlen(s);
	while (n && isspace((unsigned char)s[n - 1]))
		s[--n] = '\0';
	return s;
}

/* "lo-hi[unit]": the unit of hi applies to lo when lo has none. */
static enum rs_status parse_range(const char *key, const char *text, enum unit_kind kind, double *lo,
				  double *hi, const char *file, int line, struct rs_error *err)
{
	char buf[128], a[128], what[96];
	snprintf(buf, sizeof buf, "%s", text);
	snprintf(what, sizeof what, "filter '%s'", key);
	char *dash = strchr(buf + (buf[0] == '-'), '-');
	if (!dash)
		return rs_error_set(err, RS_EINVAL, file, line, 0, "filter '%s:%s': expected a range LO-HI", key, text);
	*dash = '\0';
	char *l = trim_ws(buf), *h = trim_ws(dash + 1);
	const char *unit = h;
	while (*unit && (isdigit((unsigned char)*unit) || *unit == '.' || *unit == 'e' || *unit == 'E' ||
			 *unit == '+'))
		unit++;
	bool lo_has_unit = false;
	for (const char *p = l; *p; p++)
		if (isalpha((unsigned char)*p) && *p != 'e' && *p != 'E')
			lo_has_unit = true;
	snprintf(a, sizeof a, "%s%s", l, lo_has_unit ? "" : unit);
	struct rs_error e2;
	if (units_parse(a, kind, what, lo, &e2) != RS_OK || units_parse(h, kind, what, hi, &e2) != RS_OK)
		return rs_error_set(err, RS_EINVAL, file, line, 0, "%s", e2.msg);
	if (!(*lo <= *hi))
		return rs_error_set(err, RS_EINVAL, file, line, 0, "filter '%s:%s': the range is empty", key, text);
	return RS_OK;
}

struct filter {
	char key[32];
	double lo, hi;
};

static bool in(double v, const struct filter *f)
{
	return v >= f->lo * (1 - 1e-9) && v <= f->hi * (1 + 1e-9);
}

/* Which filters each selection takes, with their units. */
static const struct {
	const char *what, *key;
	enum unit_kind kind;
} filter_keys[] = {
	{"motors", "kv", UNIT_NONE},        /* rpm/V */
	{"motors", "mass", UNIT_MASS},
	{"motors", "current", UNIT_CURRENT}, /* rated current */
	{"props", "diameter", UNIT_LENGTH},
	{"props", "pitch", UNIT_LENGTH},
	{"props", "blades", UNIT_NONE},
	{"batteries", "cells", UNIT_NONE},
	{"batteries", "capacity", UNIT_NONE}, /* mAh */
	{"batteries", "mass", UNIT_MASS},
	{"batteries", "c", UNIT_NONE},
};

static bool keep(const struct rs_db *db, const char *what, size_t k, const struct filter *f)
{
	size_t n;
	if (strcmp(what, "motors") == 0) {
		const struct motor *m = &rs_db_motors(db, &n)[k];
		if (strcmp(f->key, "kv") == 0)
			return in(m->kv_rad_per_s_per_V * RPM_PER_RAD_S, f);
		if (strcmp(f->key, "mass") == 0)
			return in(m->mass_kg, f);
		return isfinite(m->max_current_a) && in(m->max_current_a, f);
	}
	if (strcmp(what, "props") == 0) {
		const struct prop *p = &rs_db_props(db, &n)[k];
		if (strcmp(f->key, "diameter") == 0)
			return in(p->diameter_m, f);
		if (strcmp(f->key, "pitch") == 0)
			return in(p->pitch_m, f);
		return in(p->blades, f);
	}
	const struct battery *b = &rs_db_batteries(db, &n)[k];
	if (strcmp(f->key, "cells") == 0)
		return in(b->cells, f);
	if (strcmp(f->key, "capacity") == 0)
		return in(b->capacity_Ah * 1000, f);
	if (strcmp(f->key, "mass") == 0)
		return in(b->mass_kg, f);
	return in(b->c_cont, f);
}

static const char *item_id(const struct rs_db *db, const char *what, size_t k)
{
	size_t n;
	if (strcmp(what, "motors") == 0)
		return rs_db_motors(db, &n)[k].id;
	if (strcmp(what, "props") == 0)
		return rs_db_props(db, &n)[k].id;
	if (strcmp(what, "batteries") == 0)
		return rs_db_batteries(db, &n)[k].id;
	if (strcmp(what, "layouts") == 0)
		return rs_db_layouts(db, &n)[k].id;
	return rs_db_planets(db, &n)[k].id;
}

static size_t item_count(const struct rs_db *db, const char *what)
{
	size_t n = 0;
	if (strcmp(what, "motors") == 0)
		rs_db_motors(db, &n);
	else if (strcmp(what, "props") == 0)
		rs_db_props(db, &n);
	else if (strcmp(what, "batteries") == 0)
		rs_db_batteries(db, &n);
	else if (strcmp(what, "layouts") == 0)
		rs_db_layouts(db, &n);
	else
		rs_db_planets(db, &n);
	return n;
}

enum rs_status sweep_space_select(struct sweep_space *s, const struct rs_db *db, const char *what,
				  const char *value, const char *file, int line, struct rs_error *err)
{
	size_t n = item_count(db, what), nsel = 0, nf = 0;
	enum rs_status st = RS_OK;
	bool any_id = false, all = false;
	unsigned char *mark = calloc(n ? n : 1, 1);
	size_t *order = malloc((n ? n : 1) * sizeof *order);
	struct filter f[16];
	char *buf = strdup(value);
	if (!mark || !order || !buf) {
		st = rs_error_set(err, RS_ENOMEM, NULL, 0, 0, "out of memory");
		goto done;
	}
	for (char *save = NULL, *tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
		tok = trim_ws(tok);
		char *colon = strchr(tok, ':');
		if (!*tok)
			continue;
		if (strcmp(tok, "all") == 0) {
			all = true;
		} else if (colon) {
			*colon = '\0';
			char *key = trim_ws(tok);
			int kk = -1;
			for (size_t i = 0; i < sizeof filter_keys / sizeof filter_keys[0]; i++)
				if (strcmp(filter_keys[i].what, what) == 0 && strcmp(filter_keys[i].key, key) == 0)
					kk = (int)i;
			if (kk < 0) {
				char list[128] = "";
				for (size_t i = 0; i < sizeof filter_keys / sizeof filter_keys[0]; i++)
					if (strcmp(filter_keys[i].what, what) == 0) {
						size_t len = strlen(list);
						snprintf(list + len, sizeof list - len, "%s%s", len ? ", " : "", filter_keys[i].key);
					}
				st = rs_error_set(err, RS_EINVAL, file, line, 0, "%s: unknown filter '%s' (expected %s)", what,
						  key, list[0] ? list : "ids only");
				goto done;
			}
			if (nf >= sizeof f / sizeof f[0]) {
				st = rs_error_set(err, RS_EINVAL, file, line, 0, "%s: too many filters", what);
				goto done;
			}
			snprintf(f[nf].key, sizeof f[nf].key, "%s", key);
			if ((st = parse_range(key, colon + 1, filter_keys[kk].kind, &f[nf].lo, &f[nf].hi, file, line, err)) != RS_OK)
				goto done;
			nf++;
		} else {
			size_t k = n;
			for (size_t i = 0; i < n; i++)
				if (strcmp(item_id(db, what, i), tok) == 0)
					k = i;
			if (k == n) {
				st = rs_error_set(err, RS_ENOTFOUND, file, line, 0, "%s: unknown id '%s' (%zu in the database)",
						  what, tok, n);
				goto done;
			}
			if (!mark[k])
				order[nsel++] = k;
			mark[k] = 1;
			any_id = true;
		}
	}
	if (all || !any_id) { /* database order */
		nsel = 0;
		for (size_t i = 0; i < n; i++)
			order[nsel++] = i;
	}
	size_t m = 0;
	for (size_t i = 0; i < nsel; i++) {
		bool ok = true;
		for (size_t j = 0; j < nf && ok; j++)
			ok = keep(db, what, order[i], &f[j]);
		if (ok)
			order[m++] = order[i];
	}
	if (m == 0) {
		st = rs_error_set(err, RS_EINVAL, file, line, 0, "%s: the selection \"%s\" is empty", what, value);
		goto done;
	}
	size_t cnt;
	const void **dst = malloc(m * sizeof *dst);
	if (!dst) {
		st = rs_error_set(err, RS_ENOMEM, NULL, 0, 0, "out of memory");
		goto done;
	}
	for (size_t i = 0; i < m; i++) {
		if (strcmp(what, "motors") == 0)
			dst[i] = &rs_db_motors(db, &cnt)[order[i]];
		else if (strcmp(what, "props") == 0)
			dst[i] = &rs_db_props(db, &cnt)[order[i]];
		else if (strcmp(what, "batteries") == 0)
			dst[i] = &rs_db_batteries(db, &cnt)[order[i]];
		else if (strcmp(what, "layouts") == 0)
			dst[i] = &rs_db_layouts(db, &cnt)[order[i]];
		else
			dst[i] = &rs_db_planets(db, &cnt)[order[i]];
	}
	if (strcmp(what, "motors") == 0)
		free(s->motors), s->motors = (const struct motor **)dst, s->nmotor = m;
	else if (strcmp(what, "props") == 0)
		free(s->props), s->props = (const struct prop **)dst, s->nprop = m;
	else if (strcmp(what, "batteries") == 0)
		free(s->batteries), s->batteries = (const struct battery **)dst, s->nbattery = m;
	else if (strcmp(what, "layouts") == 0)
		free(s->layouts), s->layouts = (const struct frame_layout **)dst, s->nlayout = m;
	else
		free(s->planets), s->planets = (const struct planet **)dst, s->nplanet = m;
done:
	free(mark);
	free(order);
	free(buf);
	return st;
}

/* A comma list of numbers (with units) or of whole numbers. */
static enum rs_status num_list(const char *key, const char *value, enum unit_kind kind, bool whole,
			       double lo, double hi, double **out, size_t *n, const char *file, int line,
			       struct rs_error *err)
{
	double v[MAX_LIST];
	size_t k = 0;
	char buf[1024], what[64];
	snprintf(buf, sizeof buf, "%s", value);
	snprintf(what, sizeof what, "%s", key);
	for (char *save = NULL, *tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
		tok = trim_ws(tok);
		struct rs_error e2;
		if (k >= MAX_LIST)
			return rs_error_set(err, RS_EINVAL, file, line, 0, "%s: at most %d values", key, MAX_LIST);
		if (units_parse(tok, kind, what, &v[k], &e2) != RS_OK)
			return rs_error_set(err, RS_EINVAL, file, line, 0, "%s", e2.msg);
		if ((whole && v[k] != floor(v[k])) || !(v[k] >= lo && v[k] <= hi))
			return rs_error_set(err, RS_EINVAL, file, line, 0, "%s: \"%s\" is not %s in [%g, %g]", key, tok,
					    whole ? "a whole number" : "a value", lo, hi);
		k++;
	}
	if (k == 0)
		return rs_error_set(err, RS_EINVAL, file, line, 0, "%s: the list is empty", key);
	double *a = malloc(k * sizeof *a);
	if (!a)
		return rs_error_set(err, RS_ENOMEM, NULL, 0, 0, "out of memory");
	memcpy(a, v, k * sizeof *a);
	free(*out);
	*out = a;
	*n = k;
	return RS_OK;
}

static enum rs_status int_list(const char *key, const char *value, int lo, int hi, int **out, size_t *n,
			       const char *file, int line, struct rs_error *err)
{
	double *v = NULL;
	enum rs_status st = num_list(key, value, UNIT_NONE, true, lo, hi, &v, n, file, line, err);
	if (st != RS_OK)
		return st;
	int *a = malloc(*n * sizeof *a);
	if (!a) {
		free(v);
		return rs_error_set(err, RS_ENOMEM, NULL, 0, 0, "out of memory");
	}
	for (size_t i = 0; i < *n; i++)
		a[i] = (int)v[i];
	free(v);
	free(*out);
	*out = a;
	return RS_OK;
}

static enum rs_status set_default_lists(struct sweep_space *s, const struct rs_db *db, struct rs_error *err)
{
	enum rs_status st;
	if (!s->motors && (st = sweep_space_select(s, db, "motors", "all", NULL, 0, err)) != RS_OK)
		return st;
	if (!s->props && (st = sweep_space_select(s, db, "props", "all", NULL, 0, err)) != RS_OK)
		return st;
	if (!s->batteries && (st = sweep_space_select(s, db, "batteries", "all", NULL, 0, err)) != RS_OK)
		return st;
	if (!s->layouts && (st = sweep_space_select(s, db, "layouts", "quad-x,hex-x,octo-x", NULL, 0, err)) != RS_OK)
		return st;
	if (!s->planets && (st = sweep_space_select(s, db, "planets", "earth", NULL, 0, err)) != RS_OK)
		return st;
	if (!s->cells && (st = int_list("cells", "0", 0, 0, &s->cells, &s->ncells, NULL, 0, err)) != RS_OK)
		return st;
	if (!s->parallel && (st = int_list("parallel", "1", 1, 1, &s->parallel, &s->nparallel, NULL, 0, err)) != RS_OK)
		return st;
	if (!s->payloads_kg &&
	    (st = num_list("payloads", "0", UNIT_MASS, false, 0, 0, &s->payloads_kg, &s->npayload, NULL, 0, err)) != RS_OK)
		return st;
	if (!s->altitudes_m &&
	    (st = num_list("altitudes", "0", UNIT_LENGTH, false, 0, 0, &s->altitudes_m, &s->naltitude, NULL, 0, err)) != RS_OK)
		return st;
	if (sweep_group(s) > SWEEP_MAX_GROUP)
		return rs_error_set(err, RS_EINVAL, NULL, 0, 0, "altitudes x planets: at most %d, got %zu",
				    SWEEP_MAX_GROUP, sweep_group(s));
	return RS_OK;
}

static void space_init(struct sweep_space *s)
{
	memset(s, 0, sizeof *s);
	eval_limits_default(&s->lim);
	s->top = 10;
	for (int o = 0; o < SWEEP_NOBJ; o++)
		s->objective[o] = true;
}

enum rs_status sweep_space_all(const struct rs_db *db, const char *layouts, struct sweep_space *s,
			       struct rs_error *err)
{
	enum rs_status st;
	space_init(s);
	if (layouts && (st = sweep_space_select(s, db, "layouts", layouts, NULL, 0, err)) != RS_OK)
		return st;
	if ((st = set_default_lists(s, db, err)) != RS_OK)
		sweep_space_free(s);
	return st;
}

/* ---- the space file --------------------------------------------------------- */

struct space_ctx {
	const char *path;
	struct ini_lines lines;
	const struct rs_db *db;
	struct sweep_space *s;
	struct rs_error err;
	bool failed;
};

static enum rs_status parse_bool(const char *key, const char *v, bool *out, const char *file, int line,
				 struct rs_error *err)
{
	if (!strcmp(v, "yes") || !strcmp(v, "true") || !strcmp(v, "1") || !strcmp(v, "on"))
		*out = true;
	else if (!strcmp(v, "no") || !strcmp(v, "false") || !strcmp(v, "0") || !strcmp(v, "off"))
		*out = false;
	else
		return rs_error_set(err, RS_EINVAL, file, line, 0, "%s: expected yes or no, got \"%s\"", key, v);
	return RS_OK;
}

static enum rs_status parse_one(const char *key, const char *v, enum unit_kind kind, double lo, double hi,
				double *out, const char *file, int line, struct rs_error *err)
{
	struct rs_error e2;
	if (units_parse(v, kind, key, out, &e2) != RS_OK)
		return rs_error_set(err, RS_EINVAL, file, line, 0, "%s", e2.msg);
	if (!(*out >= lo && *out <= hi))
		return rs_error_set(err, RS_EINVAL, file, line, 0, "%s: %s is outside [%g, %g]", key, v, lo, hi);
	return RS_OK;
}

static enum rs_status space_entry(struct space_ctx *c, const char *section, const char *name, const char *value,
				  int line)
{
	struct sweep_space *s = c->s;
	const char *f = c->path;
	struct rs_error *err = &c->err;
	if (strcmp(section, "space") == 0) {
		if (!strcmp(name, "name")) {
			snprintf(s->name, sizeof s->name, "%s", value);
			return RS_OK;
		}
		static const char *const sel[] = {"motors", "props", "batteries", "layouts", "planets"};
		for (size_t i = 0; i < 5; i++)
			if (!strcmp(name, sel[i]))
				return sweep_space_select(s, c->db, sel[i], value, f, line, err);
		if (!strcmp(name, "cells")) {
			if (!strcmp(value, "own"))
				return int_list(name, "0", 0, 0, &s->cells, &s->ncells, f, line, err);
			return int_list(name, value, 1, 30, &s->cells, &s->ncells, f, line, err);
		}
		if (!strcmp(name, "parallel"))
			return int_list(name, value, 1, 20, &s->parallel, &s->nparallel, f, line, err);
		if (!strcmp(name, "payloads"))
			return num_list(name, value, UNIT_MASS, false, 0, 1000, &s->payloads_kg, &s->npayload, f, line, err);
		if (!strcmp(name, "altitudes"))
			return num_list(name, value, UNIT_LENGTH, false, -1000, 30000, &s->altitudes_m, &s->naltitude, f,
					line, err);
		if (!strcmp(name, "trims"))
			return parse_bool(name, value, &s->lim.trims, f, line, err);
		return rs_error_set(err, RS_EINVAL, f, line, 0,
				    "[space]: unknown key '%s' (expected name, motors, props, batteries, cells, parallel, layouts, payloads, planets, altitudes, trims)",
				    name);
	}
	if (strcmp(section, "constraints") == 0) {
		struct eval_limits *l = &s->lim;
		if (!strcmp(name, "min_thrust_to_weight"))
			return parse_one(name, value, UNIT_NONE, 0, 100, &l->min_thrust_to_weight, f, line, err);
		if (!strcmp(name, "max_hover_throttle")) {
			char buf[64];
			snprintf(buf, sizeof buf, "%s", value);
			size_t n = strlen(buf);
			bool pct = n && buf[n - 1] == '%';
			if (pct)
				buf[n - 1] = '\0';
			enum rs_status st = parse_one(name, buf, UNIT_NONE, 0, pct ? 100 : 1, &l->max_hover_throttle, f, line, err);
			if (pct)
				l->max_hover_throttle /= 100;
			return st;
		}
		if (!strcmp(name, "min_flight_time"))
			return parse_one(name, value, UNIT_TIME, 0, 1e6, &l->min_flight_time_s, f, line, err);
		if (!strcmp(name, "max_auw"))
			return parse_one(name, value, UNIT_MASS, 0, 1e4, &l->max_auw_kg, f, line, err);
		if (!strcmp(name, "max_span"))
			return parse_one(name, value, UNIT_LENGTH, 0, 100, &l->max_span_m, f, line, err);
		if (!strcmp(name, "max_tip_mach"))
			return parse_one(name, value, UNIT_NONE, 0, 5, &l->max_tip_mach, f, line, err);
		if (!strcmp(name, "current_limits"))
			return parse_bool(name, value, &l->current_limits, f, line, err);
		return rs_error_set(err, RS_EINVAL, f, line, 0,
				    "[constraints]: unknown key '%s' (expected min_thrust_to_weight, max_hover_throttle, min_flight_time, max_auw, max_span, max_tip_mach, current_limits)",
				    name);
	}
	if (strcmp(section, "objectives") == 0) {
		if (!strcmp(name, "top")) {
			double k;
			enum rs_status st = parse_one(name, value, UNIT_NONE, 1, SWEEP_MAX_TOP, &k, f, line, err);
			if (st == RS_OK && k != floor(k))
				st = rs_error_set(err, RS_EINVAL, f, line, 0, "top: expected a whole number, got \"%s\"", value);
			if (st == RS_OK) /* only an in-range value is converted (a fuzzer found 1e252) */
				s->top = (int)k;
			return st;
		}
		if (!strcmp(name, "rank")) {
			char buf[256];
			bool want[SWEEP_NOBJ] = {false, false, false, false};
			snprintf(buf, sizeof buf, "%s", value);
			for (char *save = NULL, *tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
				tok = trim_ws(tok);
				int o = -1;
				for (int k = 0; k < SWEEP_NOBJ; k++)
					if (!strcmp(tok, sweep_objective_name((enum sweep_objective)k)))
						o = k;
				if (o < 0)
					return rs_error_set(err, RS_EINVAL, f, line, 0,
							    "rank: unknown objective '%s' (expected flight_time, auw, hover_power, rotor_out_margin)",
							    tok);
				want[o] = true;
			}
			memcpy(s->objective, want, sizeof want);
			return RS_OK;
		}
		return rs_error_set(err, RS_EINVAL, f, line, 0, "[objectives]: unknown key '%s' (expected top, rank)", name);
	}
	return rs_error_set(err, RS_EINVAL, f, line, 0,
			    "unknown section [%s] (expected [space], [constraints], [objectives])", section);
}

static int on_space_entry(void *user, const char *section, const char *name, const char *value)
{
	struct space_ctx *c = user;
	if (c->failed)
		return 0;
	if (ini_lines_key(&c->lines, section, name, c->path, &c->err) != RS_OK ||
	    space_entry(c, section, name, value, c->lines.line) != RS_OK) {
		c->failed = true;
		return 0;
	}
	return 1;
}

enum rs_status sweep_space_load(const char *path, const struct rs_db *db, struct sweep_space *s,
				struct rs_error *err)
{
	struct space_ctx c;
	memset(&c, 0, sizeof c);
	space_init(s);
	c.path = path;
	c.db = db;
	c.s = s;
	FILE *f = fopen(path, "r");
	if (!f)
		return rs_error_set(err, RS_EIO, path, 0, 0, "cannot open the space file");
	ini_lines_init(&c.lines, f);
	int line = ini_parse_stream(ini_lines_read, &c.lines, on_space_entry, &c);
	fclose(f);
	enum rs_status st = RS_OK;
	if (c.failed) {
		if (err)
			*err = c.err;
		st = c.err.status;
	} else if (c.lines.too_long) {
		st = ini_lines_check(&c.lines, path, err);
	} else if (line != 0) {
		st = rs_error_set(err, RS_EINVAL, path, line, 0, "malformed line (expected 'key = value' or '[section]')");
	} else {
		st = set_default_lists(s, db, err);
		if (st != RS_OK && err && !err->file[0]) {
			char msg[sizeof err->msg];
			snprintf(msg, sizeof msg, "%s", err->msg);
			rs_error_set(err, st, path, 0, 0, "%.900s", msg);
		}
	}
	if (st != RS_OK)
		sweep_space_free(s);
	return st;
}

/* ---- rankings ----------------------------------------------------------------- */

struct ranking {
	int n;
	uint64_t *index;                /* [top] */
	struct eval_result *group;      /* [top][G] */
};

struct pareto_entry {
	uint64_t index;
	struct eval_result r;
};

struct pareto {
	size_t n, cap;
	struct pareto_entry *e;
};

struct sweep {
	struct sweep_space s;           /* a shallow copy (the caller owns the lists) */
	const struct rs_db *db;
	struct eval_env *envs;          /* [prop][altitude][planet] */
	const struct eval_env **envp;   /* pointers to the same */
	size_t G;
	struct ranking *rank;           /* [objective][planet] */
	struct pareto *par;             /* [planet] */
	struct sweep_stats st;
	uint64_t next;                  /* first index not yet written */
	uint64_t begin, end;            /* the range of the last sweep_run */
	struct sweep_check *checks;     /* sweep_run_checks */
	size_t nchecks;
	enum sweep_objective check_obj;
};

static size_t member_of(const struct sweep *w, uint64_t index)
{
	return (size_t)(index % w->G);
}

/* The objective's value, larger is better; NAN when not ranked. */
static double objective_key(enum sweep_objective o, const struct eval_result *r)
{
	if (r->reason != EVAL_PASS)
		return NAN;
	switch (o) {
	case SWEEP_FLIGHT_TIME: return r->flight_time_hover_s;
	case SWEEP_AUW: return -r->auw_kg;
	case SWEEP_HOVER_POWER: return -r->hover_power_w;
	case SWEEP_ROTOR_OUT: return r->stage == 3 ? r->rotor_out_margin : (double)NAN;
	case SWEEP_NOBJ: break;
	}
	return NAN;
}

static void rank_offer(struct sweep *w, struct ranking *rk, enum sweep_objective o, uint64_t index, size_t member,
		       const struct eval_result *group)
{
	double v = objective_key(o, &group[member]);
	int K = w->s.top;
	size_t G = w->G;
	if (!isfinite(v))
		return;
	/* position: after every entry at least as good (ties: lower index first,
	 * and indices arrive in increasing order) */
	int pos = rk->n;
	while (pos > 0 && objective_key(o, &rk->group[(size_t)(pos - 1) * G + member_of(w, rk->index[pos - 1])]) < v)
		pos--;
	if (pos >= K)
		return;
	int last = rk->n < K ? rk->n : K - 1;
	memmove(&rk->index[pos + 1], &rk->index[pos], (size_t)(last - pos) * sizeof *rk->index);
	memmove(&rk->group[(size_t)(pos + 1) * G], &rk->group[(size_t)pos * G], (size_t)(last - pos) * G * sizeof *rk->group);
	rk->index[pos] = index;
	memcpy(&rk->group[(size_t)pos * G], group, G * sizeof *group);
	if (rk->n < K)
		rk->n++;
}

static bool dominates(const struct eval_result *a, const struct eval_result *b, bool margin)
{
	bool ge = a->flight_time_hover_s >= b->flight_time_hover_s && a->auw_kg <= b->auw_kg &&
		  (!margin || a->rotor_out_margin >= b->rotor_out_margin);
	bool gt = a->flight_time_hover_s > b->flight_time_hover_s || a->auw_kg < b->auw_kg ||
		  (margin && a->rotor_out_margin > b->rotor_out_margin);
	return ge && gt;
}

static bool pareto_offer(struct pareto *p, uint64_t index, const struct eval_result *r, bool margin)
{
	if (r->reason != EVAL_PASS || !isfinite(r->flight_time_hover_s) || (margin && !isfinite(r->rotor_out_margin)))
		return true;
	for (size_t i = 0; i < p->n; i++)
		if (dominates(&p->e[i].r, r, margin))
			return true;
	size_t m = 0;
	for (size_t i = 0; i < p->n; i++)
		if (!dominates(r, &p->e[i].r, margin))
			p->e[m++] = p->e[i];
	p->n = m;
	if (p->n == p->cap) {
		size_t cap = p->cap ? 2 * p->cap : 64;
		struct pareto_entry *e = realloc(p->e, cap * sizeof *e);
		if (!e)
			return false;
		p->e = e;
		p->cap = cap;
	}
	p->e[p->n].index = index;
	p->e[p->n].r = *r;
	p->n++;
	return true;
}

/* ---- the sweep ------------------------------------------------------------------ */

void sweep_free(struct sweep *w)
{
	if (!w)
		return;
	size_t ne = w->s.nprop * w->G;
	if (w->envs)
		for (size_t i = 0; i < ne; i++)
			eval_env_free(&w->envs[i]);
	free(w->envs);
	free(w->envp);
	if (w->rank)
		for (size_t i = 0; i < SWEEP_NOBJ * w->s.nplanet; i++) {
			free(w->rank[i].index);
			free(w->rank[i].group);
		}
	free(w->rank);
	if (w->par)
		for (size_t i = 0; i < w->s.nplanet; i++)
			free(w->par[i].e);
	free(w->par);
	free(w->checks);
	free(w);
}

struct sweep *sweep_create(const struct sweep_space *s, const struct rs_db *db, int threads,
			   struct rs_error *err)
{
	struct sweep *w = calloc(1, sizeof *w);
	if (!w) {
		rs_error_set(err, RS_ENOMEM, NULL, 0, 0, "out of memory");
		return NULL;
	}
	w->s = *s;
	w->db = db;
	w->G = sweep_group(s);
	size_t ne = s->nprop * w->G;
	w->envs = calloc(ne, sizeof *w->envs);
	w->envp = calloc(ne, sizeof *w->envp);
	w->rank = calloc(SWEEP_NOBJ * s->nplanet, sizeof *w->rank);
	w->par = calloc(s->nplanet, sizeof *w->par);
	if (!w->envs || !w->envp || !w->rank || !w->par)
		goto nomem;
	for (size_t i = 0; i < SWEEP_NOBJ * s->nplanet; i++) {
		w->rank[i].index = calloc((size_t)s->top, sizeof *w->rank[i].index);
		w->rank[i].group = calloc((size_t)s->top * w->G, sizeof *w->rank[i].group);
		if (!w->rank[i].index || !w->rank[i].group)
			goto nomem;
	}
	w->st.size = sweep_size(s);
	/* One blade-element model per prop, tabulated at every (altitude,
	 * planet); props in parallel, the first failure reported. */
	int failed = 0;
	struct rs_error first;
	rs_error_clear(&first);
	long np = (long)s->nprop;
	(void)threads;
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads > 0 ? threads : 1)
	for (long k = 0; k < np; k++) {
		struct rs_error e;
		rs_error_clear(&e);
		const struct prop *p = s->props[k];
		struct prop_model *src = prop_model_create(p, "bemt", rs_db_airfoil_dir(db), &e);
		bool ok = src != NULL;
		for (size_t a = 0; ok && a < s->naltitude; a++)
			for (size_t q = 0; ok && q < s->nplanet; q++) {
				size_t i = (size_t)k * w->G + a * s->nplanet + q;
				ok = eval_env_init(&w->envs[i], p, src, s->planets[q], s->altitudes_m[a], NAN, &e) == RS_OK;
				w->envp[i] = &w->envs[i];
			}
		prop_model_free(src);
		if (!ok) {
#pragma omp critical
			{
				if (!failed) {
					failed = 1;
					first = e;
				}
			}
		}
	}
	if (failed) {
		if (err)
			*err = first;
		sweep_free(w);
		return NULL;
	}
	return w;
nomem:
	rs_error_set(err, RS_ENOMEM, NULL, 0, 0, "out of memory");
	sweep_free(w);
	return NULL;
}

void sweep_candidate(const struct sweep *w, uint64_t index, struct eval_candidate *c)
{
	const struct sweep_space *s = &w->s;
	struct sweep_digits d;
	sweep_decode(s, index, &d);
	size_t g = d.prop * w->G;
	c->layout = s->layouts[d.layout];
	c->motor = s->motors[d.motor];
	c->battery = s->batteries[d.battery];
	c->cells = s->cells[d.cells];
	c->parallel = s->parallel[d.parallel];
	c->payload_kg = s->payloads_kg[d.payload];
	c->env = w->envp[g + d.altitude * s->nplanet + d.planet];
	c->group = w->envp + g;
	c->ngroup = (int)w->G;
}

const struct sweep_stats *sweep_stats(const struct sweep *w)
{
	return &w->st;
}

/* ---- CSV ---------------------------------------------------------------------------- */

static void num(FILE *f, double v)
{
	if (isfinite(v))
		fprintf(f, ",%.6g", v);
	else
		fputc(',', f);
}

static void quoted(FILE *f, const char *s)
{
	fputs(",\"", f);
	for (; *s; s++) {
		if (*s == '"')
			fputc('"', f);
		fputc(*s, f);
	}
	fputc('"', f);
}

#define CSV_HEADER                                                                                      \
	"index,vehicle,planet,altitude_m,layout,rotors,motor,prop,battery,cells,parallel,payload_kg,"  \
	"status,stage,reason,message,auw_kg,span_m,esc_rating_a,static_tw_bound,thrust_to_weight,"     \
	"max_motor_current_a,max_battery_current_a,max_tip_mach,hover_throttle,hover_rpm,"             \
	"hover_power_w,hover_current_a,flight_time_hover_min,flight_time_mixed_min,max_payload_kg,"    \
	"max_tilt_deg,climb_rate_mps,max_speed_mps,hover_acai_n,rotor_out_margin,rotor_out_controllable"

void sweep_csv_header(FILE *f)
{
	fputs(CSV_HEADER "\n", f);
}

static void row_fields(FILE *f, const struct sweep *w, uint64_t index, const struct eval_result *r)
{
	struct eval_candidate c;
	sweep_candidate(w, index, &c);
	fprintf(f, "%llu,%llu,%s", (unsigned long long)index, (unsigned long long)(index / w->G), c.env->planet->id);
	num(f, c.env->altitude_m);
	fprintf(f, ",%s,%d,%s,%s,%s,%d,%d", c.layout->id, c.layout->n, c.motor->id, c.env->prop->id, c.battery->id,
		r->ns, r->np);
	num(f, c.payload_kg);
	fprintf(f, ",%s,%d,%s", r->reason == EVAL_PASS ? "pass" : "reject", r->stage, eval_reason_code(r->reason));
	quoted(f, r->msg);
	double v[] = {r->auw_kg, r->span_m, r->esc_rating_a, r->static_tw_bound, r->thrust_to_weight,
		      r->max_motor_current_a, r->max_battery_current_a, r->max_tip_mach, r->hover_throttle,
		      r->hover_rpm, r->hover_power_w, r->hover_current_a, r->flight_time_hover_s / 60,
		      r->flight_time_mixed_s / 60, r->max_payload_kg, r->max_tilt_deg, r->climb_rate_mps,
		      r->max_speed_mps, r->hover_acai_N, r->rotor_out_margin};
	for (size_t k = 0; k < sizeof v / sizeof v[0]; k++)
		num(f, v[k]);
	if (r->stage == 3 && r->reason == EVAL_PASS)
		fprintf(f, ",%d", r->rotor_out_controllable);
	else
		fputc(',', f);
}

void sweep_csv_row(FILE *f, const struct sweep *w, uint64_t index, const struct eval_result *r)
{
	row_fields(f, w, index, r);
	fputc('\n', f);
}

/* ---- checkpoints ---------------------------------------------------------------------- */

#define CKPT_MAGIC 0x52535357u /* "RSSW" */
#define CKPT_VERSION 1u

struct ckpt_head {
	uint32_t magic, version;
	uint64_t size, begin, end, next;
	uint64_t csv_bytes;
	uint64_t G, nplanet, top, result_bytes;
};

static bool ckpt_write(const struct sweep *w, FILE *f, uint64_t begin, uint64_t end, uint64_t csv_bytes);

static enum rs_status ckpt_save(const struct sweep *w, const char *path, uint64_t begin, uint64_t end,
				uint64_t csv_bytes, struct rs_error *err)
{
	char tmp[4096];
	snprintf(tmp, sizeof tmp, "%s.tmp-%ld", path, (long)getpid());
	FILE *f = fopen(tmp, "wb");
	if (!f)
		return rs_error_set(err, RS_EIO, path, 0, 0, "cannot write the checkpoint");
	bool ok = ckpt_write(w, f, begin, end, csv_bytes);
	ok = fflush(f) == 0 && fsync(fileno(f)) == 0 && ok;
	ok = fclose(f) == 0 && ok;
	if (!ok || rename(tmp, path) != 0) {
		remove(tmp);
		return rs_error_set(err, RS_EIO, path, 0, 0, "cannot write the checkpoint");
	}
	return RS_OK;
}

static bool ckpt_write(const struct sweep *w, FILE *f, uint64_t begin, uint64_t end, uint64_t csv_bytes)
{
	struct ckpt_head h = {CKPT_MAGIC, CKPT_VERSION, w->st.size, begin, end, w->next, csv_bytes, w->G,
			      w->s.nplanet, (uint64_t)w->s.top, sizeof(struct eval_result)};
	bool ok = fwrite(&h, sizeof h, 1, f) == 1 && fwrite(&w->st, sizeof w->st, 1, f) == 1;
	for (size_t i = 0; ok && i < SWEEP_NOBJ * w->s.nplanet; i++) {
		const struct ranking *rk = &w->rank[i];
		ok = fwrite(&rk->n, sizeof rk->n, 1, f) == 1 &&
		     fwrite(rk->index, sizeof *rk->index, (size_t)w->s.top, f) == (size_t)w->s.top &&
		     fwrite(rk->group, sizeof *rk->group, (size_t)w->s.top * w->G, f) == (size_t)w->s.top * w->G;
	}
	for (size_t i = 0; ok && i < w->s.nplanet; i++)
		ok = fwrite(&w->par[i].n, sizeof w->par[i].n, 1, f) == 1 &&
		     fwrite(w->par[i].e, sizeof *w->par[i].e, w->par[i].n, f) == w->par[i].n;
	return ok;
}

static enum rs_status ckpt_load(struct sweep *w, const char *path, uint64_t begin, uint64_t end,
				uint64_t *csv_bytes, struct rs_error *err)
{
	FILE *f = fopen(path, "rb");
	if (!f)
		return rs_error_set(err, RS_EIO, path, 0, 0, "cannot open the checkpoint");
	struct ckpt_head h;
	enum rs_status st = RS_OK;
	bool ok = fread(&h, sizeof h, 1, f) == 1;
	if (!ok || h.magic != CKPT_MAGIC || h.version != CKPT_VERSION || h.size != w->st.size || h.begin != begin ||
	    h.end != end || h.G != w->G || h.nplanet != w->s.nplanet || h.top != (uint64_t)w->s.top ||
	    h.result_bytes != sizeof(struct eval_result)) {
		st = rs_error_set(err, RS_EINVAL, path, 0, 0, "the checkpoint is not of this sweep (space, range or top differ)");
		goto done;
	}
	ok = fread(&w->st, sizeof w->st, 1, f) == 1;
	for (size_t i = 0; ok && i < SWEEP_NOBJ * w->s.nplanet; i++) {
		struct ranking *rk = &w->rank[i];
		ok = fread(&rk->n, sizeof rk->n, 1, f) == 1 &&
		     fread(rk->index, sizeof *rk->index, (size_t)w->s.top, f) == (size_t)w->s.top &&
		     fread(rk->group, sizeof *rk->group, (size_t)w->s.top * w->G, f) == (size_t)w->s.top * w->G;
	}
	for (size_t i = 0; ok && i < w->s.nplanet; i++) {
		size_t n;
		ok = fread(&n, sizeof n, 1, f) == 1;
		if (ok && n > w->par[i].cap) {
			struct pareto_entry *e = realloc(w->par[i].e, n * sizeof *e);
			ok = e != NULL;
			if (ok)
				w->par[i].e = e, w->par[i].cap = n;
		}
		ok = ok && fread(w->par[i].e, sizeof *w->par[i].e, n, f) == n;
		w->par[i].n = ok ? n : 0;
	}
	if (!ok) {
		st = rs_error_set(err, RS_EIO, path, 0, 0, "the checkpoint is truncated");
		goto done;
	}
	w->next = h.next;
	*csv_bytes = h.csv_bytes;
done:
	fclose(f);
	return st;
}

/* ---- running ----------------------------------------------------------------------------- */

static void account(struct sweep *w, uint64_t index, const struct eval_result *r, const struct eval_result *group,
		    bool *ok)
{
	struct sweep_stats *st = &w->st;
	size_t planet = (size_t)(index % w->s.nplanet);
	st->evaluated++;
	st->reasons[r->reason]++;
	st->stage[r->stage]++;
	if (r->reason == EVAL_PASS)
		st->passed++;
	for (int o = 0; o < SWEEP_NOBJ; o++)
		if (w->s.objective[o])
			rank_offer(w, &w->rank[(size_t)o * w->s.nplanet + planet], (enum sweep_objective)o, index,
				   member_of(w, index), group);
	if (!pareto_offer(&w->par[planet], index, r, w->s.lim.trims))
		*ok = false;
}

/* Evaluate [b0, b0 + n) into out[0..n), chunks in parallel. */
static void eval_range(const struct sweep *w, uint64_t b0, uint64_t n, struct eval_result *out, int threads,
		       uint64_t chunk)
{
	long nchunks = (long)((n + chunk - 1) / chunk);
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
	for (long k = 0; k < nchunks; k++) {
		uint64_t c0 = (uint64_t)k * chunk, c1 = c0 + chunk < n ? c0 + chunk : n;
		for (uint64_t i = c0; i < c1; i++) {
			struct eval_candidate c;
			sweep_candidate(w, b0 + i, &c);
			eval_run(&c, &w->s.lim, &out[i]);
		}
	}
}

#ifdef RS_MPI
/* A block [b0, b0 + n) split among the ranks as shards split the space:
 * rank r takes the whole vehicles [V r / R, V (r + 1) / R) of the block's V. */
static void mpi_piece(const struct sweep *w, uint64_t n, int r, int nranks, uint64_t *p0, uint64_t *p1)
{
	uint64_t V = n / w->G;
	*p0 = V * (uint64_t)r / (uint64_t)nranks * w->G;
	*p1 = V * (uint64_t)(r + 1) / (uint64_t)nranks * w->G;
}

/* Rank 0 tells the ranks the next block (n 0: the end), evaluates its piece
 * and gathers theirs into buf in index order. The results go as bytes: the
 * ranks run the same binary (as the checkpoint assumes). */
static enum rs_status mpi_block(struct sweep *w, uint64_t b0, uint64_t n, struct eval_result *buf, int threads,
				uint64_t chunk, struct rs_error *err)
{
	int nranks;
	MPI_Comm_size(MPI_COMM_WORLD, &nranks);
	unsigned long long msg[2] = {b0, n};
	MPI_Bcast(msg, 2, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
	int *counts = malloc(2 * (size_t)nranks * sizeof *counts);
	if (!counts)
		return rs_error_set(err, RS_ENOMEM, NULL, 0, 0, "out of memory");
	int *displs = counts + nranks;
	for (int r = 0; r < nranks; r++) {
		uint64_t p0, p1;
		mpi_piece(w, n, r, nranks, &p0, &p1);
		counts[r] = (int)((p1 - p0) * sizeof *buf);
		displs[r] = (int)(p0 * sizeof *buf);
	}
	uint64_t p0, p1;
	mpi_piece(w, n, 0, nranks, &p0, &p1);
	eval_range(w, b0 + p0, p1 - p0, buf + p0, threads, chunk);
	int rc = MPI_Gatherv(MPI_IN_PLACE, 0, MPI_BYTE, buf, counts, displs, MPI_BYTE, 0, MPI_COMM_WORLD);
	free(counts);
	return rc == MPI_SUCCESS ? RS_OK : rs_error_set(err, RS_EIO, NULL, 0, 0, "MPI_Gatherv failed (%d)", rc);
}

static void mpi_done(struct sweep *w)
{
	(void)w;
	unsigned long long msg[2] = {0, 0};
	MPI_Bcast(msg, 2, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
}

/* Ranks other than 0: evaluate their piece of each block until told the end. */
static enum rs_status mpi_worker(struct sweep *w, int rank, int nranks, int threads, uint64_t chunk,
				 struct rs_error *err)
{
	struct eval_result *buf = NULL;
	uint64_t cap = 0;
	enum rs_status st = RS_OK;
	for (;;) {
		unsigned long long msg[2];
		MPI_Bcast(msg, 2, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
		if (msg[1] == 0)
			break;
		uint64_t p0, p1;
		mpi_piece(w, msg[1], rank, nranks, &p0, &p1);
		if (p1 - p0 > cap) {
			struct eval_result *b = realloc(buf, (p1 - p0) * sizeof *b);
			if (!b) { /* cannot evaluate: the run cannot go on */
				st = rs_error_set(err, RS_ENOMEM, NULL, 0, 0, "out of memory (rank %d)", rank);
				MPI_Abort(MPI_COMM_WORLD, 1);
				break;
			}
			buf = b, cap = p1 - p0;
		}
		eval_range(w, msg[0] + p0, p1 - p0, buf, threads, chunk);
		MPI_Gatherv(buf, (int)((p1 - p0) * sizeof *buf), MPI_BYTE, NULL, NULL, NULL, MPI_BYTE, 0, MPI_COMM_WORLD);
	}
	free(buf);
	return st;
}
#else
static enum rs_status mpi_block(struct sweep *w, uint64_t b0, uint64_t n, struct eval_result *buf, int threads,
				uint64_t chunk, struct rs_error *err)
{
	(void)w, (void)b0, (void)n, (void)buf, (void)threads, (void)chunk;
	return rs_error_set(err, RS_EINVAL, NULL, 0, 0, "built without MPI");
}

static void mpi_done(struct sweep *w)
{
	(void)w;
}
#endif

enum rs_status sweep_run(struct sweep *w, const struct sweep_run_opts *o, struct rs_error *err)
{
	uint64_t size = w->st.size, G = w->G;
	uint64_t begin = o->begin / G * G, end = o->end ? o->end : size;
	if (end > size)
		end = size;
	end = (end + G - 1) / G * G;
	if (end > size)
		end = size;
	int threads = o->threads > 0 ? o->threads : 1, nranks = 1;
	uint64_t chunk = G * (CHUNK_TARGET / G > 0 ? CHUNK_TARGET / G : 1);
	enum rs_status st = RS_OK;
	if (o->mpi) {
#ifdef RS_MPI
		int rank = 0;
		MPI_Comm_rank(MPI_COMM_WORLD, &rank);
		MPI_Comm_size(MPI_COMM_WORLD, &nranks);
		if (rank != 0)
			return mpi_worker(w, rank, nranks, threads, chunk, err);
#else
		return rs_error_set(err, RS_EINVAL, NULL, 0, 0, "built without MPI (make MPI=1)");
#endif
	}
	uint64_t block = chunk * (uint64_t)(CHUNKS_PER_THREAD * threads) * (uint64_t)nranks;
	double t0 = now_s(), last_ckpt = t0, last_prog = 0, base_s = 0;
	uint64_t base_n = 0;
	struct eval_result *buf = NULL;
	bool ok = true, tty = o->progress && isatty(STDERR_FILENO);
	w->next = begin;
	w->begin = begin;
	w->end = end;
	if (o->resume && o->checkpoint) {
		uint64_t bytes = 0;
		if ((st = ckpt_load(w, o->checkpoint, begin, end, &bytes, err)) != RS_OK)
			goto out;
		if (o->csv) {
			fflush(o->csv);
			if (ftruncate(fileno(o->csv), (off_t)bytes) != 0 || fseeko(o->csv, (off_t)bytes, SEEK_SET) != 0) {
				st = rs_error_set(err, RS_EIO, NULL, 0, 0, "cannot truncate the CSV to the checkpoint");
				goto out;
			}
		}
		base_s = w->st.seconds;
		base_n = w->st.evaluated;
	} else if (o->csv) {
		sweep_csv_header(o->csv);
	}
	if (!(buf = malloc(block * sizeof *buf))) {
		st = rs_error_set(err, RS_ENOMEM, NULL, 0, 0, "out of memory");
		goto out;
	}
	w->st.stopped = false;
	while (w->next < end) {
		uint64_t b0 = w->next, n = end - b0 < block ? end - b0 : block;
		if (nranks > 1) {
			if ((st = mpi_block(w, b0, n, buf, threads, chunk, err)) != RS_OK)
				break;
		} else {
			eval_range(w, b0, n, buf, threads, chunk);
		}
		for (uint64_t i = 0; i < n; i++) {
			uint64_t idx = b0 + i;
			if (o->csv)
				sweep_csv_row(o->csv, w, idx, &buf[i]);
			account(w, idx, &buf[i], &buf[i - idx % G], &ok);
		}
		w->next = b0 + n;
		double t = now_s();
		w->st.seconds = base_s + (t - t0);
		if (!ok) {
			st = rs_error_set(err, RS_ENOMEM, NULL, 0, 0, "out of memory (Pareto front)");
			break;
		}
		if (o->csv && ferror(o->csv)) {
			st = rs_error_set(err, RS_EIO, NULL, 0, 0, "cannot write the CSV stream");
			break;
		}
		bool stop = o->stop && *o->stop;
		if (o->checkpoint && (t - last_ckpt >= o->checkpoint_s || stop || w->next >= end)) {
			uint64_t bytes = 0;
			if (o->csv) {
				if (fflush(o->csv) != 0 || fsync(fileno(o->csv)) != 0) {
					st = rs_error_set(err, RS_EIO, NULL, 0, 0, "cannot write the CSV stream");
					break;
				}
				bytes = (uint64_t)ftello(o->csv);
			}
			if ((st = ckpt_save(w, o->checkpoint, begin, end, bytes, err)) != RS_OK)
				break;
			last_ckpt = t;
		}
		if (tty && (t - last_prog > 0.5 || w->next >= end)) {
			double done = (double)(w->next - begin), rate = (double)(w->st.evaluated - base_n) / (t - t0);
			fprintf(stderr, "\rsweep: %llu/%llu (%.1f %%), %.0f/s, ETA %.0f s   ",
				(unsigned long long)(w->next - begin), (unsigned long long)(end - begin),
				100.0 * done / (double)(end - begin), rate, rate > 0 ? (double)(end - w->next) / rate : 0.0);
			if (w->next >= end)
				fputc('\n', stderr);
			last_prog = t;
		}
		if (stop) {
			w->st.stopped = w->next < end;
			if (tty)
				fputc('\n', stderr);
			break;
		}
	}
out:
	free(buf);
	if (nranks > 1) /* the other ranks stop too */
		mpi_done(w);
	return st;
}

int sweep_top(const struct sweep *w, enum sweep_objective o, size_t planet, const uint64_t **index,
	      const struct eval_result **result)
{
	const struct ranking *rk = &w->rank[(size_t)o * w->s.nplanet + planet];
	*index = rk->index;
	*result = rk->group;
	return rk->n;
}

const struct eval_result *sweep_top_group(const struct sweep *w, enum sweep_objective o, size_t planet, int k)
{
	return &w->rank[(size_t)o * w->s.nplanet + planet].group[(size_t)k * w->G];
}

/* ---- closed-loop checks of the top K -------------------------------------------------- */

static enum sweep_objective first_objective(const struct sweep *w)
{
	for (int o = 0; o < SWEEP_NOBJ; o++)
		if (w->s.objective[o])
			return (enum sweep_objective)o;
	return SWEEP_FLIGHT_TIME;
}

/* One candidate's checks into out[0..SWEEP_CHECK_MAX_SCENARIOS): the set of
 * `rotorsizer check` (cli.c): hover, climb, the largest tilt held in steady
 * level flight (the maximum-speed trim's, when above 1 deg), every rotor out.
 * Returns the number of scenarios. */
static int check_one(const struct sweep *w, uint64_t index, size_t planet, int rank, struct sweep_check *out)
{
	struct eval_candidate c;
	struct design_build b;
	struct rs_error err;
	struct scenario sc[SWEEP_CHECK_MAX_SCENARIOS];
	int ns = 0;
	rs_error_clear(&err);
	sweep_candidate(w, index, &c);
	memset(out, 0, sizeof *out);
	out->index = index, out->planet = planet, out->rank = rank;
	if (eval_build(&c, &b, &err) != RS_OK) {
		snprintf(out->scenario, sizeof out->scenario, "build");
		snprintf(out->verdict, sizeof out->verdict, "error");
		snprintf(out->detail, sizeof out->detail, "%.150s", err.msg);
		out->altitude_loss_m = out->max_tilt_deg = out->final_yaw_rate_dps = out->climb_rate_mps = NAN;
		return 1;
	}
	struct trim_case tc;
	struct trim_result tr;
	trim_case_parse("max-speed", &tc, NULL, NULL, NULL);
	trim_solve(&b.tv, &tc, &tr, &err);
	scenario_parse("hover", &sc[ns++], &err);
	scenario_parse("climb", &sc[ns++], &err);
	if (tr.trimmed && tr.tilt_deg > 1) {
		char name[40];
		snprintf(name, sizeof name, "tilt:%.1f", floor(10 * tr.tilt_deg) / 10);
		scenario_parse(name, &sc[ns++], &err);
	}
	for (int i = 0; i < b.veh.n && ns < SWEEP_CHECK_MAX_SCENARIOS; i++) {
		char name[40];
		snprintf(name, sizeof name, "rotor-out:%d", i + 1);
		scenario_parse(name, &sc[ns++], &err);
	}
	for (int k = 0; k < ns; k++) {
		struct sweep_check *o = &out[k];
		struct scenario_result r;
		memset(o, 0, sizeof *o);
		o->index = index, o->planet = planet, o->rank = rank;
		snprintf(o->scenario, sizeof o->scenario, "%s", sc[k].name);
		rs_error_clear(&err);
		if (scenario_run(&b, &sc[k], NULL, &r, &err) != RS_OK) {
			snprintf(o->verdict, sizeof o->verdict, "error");
			snprintf(o->detail, sizeof o->detail, "%.150s", err.msg);
			o->altitude_loss_m = o->max_tilt_deg = o->final_yaw_rate_dps = o->climb_rate_mps = NAN;
			continue;
		}
		snprintf(o->verdict, sizeof o->verdict, "%s", r.verdict);
		snprintf(o->detail, sizeof o->detail, "%.150s", r.detail);
		o->altitude_loss_m = r.m.altitude_loss_m;
		o->max_tilt_deg = r.m.max_tilt_deg;
		o->final_yaw_rate_dps = r.m.final_yaw_rate_dps;
		o->climb_rate_mps = r.m.climb_rate_mps;
		o->crashed = r.m.crashed;
	}
	return ns;
}

enum rs_status sweep_run_checks(struct sweep *w, int k, int threads, struct rs_error *err)
{
	free(w->checks);
	w->checks = NULL;
	w->nchecks = 0;
	w->check_obj = first_objective(w);
	if (k > w->s.top)
		k = w->s.top;
	if (k <= 0)
		return RS_OK;
	size_t np = w->s.nplanet, nj = 0;
	uint64_t *job_index = malloc(np * (size_t)k * sizeof *job_index);
	size_t *job_planet = malloc(np * (size_t)k * sizeof *job_planet);
	int *job_rank = malloc(np * (size_t)k * sizeof *job_rank), *job_n = calloc(np * (size_t)k, sizeof *job_n);
	struct sweep_check *slots = malloc(np * (size_t)k * SWEEP_CHECK_MAX_SCENARIOS * sizeof *slots);
	enum rs_status st = RS_OK;
	if (!job_index || !job_planet || !job_rank || !job_n || !slots) {
		st = rs_error_set(err, RS_ENOMEM, NULL, 0, 0, "out of memory");
		goto done;
	}
	for (size_t p = 0; p < np; p++) {
		const struct ranking *rk = &w->rank[(size_t)w->check_obj * np + p];
		for (int j = 0; j < rk->n && j < k; j++, nj++) {
			job_index[nj] = rk->index[j];
			job_planet[nj] = p;
			job_rank[nj] = j + 1;
		}
	}
	long nl = (long)nj;
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads > 0 ? threads : 1)
	for (long j = 0; j < nl; j++)
		job_n[j] = check_one(w, job_index[j], job_planet[j], job_rank[j], &slots[(size_t)j * SWEEP_CHECK_MAX_SCENARIOS]);
	size_t total = 0;
	for (size_t j = 0; j < nj; j++)
		total += (size_t)job_n[j];
	if (total && !(w->checks = malloc(total * sizeof *w->checks))) {
		st = rs_error_set(err, RS_ENOMEM, NULL, 0, 0, "out of memory");
		goto done;
	}
	for (size_t j = 0; j < nj; j++)
		for (int q = 0; q < job_n[j]; q++)
			w->checks[w->nchecks++] = slots[j * SWEEP_CHECK_MAX_SCENARIOS + (size_t)q];
done:
	free(job_index);
	free(job_planet);
	free(job_rank);
	free(job_n);
	free(slots);
	return st;
}

size_t sweep_checks(const struct sweep *w, const struct sweep_check **checks, enum sweep_objective *objective)
{
	*checks = w->checks;
	if (objective)
		*objective = w->check_obj;
	return w->nchecks;
}

void sweep_write_checks_csv(const struct sweep *w, FILE *f)
{
	fputs("objective,rank,index,vehicle,planet,layout,motor,prop,battery,cells,parallel,payload_kg,scenario,verdict,"
	      "altitude_loss_m,max_tilt_deg,final_yaw_rate_dps,climb_rate_mps,crashed,detail\n", f);
	for (size_t i = 0; i < w->nchecks; i++) {
		const struct sweep_check *k = &w->checks[i];
		struct eval_candidate c;
		sweep_candidate(w, k->index, &c);
		const struct eval_result *r = &w->rank[(size_t)w->check_obj * w->s.nplanet + k->planet]
						   .group[(size_t)(k->rank - 1) * w->G + member_of(w, k->index)];
		fprintf(f, "%s,%d,%llu,%llu,%s,%s,%s,%s,%s,%d,%d", sweep_objective_name(w->check_obj), k->rank,
			(unsigned long long)k->index, (unsigned long long)(k->index / w->G), c.env->planet->id,
			c.layout->id, c.motor->id, c.env->prop->id, c.battery->id, r->ns, r->np);
		num(f, c.payload_kg);
		fprintf(f, ",%s,%s", k->scenario, k->verdict);
		num(f, k->altitude_loss_m);
		num(f, k->max_tilt_deg);
		num(f, k->final_yaw_rate_dps);
		num(f, k->climb_rate_mps);
		fprintf(f, ",%s", k->crashed ? "yes" : "no");
		quoted(f, k->detail);
		fputc('\n', f);
	}
}

static int cmp_pareto(const void *a, const void *b);
/* ---- shard states and their merge ------------------------------------------------------ */

bool sweep_write_state(const struct sweep *w, FILE *f)
{
	return ckpt_write(w, f, w->begin, w->end, 0) && fflush(f) == 0 && !ferror(f);
}

static int cmp_u64(const void *a, const void *b)
{
	uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
	return x < y ? -1 : x > y;
}

/* The global top K is within the union of the shards' top K, and the global
 * front within the union of their fronts: offering the shards' entries in
 * index order gives what one run over the whole range keeps (rank_offer
 * breaks ties by arrival, the front does not depend on the order). */
enum rs_status sweep_merge_state(struct sweep *w, const char *path, struct rs_error *err)
{
	size_t K = (size_t)w->s.top, G = w->G;
	enum rs_status st = RS_OK;
	struct ckpt_head h;
	struct sweep_stats ss;
	uint64_t *idx = malloc(K * sizeof *idx), *order = malloc(K * sizeof *order);
	struct eval_result *grp = malloc(K * G * sizeof *grp);
	struct pareto_entry *pe = NULL;
	FILE *f = fopen(path, "rb");
	if (!f) {
		st = rs_error_set(err, RS_EIO, path, 0, 0, "cannot open the shard state");
		goto done;
	}
	if (!idx || !order || !grp) {
		st = rs_error_set(err, RS_ENOMEM, NULL, 0, 0, "out of memory");
		goto done;
	}
	if (fread(&h, sizeof h, 1, f) != 1 || h.magic != CKPT_MAGIC || h.version != CKPT_VERSION ||
	    h.size != w->st.size || h.G != G || h.nplanet != w->s.nplanet || h.result_bytes != sizeof(struct eval_result)) {
		st = rs_error_set(err, RS_EINVAL, path, 0, 0, "not a shard state of this space");
		goto done;
	}
	if (h.top != K) {
		st = rs_error_set(err, RS_EINVAL, path, 0, 0, "the shard kept the top %llu, the merge %zu (give merge the same --top)",
				  (unsigned long long)h.top, K);
		goto done;
	}
	if (h.next != h.end) {
		st = rs_error_set(err, RS_EINVAL, path, 0, 0, "the shard did not finish (next %llu, end %llu)",
				  (unsigned long long)h.next, (unsigned long long)h.end);
		goto done;
	}
	if (h.begin != w->next) {
		st = rs_error_set(err, RS_EINVAL, path, 0, 0, "the shard covers [%llu, %llu), expected it to start at %llu (a shard is missing or repeated)",
				  (unsigned long long)h.begin, (unsigned long long)h.end, (unsigned long long)w->next);
		goto done;
	}
	bool ok = fread(&ss, sizeof ss, 1, f) == 1, pok = true;
	for (size_t i = 0; ok && i < SWEEP_NOBJ * w->s.nplanet; i++) {
		int n;
		ok = fread(&n, sizeof n, 1, f) == 1 && n >= 0 && (size_t)n <= K && fread(idx, sizeof *idx, K, f) == K &&
		     fread(grp, sizeof *grp, K * G, f) == K * G;
		if (!ok)
			break;
		/* in index order */
		for (int k = 0; k < n; k++)
			order[k] = idx[k];
		qsort(order, (size_t)n, sizeof *order, cmp_u64);
		enum sweep_objective o = (enum sweep_objective)(i / w->s.nplanet);
		for (int k = 0; k < n; k++) {
			int j = 0;
			while (idx[j] != order[k])
				j++;
			rank_offer(w, &w->rank[i], o, idx[j], member_of(w, idx[j]), &grp[(size_t)j * G]);
		}
	}
	for (size_t p = 0; ok && p < w->s.nplanet; p++) {
		size_t n;
		ok = fread(&n, sizeof n, 1, f) == 1 && n <= h.end - h.begin;
		struct pareto_entry *e = ok ? realloc(pe, (n ? n : 1) * sizeof *pe) : NULL;
		if (!e) {
			ok = false;
			break;
		}
		pe = e;
		ok = fread(pe, sizeof *pe, n, f) == n;
		qsort(pe, ok ? n : 0, sizeof *pe, cmp_pareto);
		for (size_t i = 0; ok && i < n; i++)
			pok = pareto_offer(&w->par[p], pe[i].index, &pe[i].r, w->s.lim.trims) && pok;
	}
	if (!ok) {
		st = rs_error_set(err, RS_EIO, path, 0, 0, "the shard state is truncated");
		goto done;
	}
	if (!pok) {
		st = rs_error_set(err, RS_ENOMEM, NULL, 0, 0, "out of memory (Pareto front)");
		goto done;
	}
	w->st.evaluated += ss.evaluated;
	w->st.passed += ss.passed;
	for (int r = 0; r < EVAL_NREASONS; r++)
		w->st.reasons[r] += ss.reasons[r];
	for (int k = 0; k < 4; k++)
		w->st.stage[k] += ss.stage[k];
	w->st.seconds += ss.seconds;
	w->st.stopped = false;
	w->next = w->end = h.end;
	w->begin = 0;
done:
	if (f)
		fclose(f);
	free(idx);
	free(order);
	free(grp);
	free(pe);
	return st;
}

/* ---- side outputs ---------------------------------------------------------------------------- */

void sweep_write_top_csv(const struct sweep *w, FILE *f)
{
	fputs("objective,rank," CSV_HEADER "\n", f);
	for (int o = 0; o < SWEEP_NOBJ; o++)
		for (size_t p = 0; p < w->s.nplanet; p++) {
			const struct ranking *rk = &w->rank[(size_t)o * w->s.nplanet + p];
			for (int k = 0; k < rk->n; k++) {
				fprintf(f, "%s,%d,", sweep_objective_name((enum sweep_objective)o), k + 1);
				row_fields(f, w, rk->index[k], &rk->group[(size_t)k * w->G + member_of(w, rk->index[k])]);
				fputc('\n', f);
			}
		}
}

static int cmp_pareto(const void *a, const void *b)
{
	uint64_t x = ((const struct pareto_entry *)a)->index, y = ((const struct pareto_entry *)b)->index;
	return x < y ? -1 : x > y;
}

void sweep_write_pareto_csv(const struct sweep *w, FILE *f)
{
	sweep_csv_header(f);
	for (size_t p = 0; p < w->s.nplanet; p++) {
		struct pareto *par = &w->par[p];
		qsort(par->e, par->n, sizeof *par->e, cmp_pareto);
		for (size_t i = 0; i < par->n; i++)
			sweep_csv_row(f, w, par->e[i].index, &par->e[i].r);
	}
}


static cJSON *row_json(const struct sweep *w, uint64_t index, const struct eval_result *r)
{
	struct eval_candidate c;
	sweep_candidate(w, index, &c);
	cJSON *j = cJSON_CreateObject();
	cJSON_AddNumberToObject(j, "index", (double)index);
	cJSON_AddNumberToObject(j, "vehicle", (double)(index / w->G));
	cJSON_AddStringToObject(j, "planet", c.env->planet->id);
	rs_json_num(j, "altitude_m", c.env->altitude_m);
	cJSON_AddStringToObject(j, "frame", c.layout->id);
	cJSON_AddStringToObject(j, "motor", c.motor->id);
	cJSON_AddStringToObject(j, "prop", c.env->prop->id);
	cJSON_AddStringToObject(j, "battery", c.battery->id);
	cJSON_AddNumberToObject(j, "cells", r->ns);
	cJSON_AddNumberToObject(j, "parallel", r->np);
	rs_json_num(j, "payload_kg", c.payload_kg);
	cJSON_AddStringToObject(j, "status", r->reason == EVAL_PASS ? "pass" : "reject");
	cJSON_AddStringToObject(j, "reason", eval_reason_code(r->reason));
	cJSON_AddStringToObject(j, "message", r->msg);
	rs_json_num(j, "auw_kg", r->auw_kg);
	rs_json_num(j, "span_m", r->span_m);
	rs_json_num(j, "prop_diameter_m", c.env->prop->diameter_m);
	rs_json_num(j, "esc_rating_a", r->esc_rating_a);
	rs_json_num(j, "thrust_to_weight", r->thrust_to_weight);
	rs_json_num(j, "hover_throttle", r->hover_throttle);
	rs_json_num(j, "hover_rpm", r->hover_rpm);
	rs_json_num(j, "hover_power_w", r->hover_power_w);
	rs_json_num(j, "hover_current_a", r->hover_current_a);
	rs_json_num(j, "max_motor_current_a", r->max_motor_current_a);
	rs_json_num(j, "max_battery_current_a", r->max_battery_current_a);
	rs_json_num(j, "max_tip_mach", r->max_tip_mach);
	rs_json_num(j, "flight_time_hover_min", r->flight_time_hover_s / 60);
	rs_json_num(j, "flight_time_mixed_min", r->flight_time_mixed_s / 60);
	rs_json_num(j, "max_payload_kg", r->max_payload_kg);
	rs_json_num(j, "max_tilt_deg", r->max_tilt_deg);
	rs_json_num(j, "climb_rate_mps", r->climb_rate_mps);
	rs_json_num(j, "max_speed_mps", r->max_speed_mps);
	rs_json_num(j, "hover_acai_n", r->hover_acai_N);
	rs_json_num(j, "rotor_out_margin", r->rotor_out_margin);
	return j;
}

bool sweep_write_summary_json(const struct sweep *w, FILE *f)
{
	const struct sweep_space *s = &w->s;
	cJSON *root = cJSON_CreateObject();
	cJSON *sp = cJSON_AddObjectToObject(root, "space");
	cJSON_AddStringToObject(sp, "name", s->name);
	cJSON_AddNumberToObject(sp, "size", (double)w->st.size);
	cJSON_AddNumberToObject(sp, "motors", (double)s->nmotor);
	cJSON_AddNumberToObject(sp, "props", (double)s->nprop);
	cJSON_AddNumberToObject(sp, "batteries", (double)s->nbattery);
	cJSON_AddNumberToObject(sp, "cells", (double)s->ncells);
	cJSON_AddNumberToObject(sp, "parallel", (double)s->nparallel);
	cJSON_AddNumberToObject(sp, "layouts", (double)s->nlayout);
	cJSON_AddNumberToObject(sp, "payloads", (double)s->npayload);
	cJSON_AddNumberToObject(sp, "altitudes", (double)s->naltitude);
	cJSON_AddNumberToObject(sp, "planets", (double)s->nplanet);
	cJSON_AddNumberToObject(root, "evaluated", (double)w->st.evaluated);
	cJSON_AddNumberToObject(root, "passed", (double)w->st.passed);
	cJSON_AddBoolToObject(root, "complete", w->next >= w->st.size && !w->st.stopped);
	cJSON *rs = cJSON_AddObjectToObject(root, "reasons");
	for (int r = 0; r < EVAL_NREASONS; r++)
		cJSON_AddNumberToObject(rs, eval_reason_code((enum eval_reason)r), (double)w->st.reasons[r]);
	cJSON *pls = cJSON_AddArrayToObject(root, "planets");
	for (size_t p = 0; p < s->nplanet; p++) {
		cJSON *pj = cJSON_CreateObject();
		cJSON_AddStringToObject(pj, "planet", s->planets[p]->id);
		cJSON *best = cJSON_AddObjectToObject(pj, "best");
		for (int o = 0; o < SWEEP_NOBJ; o++) {
			if (!s->objective[o])
				continue;
			const struct ranking *rk = &w->rank[(size_t)o * s->nplanet + p];
			cJSON *arr = cJSON_AddArrayToObject(best, sweep_objective_name((enum sweep_objective)o));
			for (int k = 0; k < rk->n; k++) {
				const struct eval_result *g = &rk->group[(size_t)k * w->G];
				size_t m = member_of(w, rk->index[k]);
				cJSON *e = row_json(w, rk->index[k], &g[m]);
				/* the same vehicle elsewhere */
				cJSON *same = cJSON_AddArrayToObject(e, "same_vehicle");
				uint64_t g0 = rk->index[k] - m;
				for (size_t q = 0; q < w->G; q++)
					if (q != m)
						cJSON_AddItemToArray(same, row_json(w, g0 + q, &g[q]));
				cJSON_AddItemToArray(arr, e);
			}
		}
		if (w->nchecks) { /* the closed-loop checks of the top K */
			cJSON *chk = cJSON_AddObjectToObject(pj, "checks");
			cJSON_AddStringToObject(chk, "objective", sweep_objective_name(w->check_obj));
			cJSON *arr = cJSON_AddArrayToObject(chk, "candidates"), *cand = NULL, *scn = NULL;
			int last = 0;
			for (size_t i = 0; i < w->nchecks; i++) {
				const struct sweep_check *k = &w->checks[i];
				if (k->planet != p)
					continue;
				if (k->rank != last) {
					cand = cJSON_CreateObject();
					cJSON_AddNumberToObject(cand, "rank", k->rank);
					cJSON_AddNumberToObject(cand, "index", (double)k->index);
					cJSON_AddNumberToObject(cand, "vehicle", (double)(k->index / w->G));
					scn = cJSON_AddArrayToObject(cand, "scenarios");
					cJSON_AddItemToArray(arr, cand);
					last = k->rank;
				}
				cJSON *e = cJSON_CreateObject();
				cJSON_AddStringToObject(e, "scenario", k->scenario);
				cJSON_AddStringToObject(e, "verdict", k->verdict);
				rs_json_num(e, "altitude_loss_m", k->altitude_loss_m);
				rs_json_num(e, "max_tilt_deg", k->max_tilt_deg);
				rs_json_num(e, "final_yaw_rate_dps", k->final_yaw_rate_dps);
				rs_json_num(e, "climb_rate_mps", k->climb_rate_mps);
				cJSON_AddBoolToObject(e, "crashed", k->crashed);
				cJSON_AddStringToObject(e, "detail", k->detail);
				cJSON_AddItemToArray(scn, e);
			}
		}
		cJSON *par = cJSON_AddArrayToObject(pj, "pareto");
		qsort(w->par[p].e, w->par[p].n, sizeof *w->par[p].e, cmp_pareto);
		for (size_t i = 0; i < w->par[p].n; i++)
			cJSON_AddItemToArray(par, row_json(w, w->par[p].e[i].index, &w->par[p].e[i].r));
		cJSON_AddItemToArray(pls, pj);
	}
	char *txt = cJSON_PrintUnformatted(root);
	bool ok = txt && fprintf(f, "%s\n", txt) > 0;
	cJSON_free(txt);
	cJSON_Delete(root);
	return ok;
}
