/* cli.c: subcommands, option parsing, text/JSON/CSV output. */
#include "cli.h"

#include <cjson/cJSON.h>
#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <stdarg.h>
#include <ini.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>
#ifdef RS_MPI
#include <mpi.h>
#endif

#include "csvdb.h"
#include "airfoil.h"
#include "alloc.h"
#include "buildreport.h"
#include "db.h"
#include "frame.h"
#include "inilines.h"
#include "jsonout.h"
#include "outfile.h"
#include "point.h"
#include "report.h"
#include "rotor.h"
#include "scenario.h"
#include "sweep.h"
#include "trimset.h"
#include "units.h"
#include "validate_motor.h"
#include "validate_prop.h"
#include "validate_stand.h"

#define RPM_PER_RAD_S (60.0 / (2.0 * M_PI))
#ifndef RS_VERSION
#define RS_VERSION "0.1.0"
#endif

/* ---- errors and output ------------------------------------------------ */

__attribute__((format(printf, 1, 2)))
static int usage_error(const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	fputs("rotorsizer: ", stderr);
	vfprintf(stderr, fmt, ap);
	fputc('\n', stderr);
	va_end(ap);
	return CLI_USAGE;
}

/* The exit code for a library failure: bad input is a usage error. */
static int report_error(const struct rs_error *err)
{
	fprintf(stderr, "rotorsizer: %s\n", err->msg[0] ? err->msg : rs_status_str(err->status));
	switch (err->status) {
	case RS_EINVAL:
	case RS_ENOTFOUND:
	case RS_EIO:
		return CLI_USAGE;
	default:
		return CLI_FAIL;
	}
}

/* Output is collected in memory and written only when the command succeeds,
 * so a failure leaves nothing half-printed on stdout. */
struct out {
	char *buf;
	size_t len;
	FILE *f;
};

static bool out_open(struct out *o)
{
	o->buf = NULL;
	o->len = 0;
	o->f = open_memstream(&o->buf, &o->len);
	return o->f != NULL;
}

static int out_close(struct out *o, bool emit)
{
	int rc = CLI_OK;
	if (fclose(o->f) != 0)
		emit = false, rc = CLI_FAIL;
	if (emit && o->len) {
		if (fwrite(o->buf, 1, o->len, stdout) != o->len || fflush(stdout) != 0) {
			fprintf(stderr, "rotorsizer: cannot write the output: %s\n", strerror(errno));
			rc = CLI_FAIL;
		}
	}
	free(o->buf);
	return rc;
}

static bool json_print(FILE *f, cJSON *root)
{
	char *s = cJSON_PrintUnformatted(root);
	if (!s)
		return false;
	fprintf(f, "%s\n", s);
	cJSON_free(s);
	return true;
}

/* ---- options ------------------------------------------------------------ */

struct optdef {
	const char *name;  /* without the leading "--" */
	bool has_arg;
};

#define MAX_OPTS 32
#define MAX_POS 8

struct opts {
	const struct optdef *defs;
	const char *val[MAX_OPTS];
	bool set[MAX_OPTS];
	const char *pos[MAX_POS];
	int npos;
	const char *file;          /* the design file values may come from */
	int file_line[MAX_OPTS];   /* > 0: the value is from that line of file */
	int file_col[MAX_OPTS];    /* and starts at that column */
};

static int opt_index(const struct optdef *defs, const char *name, size_t len)
{
	for (int i = 0; defs[i].name; i++)
		if (strlen(defs[i].name) == len && strncmp(defs[i].name, name, len) == 0)
			return i;
	return -1;
}

/* Parse "--name value", "--name=value" and flags; anything else is positional. */
static int parse_opts(int argc, char **argv, const struct optdef *defs, struct opts *o,
		      const char *cmd)
{
	memset(o, 0, sizeof *o);
	o->defs = defs;
	for (int i = 0; i < argc; i++) {
		const char *a = argv[i];
		if (a[0] == '-' && a[1] != '-' && a[1] != '\0' && !isdigit((unsigned char)a[1]) && a[1] != '.')
			return usage_error("%s: unknown option '%s' (options are spelt --name; see 'rotorsizer %s --help')",
					   cmd, a, cmd);
		if (strncmp(a, "--", 2) != 0 || a[2] == '\0') {
			if (o->npos >= MAX_POS)
				return usage_error("%s: too many arguments (at '%s')", cmd, a);
			o->pos[o->npos++] = a;
			continue;
		}
		const char *name = a + 2, *eq = strchr(name, '=');
		size_t len = eq ? (size_t)(eq - name) : strlen(name);
		int k = opt_index(defs, name, len);
		if (k < 0)
			return usage_error("%s: unknown option '%.*s' (see 'rotorsizer %s --help')", cmd,
					   (int)len + 2, a, cmd);
		if (defs[k].has_arg) {
			if (eq)
				o->val[k] = eq + 1;
			else if (i + 1 < argc)
				o->val[k] = argv[++i];
			else
				return usage_error("%s: option '--%s' needs a value", cmd, defs[k].name);
		} else if (eq) {
			return usage_error("%s: option '--%s' takes no value", cmd, defs[k].name);
		}
		if (o->set[k])
			return usage_error("%s: option '--%s' given twice", cmd, defs[k].name);
		o->set[k] = true;
	}
	return CLI_OK;
}

static const char *opt(const struct opts *o, const char *name)
{
	int k = opt_index(o->defs, name, strlen(name));
	return k >= 0 && o->set[k] ? (o->val[k] ? o->val[k] : "") : NULL;
}

static bool flag(const struct opts *o, const char *name)
{
	return opt(o, name) != NULL;
}

/* How a message names option name: "FILE:LINE:COL: key 'payload'" when its
 * value came from the design file, else "option --payload". */
static const char *opt_what(const struct opts *o, const char *name, char *buf, size_t n)
{
	int k = opt_index(o->defs, name, strlen(name));
	if (k >= 0 && o->file && o->file_line[k] > 0) {
		char key[64];
		snprintf(key, sizeof key, "%s", name);
		for (char *p = key; *p; p++)
			if (*p == '-')
				*p = '_';
		snprintf(buf, n, "%s:%d:%d: key '%s'", o->file, o->file_line[k], o->file_col[k], key);
	} else {
		snprintf(buf, n, "option --%s", name);
	}
	return buf;
}

/* A library error about option name's value (an unknown id, say), with the
 * place in the design file when the value came from there. */
static int opt_report(const struct opts *o, const char *name, const struct rs_error *err)
{
	int k = opt_index(o->defs, name, strlen(name));
	if (k < 0 || !o->file || o->file_line[k] <= 0)
		return report_error(err);
	char what[640];
	struct rs_error e = *err;
	opt_what(o, name, what, sizeof what);
	snprintf(e.msg, sizeof e.msg, "%.600s: %.400s", what, err->msg);
	return report_error(&e);
}

static int opt_value(const struct opts *o, const char *name, enum unit_kind kind, double lo,
		     double hi, double *out)
{
	const char *s = opt(o, name);
	if (!s)
		return CLI_OK;
	char what[640];
	struct rs_error err;
	opt_what(o, name, what, sizeof what);
	if (units_parse(s, kind, what, out, &err) != RS_OK)
		return usage_error("%s", err.msg);
	if (!(*out >= lo && *out <= hi))
		return usage_error("%s: %s is outside the accepted range [%g, %g] %s", what, s,
				   kind == UNIT_TEMPERATURE ? lo - 273.15 : lo,
				   kind == UNIT_TEMPERATURE ? hi - 273.15 : hi,
				   kind == UNIT_TEMPERATURE ? "C" : units_default(kind));
	return CLI_OK;
}

static int opt_int(const struct opts *o, const char *name, long lo, long hi, int *out)
{
	const char *s = opt(o, name);
	char what[640];
	long v;
	if (!s)
		return CLI_OK;
	if (!rs_parse_long(s, &v) || v < lo || v > hi)
		return usage_error("%s: expected a whole number in [%ld, %ld], got \"%s\"",
				   opt_what(o, name, what, sizeof what), lo, hi, s);
	*out = (int)v;
	return CLI_OK;
}

/* ---- global state: the databases ---------------------------------------- */

struct globals {
	const char *data_dir;
	const char *motors, *props, *batteries;
	const char *cmdline;
	char dirbuf[4096];
};

/* Append arg to the command line in buf as the shell reads it (single
 * quotes where it holds anything but [A-Za-z0-9_./:=,@%+-]); false when buf
 * is too short. */
static bool shell_append(char *buf, size_t n, const char *arg)
{
	size_t len = strlen(buf);
	bool plain = *arg != '\0';
	for (const char *c = arg; *c; c++)
		if (!(isalnum((unsigned char)*c) || strchr("_./:=,@%+-", *c)))
			plain = false;
	if (len && len + 1 < n)
		buf[len++] = ' ';
	if (plain) {
		int w = snprintf(buf + len, n - len, "%s", arg);
		return w >= 0 && (size_t)w < n - len;
	}
	if (len + 1 >= n)
		return false;
	buf[len++] = '\'';
	for (const char *c = arg; *c; c++) {
		const char *piece = *c == '\'' ? "'\\''" : NULL;
		size_t k = piece ? strlen(piece) : 1;
		if (len + k + 2 >= n)
			return false;
		if (piece)
			memcpy(buf + len, piece, k);
		else
			buf[len] = *c;
		len += k;
	}
	buf[len++] = '\'';
	buf[len] = '\0';
	return true;
}

/* "rotorsizer" and the global options as given. */
static bool shell_globals(char *buf, size_t n, const struct globals *g)
{
	buf[0] = '\0';
	bool ok = shell_append(buf, n, "rotorsizer");
	const char *names[] = {"--data", "--motors", "--props", "--batteries"};
	const char *vals[] = {g->data_dir, g->motors, g->props, g->batteries};
	for (int i = 0; i < 4; i++)
		if (vals[i])
			ok = ok && shell_append(buf, n, names[i]) && shell_append(buf, n, vals[i]);
	return ok;
}

static struct rs_db *open_db(const struct globals *g, int *rc)
{
	struct rs_error err;
	rs_error_clear(&err);
	struct rs_db_paths p = {g->data_dir, g->motors, g->props, g->batteries, NULL};
	struct rs_db *db = rs_db_open(&p, &err);
	if (!db)
		*rc = report_error(&err);
	return db;
}

static const struct optdef help_only[] = {{"help", false}, {NULL, false}};

/* ---- rotorsizer data check ------------------------------------------------ */

static const char data_help[] =
	"usage: rotorsizer data check\n"
	"Load and validate every database file (motors, propellers and their geometry,\n"
	"batteries, planets, airfoil polars) and print the counts.\n";

static int cmd_data(int argc, char **argv, const struct globals *g)
{
	struct opts o;
	int rc = parse_opts(argc, argv, help_only, &o, "data");
	if (rc)
		return rc;
	if (flag(&o, "help")) {
		fputs(data_help, stdout);
		return CLI_OK;
	}
	if (o.npos != 1 || strcmp(o.pos[0], "check") != 0)
		return usage_error("data: expected 'data check'");
	struct rs_db *db = open_db(g, &rc);
	if (!db)
		return rc;
	struct out out;
	if (!out_open(&out)) {
		rs_db_close(db);
		return CLI_FAIL;
	}
	size_t nm, np, nb, npl;
	rs_db_motors(db, &nm);
	const struct prop *props = rs_db_props(db, &np);
	rs_db_batteries(db, &nb);
	rs_db_planets(db, &npl);
	size_t ngeom = 0;
	struct rs_error err;
	rs_error_clear(&err);
	/* Every propeller's geometry and airfoil set must load. */
	for (size_t i = 0; i < np; i++) {
		struct prop_model *m = prop_model_create(&props[i], "bemt", rs_db_airfoil_dir(db), &err);
		if (!m) {
			rc = report_error(&err);
			goto done;
		}
		prop_model_free(m);
		ngeom += props[i].geometry[0] != '\0';
	}
	/* Every airfoil of the index. */
	size_t nairfoils = 0, npolars = 0;
	char index[4200];
	snprintf(index, sizeof index, "%s/index.csv", rs_db_airfoil_dir(db));
	struct csvdb *idx = csvdb_read(index, &err);
	int col = idx ? csvdb_col(idx, "airfoil_id", true, &err) : -1;
	if (col < 0) {
		csvdb_free(idx);
		rc = report_error(&err);
		goto done;
	}
	npolars = csvdb_rows(idx);
	for (size_t i = 0; i < npolars; i++) {
		const char *id = csvdb_str(idx, i, col);
		if (i > 0 && strcmp(id, csvdb_str(idx, i - 1, col)) == 0)
			continue;
		struct airfoil *af = airfoil_load(rs_db_airfoil_dir(db), id, &err);
		if (!af) {
			csvdb_free(idx);
			rc = report_error(&err);
			goto done;
		}
		airfoil_free(af);
		nairfoils++;
	}
	csvdb_free(idx);
	/* The measurements: read strictly by the validation modules. */
	struct validate_prop_summary vp;
	struct validate_motor_summary vm;
	struct validate_motor_opts mo;
	validate_motor_defaults(&mo);
	if (validate_prop_compute(props, np, rs_db_data_dir(db), "bemt", NULL, &vp, &err) != RS_OK) {
		rc = report_error(&err);
		goto done;
	}
	size_t nvp = vp.n_props, nstatic = vp.n_points, nadv = vp.n_advance, napc = vp.n_apc;
	validate_prop_summary_free(&vp);
	if (validate_motor_compute(rs_db_motors(db, &nm), nm, rs_db_data_dir(db), &mo, &vm, &err) != RS_OK) {
		rc = report_error(&err);
		goto done;
	}
	size_t nkde = vm.nmotors, nkrows = 0;
	for (size_t i = 0; i < vm.nmotors; i++)
		nkrows += vm.motors[i].s.n;
	validate_motor_free(&vm);
	fprintf(out.f, "%-10s %4zu  %s\n", "motors", nm, rs_db_file(db, "motors"));
	fprintf(out.f, "%-10s %4zu  %s (%zu with measured geometry, %zu generated)\n", "propellers",
		np, rs_db_file(db, "props"), ngeom, np - ngeom);
	fprintf(out.f, "%-10s %4zu  %s\n", "batteries", nb, rs_db_file(db, "batteries"));
	fprintf(out.f, "%-10s %4zu  %s\n", "planets", npl, rs_db_file(db, "planets"));
	fprintf(out.f, "%-10s %4zu  %s (%zu polars)\n", "airfoils", nairfoils, rs_db_airfoil_dir(db), npolars);
	fprintf(out.f, "%-10s %4zu  propellers with UIUC data: %zu static, %zu advance-ratio points used; %zu APC PER3 static points\n",
		"validation", nvp, nstatic, nadv, napc);
	fprintf(out.f, "%-10s %4zu  motors with KDE test tables: %zu rows compared\n", "", nkde, nkrows);
	fprintf(out.f, "all files valid\n");
done:
	rc = out_close(&out, rc == CLI_OK) ? CLI_FAIL : rc;
	rs_db_close(db);
	return rc;
}

/* ---- rotorsizer prop ----------------------------------------------------- */

static const char prop_help[] =
	"usage: rotorsizer prop --prop ID [--planet P] [--altitude H] [--temperature T]\n"
	"                       [--rpm LIST|A:B:STEP] [--speed V] [--model bemt|momentum]\n"
	"                       [--json | --csv]\n"
	"Propeller performance from the blade-element momentum model: per point rpm,\n"
	"axial speed, CT, CP (UIUC convention), thrust, torque, shaft power,\n"
	"efficiency and helical tip Mach number. Default rpm: 2000:8000:1000.\n";

static const struct optdef prop_opts[] = {
	{"help", false}, {"prop", true}, {"planet", true}, {"altitude", true},
	{"temperature", true}, {"rpm", true}, {"speed", true}, {"model", true},
	{"json", false}, {"csv", false}, {NULL, false}};

#define MAX_RPM_POINTS 1000
#define MAX_LIST_POINTS MAX_RPM_POINTS

/* What a LIST option holds: how one item is read (into SI; a usage error
 * with the message otherwise) and the accepted range. */
struct list_kind {
	const char *name;                     /* the option, without "--" */
	int (*parse)(const char *what, const char *item, double *out);
	double lo, hi;                        /* accepted values: (lo, hi] when lo_open, else [lo, hi] */
	bool lo_open;
	const char *range;                    /* the range as messages state it */
};

static bool list_in_range(const struct list_kind *k, double v)
{
	return (k->lo_open ? v > k->lo : v >= k->lo) && v <= k->hi;
}

/* A LIST: comma-separated items, or A:B:STEP (A, B and STEP read like an
 * item, A <= B, STEP > 0; A, A+STEP, ... up to B inclusive within rounding),
 * at most MAX_LIST_POINTS values, each in the kind's range. */
static int parse_list(const struct list_kind *k, const char *s, double *v, int *n)
{
	char what[80], buf[4096];
	int rc;
	*n = 0;
	snprintf(what, sizeof what, "option --%s", k->name);
	if (strlen(s) >= sizeof buf)
		return usage_error("%s: the list is longer than %zu characters", what, sizeof buf - 1);
	snprintf(buf, sizeof buf, "%s", s);
	char *item[3];
	int nitem = 0;
	bool range = strchr(buf, ':') != NULL;
	for (char *rest = buf, *tok; (tok = strsep(&rest, range ? ":" : ","));) {
		if (!tok[strspn(tok, " \t")])
			return usage_error(range ? "%s: expected A:B:STEP, got \"%s\"" : "%s: an empty item in the list \"%s\"",
					   what, s);
		if (range) {
			if (nitem >= 3)
				return usage_error("%s: expected A:B:STEP, got \"%s\"", what, s);
			item[nitem++] = tok;
			continue;
		}
		if (*n >= MAX_LIST_POINTS)
			return usage_error("%s: at most %d values, got \"%s\"", what, MAX_LIST_POINTS, s);
		if ((rc = k->parse(what, tok, &v[*n])))
			return rc;
		if (!list_in_range(k, v[*n]))
			return usage_error("%s: %s is outside %s", what, tok, k->range);
		(*n)++;
	}
	if (!range)
		return CLI_OK;
	double a, b, step;
	if (nitem != 3)
		return usage_error("%s: expected A:B:STEP, got \"%s\"", what, s);
	if ((rc = k->parse(what, item[0], &a)) || (rc = k->parse(what, item[1], &b)) ||
	    (rc = k->parse(what, item[2], &step)))
		return rc;
	if (!(b >= a) || !(step > 0) || !((b - a) / step < MAX_LIST_POINTS))
		return usage_error("%s: expected A:B:STEP with A <= B, STEP > 0 and at most %d points, got \"%s\"",
				   what, MAX_LIST_POINTS, s);
	if (!list_in_range(k, a) || !list_in_range(k, b))
		return usage_error("%s: %s is outside %s", what, item[list_in_range(k, a)], k->range);
	/* B is in the list when it lies within 1e-9 STEP of a step */
	int count = (int)floor((b - a) / step + 1e-9) + 1;
	for (int i = 0; i < count; i++)
		v[i] = fmin(a + i * step, b);
	*n = count;
	return CLI_OK;
}

static int parse_rpm_item(const char *what, const char *item, double *out)
{
	struct rs_error err;
	if (units_parse(item, UNIT_RPM, what, out, &err) != RS_OK)
		return usage_error("%s", err.msg);
	return CLI_OK;
}

static const struct list_kind rpm_list = {"rpm", parse_rpm_item, 0, 1e6, true, "(0, 1e6] rpm"};

static int parse_rpm_list(const char *s, double *rpm, int *n)
{
	return parse_list(&rpm_list, s, rpm, n);
}

/* The atmosphere from --planet, --altitude and --temperature. */
static int atmosphere_from(const struct opts *o, const struct rs_db *db, const struct planet **pl,
			   double *alt, struct atmosphere *atm)
{
	struct rs_error err;
	double temp = NAN;
	int rc;
	*alt = 0;
	if ((rc = opt_value(o, "altitude", UNIT_LENGTH, -1000, 30000, alt)) ||
	    (rc = opt_value(o, "temperature", UNIT_TEMPERATURE, 1, 1000, &temp)))
		return rc;
	*pl = rs_db_planet(db, opt(o, "planet") ? opt(o, "planet") : "earth", &err);
	if (!*pl || planet_atmosphere(*pl, *alt, 0, atm, &err) != RS_OK ||
	    (isfinite(temp) && planet_atmosphere(*pl, *alt, temp - atm->T_K, atm, &err) != RS_OK))
		return report_error(&err);
	return CLI_OK;
}

static int cmd_prop(int argc, char **argv, const struct globals *g)
{
	struct opts o;
	int rc = parse_opts(argc, argv, prop_opts, &o, "prop");
	if (rc)
		return rc;
	if (flag(&o, "help")) {
		fputs(prop_help, stdout);
		return CLI_OK;
	}
	if (o.npos)
		return usage_error("prop: unexpected argument '%s'", o.pos[0]);
	if (!opt(&o, "prop"))
		return usage_error("prop: --prop ID is required");
	static double rpm[MAX_RPM_POINTS];
	int n = 0;
	double speed = 0;
	if ((rc = parse_rpm_list(opt(&o, "rpm") ? opt(&o, "rpm") : "2000:8000:1000", rpm, &n)) ||
	    (rc = opt_value(&o, "speed", UNIT_SPEED, 0, 300, &speed)))
		return rc;
	const char *kind = opt(&o, "model") ? opt(&o, "model") : "bemt";
	if (strcmp(kind, "bemt") != 0 && strcmp(kind, "momentum") != 0)
		return usage_error("option --model: expected bemt or momentum, got \"%s\"", kind);
	struct rs_db *db = open_db(g, &rc);
	if (!db)
		return rc;
	struct rs_error err;
	rs_error_clear(&err);
	struct prop_model *pm = NULL;
	cJSON *root = NULL;
	struct out out = {0};
	const struct planet *pl;
	struct atmosphere atm;
	double alt;
	const struct prop *p = rs_db_prop(db, opt(&o, "prop"), &err);
	if (!p) {
		rc = report_error(&err);
		goto done;
	}
	if ((rc = atmosphere_from(&o, db, &pl, &alt, &atm)))
		goto done;
	if (!(pm = prop_model_create(p, kind, rs_db_airfoil_dir(db), &err))) {
		rc = report_error(&err);
		goto done;
	}
	bool json = flag(&o, "json"), csv = flag(&o, "csv");
	if (json && csv) {
		rc = usage_error("prop: --json and --csv exclude each other");
		goto done;
	}
	if (!out_open(&out)) {
		rc = CLI_FAIL;
		goto done;
	}
	cJSON *pts = NULL;
	if (json) {
		root = cJSON_CreateObject();
		cJSON_AddStringToObject(root, "prop", p->id);
		cJSON_AddStringToObject(root, "planet", pl->id);
		cJSON_AddStringToObject(root, "model", prop_model_name(pm));
		rs_json_num(root, "altitude_m", alt);
		rs_json_num(root, "density_kg_per_m3", atm.rho_kg_per_m3);
		pts = cJSON_AddArrayToObject(root, "points");
	} else if (csv) {
		fprintf(out.f, "rpm,speed_mps,ct,cp,thrust_n,torque_nm,power_w,efficiency,tip_mach\n");
	} else {
		fprintf(out.f, "%s (%s %s), %s model, %s at %.0f m: rho %.4g kg/m3, T %.1f K, a %.1f m/s\n",
			p->id, p->manufacturer, p->model, prop_model_name(pm), pl->id, alt,
			atm.rho_kg_per_m3, atm.T_K, atm.a_mps);
		fprintf(out.f, "%8s %9s %8s %8s %9s %10s %9s %10s %8s\n", "rpm", "speed_mps", "ct", "cp",
			"thrust_n", "torque_nm", "power_w", "efficiency", "tip_mach");
	}
	for (int i = 0; i < n; i++) {
		struct prop_point pp;
		if (prop_eval(pm, &atm, rpm[i], speed, &pp) != RS_OK) {
			rc = usage_error("prop: the model failed at %.0f rpm", rpm[i]);
			goto done;
		}
		if (json) {
			cJSON *q = cJSON_CreateObject();
			rs_json_num(q, "rpm", pp.rpm);
			rs_json_num(q, "speed_mps", pp.speed_mps);
			rs_json_num(q, "ct", pp.ct);
			rs_json_num(q, "cp", pp.cp);
			rs_json_num(q, "thrust_n", pp.thrust_N);
			rs_json_num(q, "torque_nm", pp.torque_Nm);
			rs_json_num(q, "power_w", pp.power_W);
			rs_json_num(q, "efficiency", pp.efficiency);
			rs_json_num(q, "tip_mach", pp.tip_mach);
			cJSON_AddItemToArray(pts, q);
		} else {
			fprintf(out.f, csv ? "%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g\n"
					   : "%8.0f %9.2f %8.5f %8.5f %9.3f %10.5f %9.2f %10.4f %8.3f\n",
				pp.rpm, pp.speed_mps, pp.ct, pp.cp, pp.thrust_N, pp.torque_Nm, pp.power_W,
				pp.efficiency, pp.tip_mach);
		}
	}
	if (json && !json_print(out.f, root))
		rc = CLI_FAIL;
done:
	if (out.f)
		rc = out_close(&out, rc == CLI_OK) ? CLI_FAIL : rc;
	cJSON_Delete(root);
	prop_model_free(pm);
	rs_db_close(db);
	return rc;
}

/* ---- rotorsizer motor ---------------------------------------------------- */

static const char motor_help[] =
	"usage: rotorsizer motor --motor ID --volts V (--torque Q | --current I) [--json]\n"
	"The motor model (Kv, Rm, I0) at a terminal voltage and a shaft torque or a\n"
	"current: rpm, current, torque, shaft and electric power, efficiency.\n";

static const struct optdef motor_opts[] = {
	{"help", false}, {"motor", true}, {"volts", true}, {"torque", true},
	{"current", true}, {"json", false}, {NULL, false}};

static int cmd_motor(int argc, char **argv, const struct globals *g)
{
	struct opts o;
	int rc = parse_opts(argc, argv, motor_opts, &o, "motor");
	if (rc)
		return rc;
	if (flag(&o, "help")) {
		fputs(motor_help, stdout);
		return CLI_OK;
	}
	if (o.npos)
		return usage_error("motor: unexpected argument '%s'", o.pos[0]);
	if (!opt(&o, "motor") || !opt(&o, "volts"))
		return usage_error("motor: --motor ID and --volts V are required");
	if (!!opt(&o, "torque") == !!opt(&o, "current"))
		return usage_error("motor: give exactly one of --torque Q and --current I");
	double volts = 0, torque = NAN, current = NAN;
	if ((rc = opt_value(&o, "volts", UNIT_VOLTAGE, 0.1, 1000, &volts)) ||
	    (rc = opt_value(&o, "torque", UNIT_TORQUE, 0, 1000, &torque)) ||
	    (rc = opt_value(&o, "current", UNIT_CURRENT, 0, 10000, &current)))
		return rc;
	struct rs_db *db = open_db(g, &rc);
	if (!db)
		return rc;
	struct rs_error err;
	rs_error_clear(&err);
	struct motor_op mo;
	struct out out = {0};
	const struct motor *m = rs_db_motor(db, opt(&o, "motor"), &err);
	enum rs_status st = RS_OK;
	if (m)
		st = isfinite(torque) ? motor_from_torque(m, volts, torque, &mo)
				      : motor_from_current(m, volts, current, &mo);
	if (!m) {
		rc = report_error(&err);
		goto done;
	}
	if (st != RS_OK) {
		rc = usage_error("motor: %s cannot run at %.3g V with %s %.4g %s (it stalls)", m->id, volts,
				 isfinite(torque) ? "torque" : "current", isfinite(torque) ? torque : current,
				 isfinite(torque) ? "N m" : "A");
		goto done;
	}
	if (!out_open(&out)) {
		rc = CLI_FAIL;
		goto done;
	}
	if (flag(&o, "json")) {
		cJSON *r = cJSON_CreateObject();
		cJSON_AddStringToObject(r, "motor", m->id);
		rs_json_num(r, "volts", mo.volts);
		rs_json_num(r, "rpm", mo.rpm);
		rs_json_num(r, "current_a", mo.current_a);
		rs_json_num(r, "i0_a", mo.i0_a);
		rs_json_num(r, "torque_nm", mo.torque_Nm);
		rs_json_num(r, "shaft_power_w", mo.shaft_power_w);
		rs_json_num(r, "electric_power_w", mo.electric_power_w);
		rs_json_num(r, "efficiency", mo.efficiency);
		json_print(out.f, r);
		cJSON_Delete(r);
	} else {
		fprintf(out.f, "%s (%s %s): Kv %.0f rpm/V, Rm %.4g ohm, I0 %.3g A\n", m->id,
			m->manufacturer, m->model, m->kv_rad_per_s_per_V * RPM_PER_RAD_S, m->rm_ohm, m->i0_a);
		fprintf(out.f, "  %-18s %10.2f V\n  %-18s %10.0f\n  %-18s %10.3f A (no-load %.3f A)\n"
			       "  %-18s %10.4f N m\n  %-18s %10.2f W\n  %-18s %10.2f W\n  %-18s %10.1f %%\n",
			"voltage", mo.volts, "rpm", mo.rpm, "current", mo.current_a, mo.i0_a, "torque",
			mo.torque_Nm, "shaft power", mo.shaft_power_w, "electric power",
			mo.electric_power_w, "efficiency", 100 * mo.efficiency);
	}
done:
	if (out.f)
		rc = out_close(&out, rc == CLI_OK) ? CLI_FAIL : rc;
	rs_db_close(db);
	return rc;
}

/* ---- rotorsizer rotor ---------------------------------------------------- */

static const char rotor_help[] =
	"usage: rotorsizer rotor --motor ID --prop ID --volts V\n"
	"                        (--throttle LIST | --thrust LIST | --rpm LIST)\n"
	"                        [--planet P] [--altitude H] [--temperature T] [--speed V]\n"
	"                        [--json | --csv]\n"
	"One drive on a test stand: the motor, an ESC and the propeller (blade-element\n"
	"model) on a DC supply held at V (no battery: the bus is V at any current),\n"
	"at each throttle (0..1 or percent: 0.5, 50%), thrust (N, kgf, gf; a mass such\n"
	"as 750g or 1.2kg is its weight at standard gravity, gram-force) or rpm.\n"
	"--speed is the axial inflow (climb speed, default 0). Per point: throttle,\n"
	"rpm, thrust, torque, shaft power, motor current and voltage, supply current\n"
	"and power, thrust in gram-force per supply watt, and warnings.\n"
	"The ESC is the one the design rule sizes (doc/components.md, 'ESC'): rated\n"
	"for the motor's maximum current, or, when that is unknown, for the current\n"
	"full throttle draws on this supply. LIST: comma-separated values or A:B:STEP.\n"
	"A thrust or rpm beyond full throttle is an error naming what full throttle\n"
	"reaches (exit 1).\n";

static const struct optdef rotor_opts[] = {
	{"help", false}, {"motor", true}, {"prop", true}, {"volts", true}, {"throttle", true},
	{"thrust", true}, {"rpm", true}, {"planet", true}, {"altitude", true},
	{"temperature", true}, {"speed", true}, {"json", false}, {"csv", false}, {NULL, false}};

#define ROTOR_G0_MPS2 9.80665 /* standard gravity: the g of a gram-force and a kilogram-force */
#define ROTOR_MAX_WARNINGS 8

/* A throttle: a fraction (0.5) or a percentage (50%). */
static int parse_throttle_item(const char *what, const char *item, double *out)
{
	char buf[64];
	size_t len;
	item += strspn(item, " \t");
	snprintf(buf, sizeof buf, "%s", item);
	len = strlen(buf);
	while (len && (buf[len - 1] == ' ' || buf[len - 1] == '\t'))
		buf[--len] = '\0';
	bool percent = len && buf[len - 1] == '%';
	if (percent)
		buf[--len] = '\0';
	while (len && (buf[len - 1] == ' ' || buf[len - 1] == '\t'))
		buf[--len] = '\0';
	if (strlen(item) >= sizeof buf || !rs_parse_double(buf, out))
		return usage_error("%s: expected a throttle as a fraction 0..1 or a percentage (0.5, 50%%), got \"%s\"",
				   what, item);
	if (percent)
		*out /= 100;
	return CLI_OK;
}

/* A thrust: a force (N, kgf, gf), or a mass for its weight at standard gravity. */
static int parse_thrust_item(const char *what, const char *item, double *out)
{
	struct rs_error err, err_mass;
	if (units_parse(item, UNIT_FORCE, what, out, &err) == RS_OK)
		return CLI_OK;
	if (units_parse(item, UNIT_MASS, what, out, &err_mass) == RS_OK) {
		*out *= ROTOR_G0_MPS2;
		return CLI_OK;
	}
	if (strstr(err.msg, "unknown unit"))
		return usage_error("%s, or a mass (kg, g, lb, oz) for its weight in kilogram-force", err.msg);
	return usage_error("%s", err.msg);
}

static const struct list_kind throttle_list = {"throttle", parse_throttle_item, 0, 1, false,
					       "0..1 or 0-100 %"};
static const struct list_kind thrust_list = {"thrust", parse_thrust_item, 0, 1e5, false,
					     "[0, 1e5] N"};

/* The test stand's ESC by the design rule (design.c, esc.h): the motor's
 * maximum current when the maker states it; else the full-throttle current
 * on this supply, sized twice (the ESC's own resistance lowers the current),
 * starting from the 30 A first guess design.c uses. */
static enum rs_status bench_esc(struct rotor *r, const struct atmosphere *atm, double volts,
				struct rs_error *err)
{
	const struct motor *m = r->motor;
	esc_size(isfinite(m->max_current_a) ? m->max_current_a : 30.0, &r->esc);
	if (isfinite(m->max_current_a))
		return RS_OK;
	for (int pass = 0; pass < 2; pass++) {
		struct rotor_op full;
		enum rs_status st = rotor_at_throttle(r, atm, volts, 1.0, 0, &full, err);
		if (st != RS_OK)
			return st;
		esc_size(full.motor_current_a, &r->esc);
	}
	return RS_OK;
}

/* The warnings of one operating point: those of `point` (point.c) that apply
 * to one drive on a fixed supply. Returns their number. */
static int bench_warnings(const struct rotor *r, const struct atmosphere *atm, double volts,
			  const struct rotor_op *op, char w[][200])
{
	const struct motor *m = r->motor;
	struct motor_op mo = {.current_a = op->motor_current_a, .electric_power_w = op->motor_input_w};
	unsigned over = motor_over_limits(m, &mo);
	int n = 0;
	if (op->rpm <= 0 && op->throttle > 0)
		snprintf(w[n++], 200, "the motor cannot overcome its own losses: the rotor stands still");
	if (op->tip_mach > POINT_TIP_MACH_LIMIT)
		snprintf(w[n++], 200, "tip Mach %.2f exceeds %.2f (speed of sound %.0f m/s here)",
			 op->tip_mach, POINT_TIP_MACH_LIMIT, atm->a_mps);
	if (over & MOTOR_OVER_CURRENT)
		snprintf(w[n++], 200, "motor over current: %.1f A, rated %.1f A", op->motor_current_a,
			 m->max_current_a);
	if (over & MOTOR_OVER_POWER)
		snprintf(w[n++], 200, "motor over power: %.0f W, rated %.0f W", op->motor_input_w,
			 m->max_power_w);
	if (op->motor_current_a > r->esc.max_current_a)
		snprintf(w[n++], 200, "ESC over current: %.1f A, rated %.0f A", op->motor_current_a,
			 r->esc.max_current_a);
	if (op->stall_fraction > POINT_STALL_LIMIT)
		snprintf(w[n++], 200, "blade stall: %.0f %% of the span is stalled", 100 * op->stall_fraction);
	if (m->cells_max > 0 && volts > m->cells_max * battery_cell_ocv(1.0) * 1.0001)
		snprintf(w[n++], 200, "the supply's %.2f V is above the motor's rating of %d cells (%.1f V charged)",
			 volts, m->cells_max, m->cells_max * battery_cell_ocv(1.0));
	if (isfinite(m->prop_max_m) && r->prop->diameter_m > m->prop_max_m * 1.0001)
		snprintf(w[n++], 200, "propeller %.1f in is larger than the motor's limit of %.1f in",
			 r->prop->diameter_m / 0.0254, m->prop_max_m / 0.0254);
	return n;
}

/* Thrust in gram-force per supply watt (NAN when no power is drawn). */
static double bench_g_per_w(const struct rotor_op *op)
{
	double gpw = NAN;
	if (op->bus_power_w > 0)
		gpw = op->thrust_N / ROTOR_G0_MPS2 * 1000 / op->bus_power_w;
	return gpw;
}

/* One CSV field as RFC 4180 has it: quoted when it holds a comma, quote or line break. */
static void csv_field(FILE *f, const char *s)
{
	if (!strpbrk(s, ",\"\r\n")) {
		fputs(s, f);
		return;
	}
	fputc('"', f);
	for (; *s; s++) {
		if (*s == '"')
			fputc('"', f);
		fputc(*s, f);
	}
	fputc('"', f);
}

static void csv_num(FILE *f, double v)
{
	if (isfinite(v))
		fprintf(f, "%.9g", v);
}

static int cmd_rotor(int argc, char **argv, const struct globals *g)
{
	struct opts o;
	int rc = parse_opts(argc, argv, rotor_opts, &o, "rotor");
	if (rc)
		return rc;
	if (flag(&o, "help")) {
		fputs(rotor_help, stdout);
		return CLI_OK;
	}
	if (o.npos)
		return usage_error("rotor: unexpected argument '%s'", o.pos[0]);
	if (!opt(&o, "motor") || !opt(&o, "prop") || !opt(&o, "volts"))
		return usage_error("rotor: --motor ID, --prop ID and --volts V are required");
	int modes = !!opt(&o, "throttle") + !!opt(&o, "thrust") + !!opt(&o, "rpm");
	if (modes != 1)
		return usage_error("rotor: give exactly one of --throttle LIST, --thrust LIST and --rpm LIST%s",
				   modes ? "" : " (none given)");
	bool json = flag(&o, "json"), csv = flag(&o, "csv");
	if (json && csv)
		return usage_error("rotor: --json and --csv exclude each other");
	const struct list_kind *kind = opt(&o, "throttle") ? &throttle_list
				       : opt(&o, "thrust") ? &thrust_list : &rpm_list;
	static double val[MAX_LIST_POINTS];
	int n = 0;
	double volts = 0, speed = 0;
	if ((rc = opt_value(&o, "volts", UNIT_VOLTAGE, 0.1, 1000, &volts)) ||
	    (rc = opt_value(&o, "speed", UNIT_SPEED, 0, 300, &speed)) ||
	    (rc = parse_list(kind, opt(&o, kind->name), val, &n)))
		return rc;
	struct rs_db *db = open_db(g, &rc);
	if (!db)
		return rc;
	struct rs_error err;
	rs_error_clear(&err);
	struct prop_model *pm = NULL;
	struct rotor_op *ops = NULL;
	cJSON *root = NULL;
	struct out out = {0};
	const struct planet *pl;
	struct atmosphere atm;
	double alt;
	struct rotor rot = {0};
	if (!(rot.motor = rs_db_motor(db, opt(&o, "motor"), &err)) ||
	    !(rot.prop = rs_db_prop(db, opt(&o, "prop"), &err))) {
		rc = report_error(&err);
		goto done;
	}
	if ((rc = atmosphere_from(&o, db, &pl, &alt, &atm)))
		goto done;
	if (!(pm = prop_model_create(rot.prop, "bemt", rs_db_airfoil_dir(db), &err))) {
		rc = report_error(&err);
		goto done;
	}
	rot.model = pm;
	if (bench_esc(&rot, &atm, volts, &err) != RS_OK || !(ops = calloc((size_t)n, sizeof *ops))) {
		rc = err.msg[0] ? report_error(&err) : CLI_FAIL;
		goto done;
	}
	for (int i = 0; i < n; i++) {
		enum rs_status st = kind == &throttle_list ? rotor_at_throttle(&rot, &atm, volts, val[i], speed, &ops[i], &err)
				    : kind == &thrust_list ? rotor_for_thrust(&rot, &atm, volts, val[i], speed, &ops[i], &err)
							   : rotor_at_rpm(&rot, &atm, volts, val[i], speed, &ops[i], &err);
		struct rotor_op full;
		if (st == RS_ERANGE && rotor_at_throttle(&rot, &atm, volts, 1.0, speed, &full, &err) == RS_OK) {
			if (kind == &thrust_list)
				rs_error_set(&err, RS_ERANGE, NULL, 0, 0,
					     "rotor: a thrust of %.4g N (%.0f g) is beyond full throttle: %s with %s reaches at most %.4g N (%.0f g) on %.2f V",
					     val[i], val[i] / ROTOR_G0_MPS2 * 1000, rot.motor->id, rot.prop->id,
					     full.thrust_N, full.thrust_N / ROTOR_G0_MPS2 * 1000, volts);
			else
				rs_error_set(&err, RS_ERANGE, NULL, 0, 0,
					     "rotor: %.0f rpm is beyond full throttle: %s with %s reaches at most %.0f rpm on %.2f V",
					     val[i], rot.motor->id, rot.prop->id, full.rpm, volts);
		}
		if (st != RS_OK) {
			rc = report_error(&err);
			goto done;
		}
	}
	if (!out_open(&out)) {
		rc = CLI_FAIL;
		goto done;
	}
	static const char *const keys[] = {"throttle", "rpm", "thrust_n", "torque_nm", "shaft_power_w",
					   "motor_current_a", "motor_voltage_v", "supply_current_a",
					   "electric_power_w", "g_per_w", "warnings"};
	cJSON *pts = NULL;
	if (json) {
		root = cJSON_CreateObject();
		pts = cJSON_AddArrayToObject(root, "points");
	} else if (csv) {
		for (size_t k = 0; k < sizeof keys / sizeof *keys; k++)
			fprintf(out.f, "%s%s", k ? "," : "", keys[k]);
		fputc('\n', out.f);
	} else {
		fprintf(out.f, "%s (%s %s) with %s (%s %s, %.1f x %.1f in), ESC %.0f A, on %.2f V DC; "
			       "%s at %.0f m: T %.1f K, rho %.4g kg/m3, a %.1f m/s; inflow %.1f m/s\n",
			rot.motor->id, rot.motor->manufacturer, rot.motor->model, rot.prop->id,
			rot.prop->manufacturer, rot.prop->model, rot.prop->diameter_m / 0.0254,
			rot.prop->pitch_m / 0.0254, rot.esc.max_current_a, volts, pl->id, alt, atm.T_K,
			atm.rho_kg_per_m3, atm.a_mps, speed);
		fprintf(out.f, "%8s %7s %8s %7s %8s %7s %7s %7s %7s %7s %7s\n", "throttle", "speed", "thrust",
			"thrust", "torque", "shaft", "motor", "motor", "supply", "supply", "thrust");
		fprintf(out.f, "%8s %7s %8s %7s %8s %7s %7s %7s %7s %7s %7s\n", "%", "rpm", "N", "g", "N m", "W",
			"A", "V", "A", "W", "g/W");
	}
	bool any_warning = false;
	for (int i = 0; i < n; i++) {
		const struct rotor_op *op = &ops[i];
		char w[ROTOR_MAX_WARNINGS][200];
		int nw = bench_warnings(&rot, &atm, volts, op, w);
		double gpw = bench_g_per_w(op);
		any_warning = any_warning || nw > 0;
		if (json) {
			cJSON *q = cJSON_CreateObject();
			rs_json_num(q, "throttle", op->throttle);
			rs_json_num(q, "rpm", op->rpm);
			rs_json_num(q, "thrust_n", op->thrust_N);
			rs_json_num(q, "torque_nm", op->torque_Nm);
			rs_json_num(q, "shaft_power_w", op->shaft_power_w);
			rs_json_num(q, "motor_current_a", op->motor_current_a);
			rs_json_num(q, "motor_voltage_v", op->motor_voltage_v);
			rs_json_num(q, "supply_current_a", op->bus_current_a);
			rs_json_num(q, "electric_power_w", op->bus_power_w);
			rs_json_num(q, "g_per_w", gpw);
			cJSON *wa = cJSON_AddArrayToObject(q, "warnings");
			for (int k = 0; k < nw; k++)
				cJSON_AddItemToArray(wa, cJSON_CreateString(w[k]));
			cJSON_AddItemToArray(pts, q);
		} else if (csv) {
			const double v[] = {op->throttle, op->rpm, op->thrust_N, op->torque_Nm, op->shaft_power_w,
					    op->motor_current_a, op->motor_voltage_v, op->bus_current_a,
					    op->bus_power_w, gpw};
			char joined[ROTOR_MAX_WARNINGS * 201] = "";
			for (size_t k = 0; k < sizeof v / sizeof *v; k++) {
				csv_num(out.f, v[k]);
				fputc(',', out.f);
			}
			for (int k = 0; k < nw; k++) {
				strcat(joined, k ? ";" : "");
				strcat(joined, w[k]);
			}
			csv_field(out.f, joined);
			fputc('\n', out.f);
		} else {
			char gbuf[16];
			if (isfinite(gpw))
				snprintf(gbuf, sizeof gbuf, "%.2f", gpw);
			else
				snprintf(gbuf, sizeof gbuf, "-");
			fprintf(out.f, "%8.1f %7.0f %8.3f %7.0f %8.4f %7.1f %7.2f %7.2f %7.2f %7.1f %7s\n",
				100 * op->throttle, op->rpm, op->thrust_N, op->thrust_N / ROTOR_G0_MPS2 * 1000,
				op->torque_Nm, op->shaft_power_w, op->motor_current_a, op->motor_voltage_v,
				op->bus_current_a, op->bus_power_w, gbuf);
		}
	}
	if (!json && !csv && any_warning) {
		fputs("\nWarnings\n", out.f);
		for (int i = 0; i < n; i++) {
			char w[ROTOR_MAX_WARNINGS][200];
			int nw = bench_warnings(&rot, &atm, volts, &ops[i], w);
			for (int k = 0; k < nw; k++)
				fprintf(out.f, "  %.1f %% throttle, %.0f rpm: %s\n", 100 * ops[i].throttle,
					ops[i].rpm, w[k]);
		}
	}
	if (json && !json_print(out.f, root))
		rc = CLI_FAIL;
done:
	if (out.f)
		rc = out_close(&out, rc == CLI_OK) ? CLI_FAIL : rc;
	cJSON_Delete(root);
	free(ops);
	prop_model_free(pm);
	rs_db_close(db);
	return rc;
}

/* ---- rotorsizer point ---------------------------------------------------- */

#define DESIGN_USAGE \
	"DESIGN is an INI file with a [design] section and/or these options (the\n" \
	"command line wins over the file; INI keys use '_' for '-'):\n" \
	"  --rotors N | --frame LAYOUT [--spins PNPN..]  (layouts in data/frames.csv)\n" \
	"  --motor ID --prop ID --battery ID [--cells S] [--parallel P] --payload M\n" \
	"  [--frame-mass M] [--arm L] [--cg X,Y] [--inertia IXX,IYY,IZZ[,IXY,IXZ,IYZ]]\n" \
	"  [--drag-area CDA] [--planet P[,P...]] [--altitude H] [--temperature T]\n" \
	"  [--avionics-power W] [--usable F] [--name TEXT]\n"

static const char point_help[] =
	"usage: rotorsizer point [DESIGN] [--json] [--report DIR]\n"
	"Analyse one design: all-up mass and its budget, hover, full throttle, battery\n"
	"load, flight time (hover and mixed flight), payload margin, maximum tilt,\n"
	"climb rate and level speed from the trims, a rotor-out table with control\n"
	"margins, and warnings. Several planets are analysed side by side (the same\n"
	"vehicle). --report DIR writes DIR/report.md.\n" DESIGN_USAGE;

/* The keys of a design, shared by the options of point and trim and by the
 * INI file. */
static const char *const design_keys[] = {
	"rotors", "frame", "spins", "motor", "prop", "battery", "cells", "parallel", "payload",
	"frame-mass", "arm", "cg", "inertia", "drag-area", "planet", "altitude", "temperature",
	"avionics-power", "usable", "name", "scenarios", NULL};

#define DESIGN_OPTS                                                                        \
	{"rotors", true}, {"frame", true}, {"spins", true}, {"motor", true}, {"prop", true}, \
	{"battery", true}, {"cells", true}, {"parallel", true}, {"payload", true},          \
	{"frame-mass", true}, {"arm", true}, {"cg", true}, {"inertia", true},               \
	{"drag-area", true}, {"planet", true}, {"altitude", true}, {"temperature", true},   \
	{"avionics-power", true}, {"usable", true}, {"name", true}

static const struct optdef point_opts[] = {
	{"help", false}, DESIGN_OPTS, {"json", false}, {"report", true}, {NULL, false}};

/* INI keys are the option names with '_' for '-'; values are kept as strings
 * and parsed exactly like the options, so both paths share one check, and
 * a value's file, line and column go with it into the messages. */
struct ini_ctx {
	const char *path;
	struct ini_lines lines;
	char *vals[MAX_OPTS];
	int line[MAX_OPTS];
	int col[MAX_OPTS];
	struct rs_error err; /* the first error; later entries are ignored */
};

static int on_ini_entry(void *user, const char *section, const char *name, const char *value)
{
	struct ini_ctx *c = user;
	int lineno = c->lines.line;
	char key[64];
	if (c->err.msg[0])
		return 0;
	if (*section && strcmp(section, "design") != 0) {
		rs_error_set(&c->err, RS_EINVAL, c->path, lineno, 0,
			     "unknown section [%s] (expected [design])", section);
		return 0;
	}
	snprintf(key, sizeof key, "%s", name);
	for (char *p = key; *p; p++)
		if (*p == '_')
			*p = '-';
	int k = -1;
	for (int i = 0; design_keys[i]; i++)
		if (strcmp(design_keys[i], key) == 0)
			k = i;
	if (k < 0) {
		rs_error_set(&c->err, RS_EINVAL, c->path, lineno, ini_lines_column(&c->lines, name, false),
			     "unknown key '%s' (expected rotors, frame, spins, motor, prop, battery, cells, parallel, payload, frame_mass, arm, cg, inertia, drag_area, planet, altitude, temperature, avionics_power, usable, name, scenarios)",
			     name);
		return 0;
	}
	/* keys before any section header are [design] keys too */
	if (ini_lines_key(&c->lines, "design", key, c->path, &c->err) != RS_OK)
		return 0;
	free(c->vals[k]); /* (cannot be set: ini_lines_key refuses a second one) */
	c->vals[k] = strdup(value);
	c->line[k] = lineno;
	c->col[k] = ini_lines_column(&c->lines, value, true);
	if (!c->vals[k])
		rs_error_set(&c->err, RS_ENOMEM, c->path, lineno, 0, "out of memory");
	return c->vals[k] != NULL;
}

static int read_ini(const char *path, struct opts *o, struct ini_ctx *c)
{
	memset(c, 0, sizeof *c);
	c->path = path;
	FILE *f = fopen(path, "r");
	if (!f)
		return usage_error("%s: cannot open: %s", path, strerror(errno));
	ini_lines_init(&c->lines, f);
	int line = ini_parse_stream(ini_lines_read, &c->lines, on_ini_entry, c);
	fclose(f);
	/* the earliest error: inih goes on after a malformed line */
	if (line != 0 && (!c->err.msg[0] || line < c->err.line))
		return usage_error("%s:%d: malformed line (expected 'key = value' or '[section]')", path, line);
	if (c->err.msg[0])
		return usage_error("%s", c->err.msg);
	if (ini_lines_check(&c->lines, path, &c->err) != RS_OK)
		return usage_error("%s", c->err.msg);
	/* Command-line options win over the file. */
	o->file = path;
	for (int i = 0; design_keys[i]; i++) {
		int k = opt_index(o->defs, design_keys[i], strlen(design_keys[i]));
		if (c->vals[i] && k >= 0 && !o->set[k]) {
			o->val[k] = c->vals[i];
			o->set[k] = true;
			o->file_line[k] = c->line[i];
			o->file_col[k] = c->col[i];
		}
	}
	return CLI_OK;
}

static void ini_free(struct ini_ctx *c)
{
	for (int k = 0; k < MAX_OPTS; k++)
		free(c->vals[k]);
}

#define MAX_PLANETS 4

/* Up to n comma-separated numbers with units. */
static int opt_list(const struct opts *o, const char *name, enum unit_kind kind, int nmin, int nmax,
		    double *v, int *count)
{
	const char *s = opt(o, name);
	char buf[512], what[640];
	*count = 0;
	if (!s)
		return CLI_OK;
	opt_what(o, name, what, sizeof what);
	if (strlen(s) >= sizeof buf)
		return usage_error("%s: the list is longer than %zu characters", what, sizeof buf - 1);
	snprintf(buf, sizeof buf, "%s", s);
	for (char *rest = buf, *tok; (tok = strsep(&rest, ","));) {
		struct rs_error err;
		if (*count >= nmax)
			return usage_error("%s: at most %d values, got \"%s\"", what, nmax, s);
		if (!tok[strspn(tok, " \t")])
			return usage_error("%s: an empty item in the list \"%s\"", what, s);
		if (units_parse(tok, kind, what, &v[(*count)++], &err) != RS_OK)
			return usage_error("%s", err.msg);
	}
	if (*count < nmin)
		return usage_error("%s: expected at least %d comma-separated values, got \"%s\"", what, nmin, s);
	return CLI_OK;
}

static int design_from(const struct opts *o, const struct rs_db *db, const char *cmd, struct design *d,
		       const struct planet **planets, int *nplanets)
{
	int rc, count;
	struct rs_error err;
	double payload = NAN, frame = NAN, usable = DESIGN_USABLE_FRACTION, cg[2] = {0, 0};
	design_defaults(d);
	rs_error_clear(&err);
	static const char *const required[] = {"motor", "prop", "battery", "payload"};
	for (size_t i = 0; i < sizeof required / sizeof *required; i++)
		if (!opt(o, required[i]))
			return usage_error("%s: --%s is required (or '%s' in the design file)", cmd,
					   required[i], required[i]);
	if (!opt(o, "rotors") && !opt(o, "frame"))
		return usage_error("%s: --rotors N or --frame LAYOUT is required", cmd);
	if ((rc = opt_int(o, "rotors", 3, FRAME_MAX_ROTORS, &d->rotors)) ||
	    (rc = opt_int(o, "cells", 1, 30, &d->cells)) ||
	    (rc = opt_int(o, "parallel", 1, 20, &d->parallel)) ||
	    (rc = opt_value(o, "payload", UNIT_MASS, 0, 1000, &payload)) ||
	    (rc = opt_value(o, "frame-mass", UNIT_MASS, 0, 1000, &frame)) ||
	    (rc = opt_value(o, "arm", UNIT_LENGTH, 0.02, 20, &d->arm_m)) ||
	    (rc = opt_value(o, "drag-area", UNIT_NONE, 0, 100, &d->cda_m2)) ||
	    (rc = opt_value(o, "altitude", UNIT_LENGTH, -1000, 30000, &d->altitude_m)) ||
	    (rc = opt_value(o, "temperature", UNIT_TEMPERATURE, 1, 1000, &d->temperature_K)) ||
	    (rc = opt_value(o, "avionics-power", UNIT_POWER, 0, 10000, &d->avionics_w)) ||
	    (rc = opt_value(o, "usable", UNIT_NONE, 0.05, 1, &usable)) ||
	    (rc = opt_list(o, "cg", UNIT_LENGTH, 2, 2, cg, &count)) ||
	    (rc = opt_list(o, "inertia", UNIT_NONE, 3, 6, d->inertia, &count)))
		return rc;
	if (count) {
		char what[640];
		const char *why = frame_inertia_problem(d->inertia);
		d->has_inertia = true;
		if (why)
			return usage_error("%s: %s (got \"%s\")", opt_what(o, "inertia", what, sizeof what), why,
					   opt(o, "inertia"));
	}
	d->cg_offset_m[0] = cg[0];
	d->cg_offset_m[1] = cg[1];
	d->payload_kg = payload;
	d->frame_mass_kg = frame;
	d->usable_fraction = usable;
	if (opt(o, "frame")) {
		if (!(d->layout = rs_db_layout(db, opt(o, "frame"), &err)))
			return opt_report(o, "frame", &err);
		if (opt(o, "rotors") && d->rotors != d->layout->n)
			return usage_error("%s: --rotors %d contradicts --frame %s (%d rotors)", cmd, d->rotors,
					   d->layout->id, d->layout->n);
		d->rotors = d->layout->n;
	}
	char what[640];
	if (opt(o, "spins")) {
		opt_what(o, "spins", what, sizeof what);
		if (strlen(opt(o, "spins")) != (size_t)d->rotors)
			return usage_error("%s: %d rotors, but the pattern \"%s\" has %zu letters", what, d->rotors,
					   opt(o, "spins"), strlen(opt(o, "spins")));
		snprintf(d->spins, sizeof d->spins, "%s", opt(o, "spins"));
		for (char *p = d->spins; *p; p++)
			if (*p != 'P' && *p != 'N' && *p != 'p' && *p != 'n')
				return usage_error("%s: expected only P and N, got \"%s\"", what, d->spins);
	}
	if (!(d->motor = rs_db_motor(db, opt(o, "motor"), &err)))
		return opt_report(o, "motor", &err);
	if (!(d->prop = rs_db_prop(db, opt(o, "prop"), &err)))
		return opt_report(o, "prop", &err);
	if (!(d->battery = rs_db_battery(db, opt(o, "battery"), &err)))
		return opt_report(o, "battery", &err);
	char list[256];
	const char *pl = opt(o, "planet") ? opt(o, "planet") : "earth";
	opt_what(o, "planet", what, sizeof what);
	if (strlen(pl) >= sizeof list)
		return usage_error("%s: the list is longer than %zu characters", what, sizeof list - 1);
	snprintf(list, sizeof list, "%s", pl);
	*nplanets = 0;
	for (char *rest = list, *tok; (tok = strsep(&rest, ","));) {
		tok += strspn(tok, " \t");
		for (size_t len = strlen(tok); len && (tok[len - 1] == ' ' || tok[len - 1] == '\t');)
			tok[--len] = '\0';
		if (!*tok)
			return usage_error("%s: an empty item in the list \"%s\"", what, pl);
		if (*nplanets >= MAX_PLANETS)
			return usage_error("%s: at most %d planets", what, MAX_PLANETS);
		if (!(planets[*nplanets] = rs_db_planet(db, tok, &err)))
			return opt_report(o, "planet", &err);
		for (int i = 0; i < *nplanets; i++)
			if (planets[i] == planets[*nplanets])
				return usage_error("%s: '%s' is in the list twice", what, tok);
		(*nplanets)++;
	}
	return CLI_OK;
}

static cJSON *op_json(const struct rotor_op *op, const struct bus_op *bus)
{
	cJSON *h = cJSON_CreateObject();
	rs_json_num(h, "throttle", op->throttle);
	rs_json_num(h, "rpm", op->rpm);
	rs_json_num(h, "thrust_n", op->thrust_N);
	rs_json_num(h, "torque_nm", op->torque_Nm);
	rs_json_num(h, "motor_current_a", op->motor_current_a);
	rs_json_num(h, "motor_voltage_v", op->motor_voltage_v);
	rs_json_num(h, "battery_voltage_v", bus->v_bus);
	rs_json_num(h, "battery_current_a", bus->current_a);
	rs_json_num(h, "battery_c_rate", bus->c_rate);
	rs_json_num(h, "electric_power_w", bus->power_w);
	rs_json_num(h, "shaft_power_w", op->shaft_power_w);
	rs_json_num(h, "motor_efficiency", op->motor_efficiency);
	rs_json_num(h, "esc_efficiency", op->esc_efficiency);
	rs_json_num(h, "tip_mach", op->tip_mach);
	rs_json_num(h, "stall_fraction", op->stall_fraction);
	return h;
}

/* The drive model's measured band (accuracy.h), or null when none is shipped. */
static void accuracy_json(cJSON *j, const struct rs_accuracy *a)
{
	if (!a || !a->known) {
		cJSON_AddNullToObject(j, "accuracy");
		return;
	}
	cJSON *o = cJSON_AddObjectToObject(j, "accuracy");
	rs_json_num(o, "power_rms", a->power_rms);
	rs_json_num(o, "power_mean", a->power_mean);
	rs_json_num(o, "full_throttle_thrust_rms", a->thrust_rms);
	rs_json_num(o, "full_throttle_thrust_mean", a->thrust_mean);
	cJSON_AddStringToObject(o, "source", a->source);
}

static cJSON *point_json(const struct design *d, const struct point_result *r,
			 const struct rs_accuracy *acc)
{
	cJSON *j = cJSON_CreateObject();
	cJSON_AddStringToObject(j, "planet", r->planet);
	cJSON_AddNumberToObject(j, "rotors", d->rotors);
	cJSON_AddStringToObject(j, "motor", d->motor->id);
	cJSON_AddStringToObject(j, "prop", d->prop->id);
	cJSON_AddStringToObject(j, "battery", d->battery->id);
	cJSON_AddNumberToObject(j, "cells", r->pack.ns);
	cJSON_AddNumberToObject(j, "parallel", r->pack.np);
	rs_json_num(j, "payload_kg", d->payload_kg);
	cJSON *a = cJSON_AddObjectToObject(j, "atmosphere");
	rs_json_num(a, "altitude_m", d->altitude_m);
	rs_json_num(a, "temperature_k", r->atm.T_K);
	rs_json_num(a, "pressure_pa", r->atm.p_Pa);
	rs_json_num(a, "density_kg_per_m3", r->atm.rho_kg_per_m3);
	rs_json_num(a, "speed_of_sound_mps", r->atm.a_mps);
	rs_json_num(a, "gravity_mps2", r->atm.g_mps2);
	rs_json_num(j, "auw_kg", r->mass.total_kg);
	cJSON *m = cJSON_AddObjectToObject(j, "mass");
	rs_json_num(m, "frame_kg", r->mass.frame_kg);
	rs_json_num(m, "motors_kg", r->mass.motors_kg);
	rs_json_num(m, "props_kg", r->mass.props_kg);
	rs_json_num(m, "escs_kg", r->mass.escs_kg);
	rs_json_num(m, "battery_kg", r->mass.battery_kg);
	rs_json_num(m, "avionics_kg", r->mass.avionics_kg);
	rs_json_num(m, "wiring_kg", r->mass.wiring_kg);
	rs_json_num(m, "payload_kg", r->mass.payload_kg);
	rs_json_num(m, "arm_length_m", r->mass.arm_length_m);
	cJSON_AddBoolToObject(m, "frame_estimated", r->mass.frame_estimated);
	cJSON_AddBoolToObject(m, "props_estimated", r->mass.props_estimated);
	rs_json_num(j, "esc_rating_a", r->esc.max_current_a);
	rs_json_num(j, "thrust_to_weight", r->thrust_to_weight);
	cJSON_AddBoolToObject(j, "can_hover", r->can_hover);
	if (r->can_hover) {
		cJSON *h = op_json(&r->hover, &r->hover_bus);
		rs_json_num(h, "figure_of_merit", r->hover_figure_of_merit);
		rs_json_num(h, "total_efficiency", r->hover_total_efficiency);
		rs_json_num(h, "g_per_w", r->hover_g_per_w);
		rs_json_num(h, "throttle_end_of_flight", r->hover_throttle_end);
		cJSON_AddItemToObject(j, "hover", h);
	} else {
		cJSON_AddNullToObject(j, "hover");
		cJSON_AddStringToObject(j, "reason", r->hover_reason);
	}
	cJSON *mx = op_json(&r->max, &r->max_bus);
	cJSON_AddItemToObject(j, "max", mx);
	rs_json_num(j, "usable_capacity_ah", r->usable_capacity_Ah);
	rs_json_num(j, "flight_time_hover_min", r->flight_time_hover_s / 60.0);
	rs_json_num(j, "flight_time_mixed_min", r->flight_time_mixed_s / 60.0);
	rs_json_num(j, "max_payload_kg", r->max_payload_kg);
	rs_json_num(j, "max_payload_throttle", POINT_THROTTLE_LIMIT);
	rs_json_num(j, "max_tilt_deg", r->max_tilt_deg);
	rs_json_num(j, "climb_rate_mps", r->climb_rate_mps);
	rs_json_num(j, "max_speed_mps", r->max_speed_mps);
	rs_json_num(j, "hover_acai", r->trims.hover.acai);
	rs_json_num(j, "hover_acai_no_yaw", r->trims.hover.acai_no_yaw);
	cJSON *ro = cJSON_AddArrayToObject(j, "rotor_out");
	for (int i = 0; i < r->trims.n_out; i++) {
		const struct trimset_case *c = &r->trims.rotor_out[i];
		cJSON *o = cJSON_CreateObject();
		cJSON_AddNumberToObject(o, "rotor", i + 1);
		cJSON_AddStringToObject(o, "verdict", trimset_case_verdict(c));
		rs_json_num(o, "acai", c->verdict == TS_TRIM_ONLY ? 0.0 : c->acai);
		rs_json_num(o, "acai_no_yaw", c->acai_no_yaw);
		rs_json_num(o, "max_throttle", c->max_throttle);
		rs_json_num(o, "power_increase", c->power_increase);
		cJSON_AddItemToArray(ro, o);
	}
	accuracy_json(j, acc);
	cJSON *w = cJSON_AddArrayToObject(j, "warnings");
	for (int i = 0; i < r->nwarnings; i++)
		cJSON_AddItemToArray(w, cJSON_CreateString(r->warnings[i]));
	return j;
}

static int cmd_point(int argc, char **argv, const struct globals *g)
{
	struct opts o;
	struct ini_ctx ini;
	int rc = parse_opts(argc, argv, point_opts, &o, "point");
	memset(&ini, 0, sizeof ini);
	if (rc)
		return rc;
	if (flag(&o, "help")) {
		fputs(point_help, stdout);
		return CLI_OK;
	}
	if (o.npos > 1)
		return usage_error("point: one design file at most, got '%s' and '%s'", o.pos[0], o.pos[1]);
	if (o.npos == 1 && (rc = read_ini(o.pos[0], &o, &ini))) {
		ini_free(&ini);
		return rc;
	}
	struct rs_db *db = open_db(g, &rc);
	struct point_result res[MAX_PLANETS];
	const struct planet *planets[MAX_PLANETS];
	struct design d;
	struct out out = {0};
	int np = 0;
	cJSON *root = NULL;
	if (!db)
		goto done;
	if ((rc = design_from(&o, db, "point", &d, planets, &np)))
		goto done;
	/* The same vehicle on every planet: ESCs rated for the largest
	 * full-throttle current of any of them. */
	{
		struct rs_error err;
		rs_error_clear(&err);
		if (design_same_vehicle(&d, planets, np, db, &err) != RS_OK) {
			rc = report_error(&err);
			goto done;
		}
	}
	for (int i = 0; i < np; i++) {
		struct rs_error err;
		rs_error_clear(&err);
		d.planet = planets[i];
		if (point_analyse(&d, db, &res[i], &err) != RS_OK) {
			rc = report_error(&err);
			goto done;
		}
	}
	if (!out_open(&out)) {
		rc = CLI_FAIL;
		goto done;
	}
	struct report_point rp = {&d, res, np, opt(&o, "name"), g->cmdline, rs_db_accuracy(db)};
	if (flag(&o, "json")) {
		if (np == 1) {
			root = point_json(&d, &res[0], rs_db_accuracy(db));
		} else {
			root = cJSON_CreateObject();
			cJSON *arr = cJSON_AddArrayToObject(root, "planets");
			for (int i = 0; i < np; i++) {
				d.planet = planets[i];
				cJSON_AddItemToArray(arr, point_json(&d, &res[i], rs_db_accuracy(db)));
			}
		}
		json_print(out.f, root);
	} else {
		report_point_text(out.f, &rp);
	}
	if (opt(&o, "report")) {
		struct rs_error err;
		rs_error_clear(&err);
		if (report_point_write(opt(&o, "report"), &rp, &err) != RS_OK) {
			rc = report_error(&err); /* as `report --out`: a refused place is exit 2 */
			goto done;
		}
	}
done:
	if (out.f)
		rc = out_close(&out, rc == CLI_OK) ? CLI_FAIL : rc;
	cJSON_Delete(root);
	rs_db_close(db);
	ini_free(&ini);
	return rc;
}

/* ---- rotorsizer report ---------------------------------------------------- */

static const char report_help[] =
	"usage: rotorsizer report [DESIGN] [--out DIR]\n"
	"       rotorsizer report --from RESULTS.json [--top K] [--out DIR]\n"
	"The build report of one design, or of the best builds of a 'select --json'\n"
	"output or a sweep summary (OUT-summary.json; its first objective's best list,\n"
	"each build on every planet the sweep evaluated the same vehicle on): a summary\n"
	"card, bill of materials, plots (SVG) with their data (CSV), the trims, every\n"
	"single rotor failure simulated, an Earth vs Titan comparison, warnings, the\n"
	"models' measured accuracy and the command that reproduces it. Writes\n"
	"DIR/index.html (no script, no network resource: the folder is the whole\n"
	"report), DIR/report.md, DIR/card.json, DIR/plots/ and DIR/data/ (several\n"
	"builds: DIR/build-K/ each, ranked in DIR/index.html), through a temporary\n"
	"folder moved into place; only an earlier report is ever replaced. DIR\n"
	"defaults to reports/NAME, NAME the design or results file's name.\n" DESIGN_USAGE;

static const struct optdef report_opts[] = {
	{"help", false}, DESIGN_OPTS, {"out", true}, {"from", true}, {"top", true}, {NULL, false}};

#define REPORT_MAX_BUILDS 20

/* reports/<name of path without folder and extension> */
static void default_report_dir(const char *path, char *out, size_t n)
{
	const char *base = path ? strrchr(path, '/') : NULL;
	base = base ? base + 1 : path ? path : "design";
	const char *dot = strrchr(base, '.');
	int len = dot && dot != base ? (int)(dot - base) : (int)strlen(base);
	snprintf(out, n, "reports/%.*s", len, base);
}

static const char *json_str(const cJSON *o, const char *key)
{
	const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
	return cJSON_IsString(v) ? v->valuestring : NULL;
}

/* One build of a results file as a design and its planets. */
static int design_from_row(const char *path, int k, const cJSON *row, const struct rs_db *db, struct design *d,
			   const struct planet **planets, int *np)
{
	struct rs_error err;
	static const char *const keys[] = {"frame", "motor", "prop", "battery", "planet"};
	design_defaults(d);
	for (size_t i = 0; i < sizeof keys / sizeof *keys; i++)
		if (!json_str(row, keys[i]))
			return usage_error("%s: build %d: no string '%s'", path, k + 1, keys[i]);
	const cJSON *cells = cJSON_GetObjectItemCaseSensitive(row, "cells");
	const cJSON *par = cJSON_GetObjectItemCaseSensitive(row, "parallel");
	const cJSON *pay = cJSON_GetObjectItemCaseSensitive(row, "payload_kg");
	const cJSON *alt = cJSON_GetObjectItemCaseSensitive(row, "altitude_m");
	if (!cJSON_IsNumber(cells) || cells->valuedouble < 1 || cells->valuedouble > 30 ||
	    cells->valuedouble != floor(cells->valuedouble))
		return usage_error("%s: build %d: 'cells' must be a whole number 1-30", path, k + 1);
	if (!cJSON_IsNumber(par) || par->valuedouble < 1 || par->valuedouble > 20 ||
	    par->valuedouble != floor(par->valuedouble))
		return usage_error("%s: build %d: 'parallel' must be a whole number 1-20", path, k + 1);
	if (!cJSON_IsNumber(pay) || !(pay->valuedouble >= 0 && pay->valuedouble <= 1000))
		return usage_error("%s: build %d: 'payload_kg' must be a number 0-1000", path, k + 1);
	if (alt && !cJSON_IsNull(alt) && (!cJSON_IsNumber(alt) || !(alt->valuedouble >= -1000 && alt->valuedouble <= 30000)))
		return usage_error("%s: build %d: 'altitude_m' must be a number -1000 to 30000", path, k + 1);
	d->cells = (int)cells->valuedouble;
	d->parallel = (int)par->valuedouble;
	d->payload_kg = pay->valuedouble;
	if (cJSON_IsNumber(alt))
		d->altitude_m = alt->valuedouble;
	if (!(d->layout = rs_db_layout(db, json_str(row, "frame"), &err)) ||
	    !(d->motor = rs_db_motor(db, json_str(row, "motor"), &err)) ||
	    !(d->prop = rs_db_prop(db, json_str(row, "prop"), &err)) ||
	    !(d->battery = rs_db_battery(db, json_str(row, "battery"), &err)) ||
	    !(planets[0] = rs_db_planet(db, json_str(row, "planet"), &err))) {
		fprintf(stderr, "rotorsizer: %s: build %d: %s\n", path, k + 1, err.msg);
		return CLI_FAIL;
	}
	d->rotors = d->layout->n;
	*np = 1;
	/* a sweep's same vehicle on the other planets */
	const cJSON *same = cJSON_GetObjectItemCaseSensitive(row, "same_vehicle"), *e;
	cJSON_ArrayForEach(e, same) {
		const char *pl = json_str(e, "planet");
		if (!pl || *np >= BUILDREPORT_MAX_PLANETS)
			continue;
		if (!(planets[*np] = rs_db_planet(db, pl, &err))) {
			fprintf(stderr, "rotorsizer: %s: build %d: %s\n", path, k + 1, err.msg);
			return CLI_FAIL;
		}
		(*np)++;
	}
	return CLI_OK;
}

/* The builds of a select output ({"builds":[...]}) or of a sweep summary
 * ({"planets":[{"best":{"<objective>":[...]}}]}: the first planet's first
 * objective). */
static int results_rows(const char *path, const cJSON *root, const cJSON **rows)
{
	const cJSON *b = cJSON_GetObjectItemCaseSensitive(root, "builds");
	if (cJSON_IsArray(b)) {
		*rows = b;
		return CLI_OK;
	}
	const cJSON *pl = cJSON_GetObjectItemCaseSensitive(root, "planets");
	const cJSON *best = cJSON_IsArray(pl) && cJSON_GetArraySize(pl) > 0
				    ? cJSON_GetObjectItemCaseSensitive(cJSON_GetArrayItem(pl, 0), "best")
				    : NULL;
	if (cJSON_IsObject(best) && best->child && cJSON_IsArray(best->child)) {
		*rows = best->child;
		return CLI_OK;
	}
	return usage_error("%s: not a results file (expected the JSON of 'select --json' with \"builds\", or a "
			   "sweep summary with \"planets\"[0].\"best\")",
			   path);
}

static int cmd_report(int argc, char **argv, const struct globals *g)
{
	struct opts o;
	struct ini_ctx ini;
	int rc = parse_opts(argc, argv, report_opts, &o, "report");
	memset(&ini, 0, sizeof ini);
	if (rc)
		return rc;
	if (flag(&o, "help")) {
		fputs(report_help, stdout);
		return CLI_OK;
	}
	const char *from = opt(&o, "from");
	int top = 3;
	if (!from && opt(&o, "top"))
		return usage_error("report: --top goes with --from");
	if (from && o.npos)
		return usage_error("report: --from RESULTS.json or a design, not both");
	if (from) {
		for (int i = 0; design_keys[i]; i++)
			if (opt(&o, design_keys[i]))
				return usage_error("report: --%s does not go with --from", design_keys[i]);
	}
	if ((rc = opt_int(&o, "top", 1, REPORT_MAX_BUILDS, &top)))
		return rc;
	if (o.npos > 1)
		return usage_error("report: one design file at most, got '%s' and '%s'", o.pos[0], o.pos[1]);
	if (o.npos == 1 && (rc = read_ini(o.pos[0], &o, &ini))) {
		ini_free(&ini);
		return rc;
	}
	char dir[PATH_MAX];
	if (opt(&o, "out"))
		snprintf(dir, sizeof dir, "%s", opt(&o, "out"));
	else
		default_report_dir(from ? from : o.npos ? o.pos[0] : NULL, dir, sizeof dir);
	struct rs_db *db = open_db(g, &rc);
	struct buildreport *reps[REPORT_MAX_BUILDS] = {0};
	int nrep = 0;
	char *text = NULL;
	cJSON *root = NULL;
	if (!db)
		goto done;
	if (from) {
		const cJSON *rows = NULL, *row;
		struct rs_error err;
		size_t len;
		if (!(text = rs_read_file(from, &len, &err))) {
			rc = report_error(&err);
			goto done;
		}
		if (!(root = cJSON_Parse(text))) {
			const char *at = cJSON_GetErrorPtr();
			long line = 1, col = 1;
			for (const char *c = text; at && c < at && *c; c++) {
				if (*c == '\n') {
					line++;
					col = 1;
				} else {
					col++;
				}
			}
			rc = usage_error("%s:%ld:%ld: malformed JSON", from, line, col);
			goto done;
		}
		if ((rc = results_rows(from, root, &rows)))
			goto done;
		if (cJSON_GetArraySize(rows) == 0) {
			rc = usage_error("%s: no builds in the results (nothing passed?)", from);
			goto done;
		}
		cJSON_ArrayForEach(row, rows) {
			struct design d;
			const struct planet *planets[BUILDREPORT_MAX_PLANETS];
			int np = 0;
			char title[256], note[512];
			if (nrep >= top)
				break;
			if ((rc = design_from_row(from, nrep, row, db, &d, planets, &np)))
				goto done;
			snprintf(title, sizeof title, "Build %d: %s, %s, %s", nrep + 1, d.motor->id, d.prop->id, d.battery->id);
			snprintf(note, sizeof note, "Build %d of %.400s.", nrep + 1, from);
			struct buildreport_opts bo = {title, NULL, note};
			char cmd[8192], num[64], list[256];
			bool fits = shell_globals(cmd, sizeof cmd, g);
			const char *args[] = {"report", "--frame", d.layout->id, "--motor", d.motor->id, "--prop", d.prop->id,
					      "--battery", d.battery->id};
			for (size_t i = 0; i < sizeof args / sizeof *args; i++)
				fits = fits && shell_append(cmd, sizeof cmd, args[i]);
			snprintf(num, sizeof num, "%d", d.cells);
			fits = fits && shell_append(cmd, sizeof cmd, "--cells") && shell_append(cmd, sizeof cmd, num);
			snprintf(num, sizeof num, "%d", d.parallel);
			fits = fits && shell_append(cmd, sizeof cmd, "--parallel") && shell_append(cmd, sizeof cmd, num);
			snprintf(num, sizeof num, "%.15gkg", d.payload_kg);
			fits = fits && shell_append(cmd, sizeof cmd, "--payload") && shell_append(cmd, sizeof cmd, num);
			snprintf(num, sizeof num, "%.15gm", d.altitude_m);
			fits = fits && shell_append(cmd, sizeof cmd, "--altitude") && shell_append(cmd, sizeof cmd, num);
			snprintf(list, sizeof list, "%s", planets[0]->id);
			for (int i = 1; i < np; i++)
				snprintf(list + strlen(list), sizeof list - strlen(list), ",%s", planets[i]->id);
			fits = fits && shell_append(cmd, sizeof cmd, "--planet") && shell_append(cmd, sizeof cmd, list);
			bo.cmdline = fits ? cmd : NULL;
			rs_error_clear(&err);
			if (buildreport_collect(&d, planets, np, db, &bo, &reps[nrep], &err) != RS_OK) {
				rc = report_error(&err);
				goto done;
			}
			nrep++;
		}
	} else {
		struct design d;
		const struct planet *planets[MAX_PLANETS];
		int np = 0;
		struct rs_error err;
		if ((rc = design_from(&o, db, "report", &d, planets, &np)))
			goto done;
		struct buildreport_opts bo = {opt(&o, "name"), g->cmdline, NULL};
		rs_error_clear(&err);
		if (buildreport_collect(&d, planets, np, db, &bo, &reps[0], &err) != RS_OK) {
			rc = report_error(&err);
			goto done;
		}
		nrep = 1;
	}
	{
		struct rs_error err;
		rs_error_clear(&err);
		if (buildreport_write((const struct buildreport *const *)reps, nrep, dir, g->cmdline, &err) != RS_OK) {
			rc = report_error(&err);
			goto done;
		}
	}
	printf("%s/index.html: the report of %d build%s\n", dir, nrep, nrep > 1 ? "s" : "");
done:
	for (int i = 0; i < nrep; i++)
		buildreport_free(reps[i]);
	cJSON_Delete(root);
	free(text);
	rs_db_close(db);
	ini_free(&ini);
	return rc;
}

/* ---- rotorsizer trim ------------------------------------------------------ */

static const char trim_help[] =
	"usage: rotorsizer trim [DESIGN] --case CASE[,CASE...] [--json]\n"
	"Steady-flight trims with NLopt (SLSQP with analytic gradients, COBYLA as the\n"
	"fallback; residuals checked after every solve) and the control margin (the\n"
	"available control authority index of Du et al. 2015, with and without yaw).\n"
	"CASE: hover | cg:X,Y (hover with the CG offset, m) | climb:RATE | forward:SPEED\n"
	"      | tilt:DEG | max-tilt | max-climb | max-speed | rotor-out[:N] | all\n"
	"(rotor-out without N: each rotor in turn; all: hover, the three max cases and\n"
	"every rotor out).\n" DESIGN_USAGE;

static const struct optdef trim_opts[] = {
	{"help", false}, DESIGN_OPTS, {"case", true}, {"json", false}, {NULL, false}};

#define MAX_CASES 40

struct case_req {
	struct trim_case c;
	bool has_cg;
	double cg[2];
};

static int parse_cases(const char *list, int n_rotors, struct case_req *req, int *nreq)
{
	char buf[1024];
	struct rs_error err;
	snprintf(buf, sizeof buf, "%s", list);
	*nreq = 0;
	/* commas also separate cg:X,Y's numbers: rejoin those */
	char *tok[MAX_CASES * 2];
	int nt = 0;
	for (char *save = NULL, *t = strtok_r(buf, ",", &save); t && nt < MAX_CASES * 2; t = strtok_r(NULL, ",", &save))
		tok[nt++] = t;
	for (int i = 0; i < nt; i++) {
		char one[128];
		if (strncmp(tok[i], "cg:", 3) == 0 && i + 1 < nt) {
			snprintf(one, sizeof one, "%s,%s", tok[i], tok[i + 1]);
			i++;
		} else {
			snprintf(one, sizeof one, "%s", tok[i]);
		}
		const char *expand[MAX_CASES];
		char names[MAX_CASES][32];
		int ne = 0;
		if (strcmp(one, "all") == 0 || strcmp(one, "rotor-out") == 0) {
			if (strcmp(one, "all") == 0) {
				expand[ne++] = "hover";
				expand[ne++] = "max-tilt";
				expand[ne++] = "max-climb";
				expand[ne++] = "max-speed";
			}
			for (int k = 0; k < n_rotors; k++) {
				snprintf(names[k], sizeof names[k], "rotor-out:%d", k + 1);
				expand[ne++] = names[k];
			}
		} else {
			expand[ne++] = one;
		}
		for (int k = 0; k < ne; k++) {
			if (*nreq >= MAX_CASES)
				return usage_error("option --case: at most %d cases", MAX_CASES);
			struct case_req *r = &req[(*nreq)++];
			char what[160];
			if (trim_case_parse(expand[k], &r->c, r->cg, &r->has_cg, &err) != RS_OK) {
				snprintf(what, sizeof what, "option --case: %.140s", err.msg);
				return usage_error("%s", what);
			}
			if (r->c.failed_rotor > n_rotors)
				return usage_error("option --case: rotor-out:%d, but the design has %d rotors",
						   r->c.failed_rotor, n_rotors);
		}
	}
	if (*nreq == 0)
		return usage_error("option --case: no case given");
	return CLI_OK;
}

static cJSON *trim_json(const struct trimset_case *tc, const char *planet)
{
	const struct trim_result *r = &tc->trim;
	cJSON *j = cJSON_CreateObject();
	cJSON_AddStringToObject(j, "case", r->name);
	if (planet)
		cJSON_AddStringToObject(j, "planet", planet);
	if (r->failed_rotor)
		cJSON_AddNumberToObject(j, "failed_rotor", r->failed_rotor);
	else
		cJSON_AddNullToObject(j, "failed_rotor");
	cJSON_AddBoolToObject(j, "trimmed", r->trimmed);
	cJSON_AddBoolToObject(j, "controllable", tc->verdict == TS_CONTROLLABLE);
	cJSON_AddBoolToObject(j, "controllable_no_yaw", r->trimmed && tc->controllable_no_yaw);
	cJSON_AddStringToObject(j, "verdict", trimset_case_verdict(tc));
	rs_json_num(j, "acai", tc->acai);
	rs_json_num(j, "acai_no_yaw", tc->acai_no_yaw);
	cJSON *rpm = cJSON_AddArrayToObject(j, "rotor_rpm"), *thr = cJSON_AddArrayToObject(j, "throttle");
	cJSON *thrust = cJSON_AddArrayToObject(j, "thrust_n");
	for (int i = 0; i < r->n; i++) {
		cJSON_AddItemToArray(rpm, r->trimmed ? cJSON_CreateNumber(r->rpm[i]) : cJSON_CreateNull());
		cJSON_AddItemToArray(thr, r->trimmed ? cJSON_CreateNumber(r->throttle[i]) : cJSON_CreateNull());
		cJSON_AddItemToArray(thrust, r->trimmed ? cJSON_CreateNumber(r->thrust_N[i]) : cJSON_CreateNull());
	}
	rs_json_num(j, "electric_power_w", r->trimmed ? r->electric_power_w : (double)NAN);
	rs_json_num(j, "battery_voltage_v", r->trimmed ? r->v_bus : (double)NAN);
	rs_json_num(j, "tilt_deg", r->trimmed ? r->tilt_deg : (double)NAN);
	rs_json_num(j, "speed_mps", r->trimmed ? r->speed_mps : (double)NAN);
	rs_json_num(j, "climb_mps", r->trimmed ? r->climb_mps : (double)NAN);
	rs_json_num(j, "max_throttle", tc->max_throttle);
	rs_json_num(j, "residual_force_n", r->residual_force_N);
	rs_json_num(j, "residual_moment_nm", r->residual_moment_Nm);
	cJSON_AddStringToObject(j, "algorithm", r->algorithm ? r->algorithm : "");
	if (r->trimmed)
		cJSON_AddNullToObject(j, "reason");
	else
		cJSON_AddStringToObject(j, "reason", r->reason);
	return j;
}

static void trim_text(FILE *f, const struct trimset_case *tc)
{
	const struct trim_result *r = &tc->trim;
	fprintf(f, "%-14s %-29s", r->name, trimset_case_verdict(tc));
	if (!r->trimmed) {
		fprintf(f, " %s\n", r->reason);
		return;
	}
	fprintf(f, " %8.3f %8.3f %8.1f %6.1f %6.2f %6.2f %5.0f %%  rpm", tc->acai, tc->acai_no_yaw,
		r->electric_power_w, r->tilt_deg, r->speed_mps, r->climb_mps, 100 * tc->max_throttle);
	for (int i = 0; i < r->n; i++)
		fprintf(f, " %.0f", r->rpm[i]);
	fputc('\n', f);
}

static int cmd_trim(int argc, char **argv, const struct globals *g)
{
	struct opts o;
	struct ini_ctx ini;
	memset(&ini, 0, sizeof ini);
	int rc = parse_opts(argc, argv, trim_opts, &o, "trim");
	if (rc)
		return rc;
	if (flag(&o, "help")) {
		fputs(trim_help, stdout);
		return CLI_OK;
	}
	if (o.npos > 1)
		return usage_error("trim: one design file at most");
	if (o.npos == 1 && (rc = read_ini(o.pos[0], &o, &ini))) {
		ini_free(&ini);
		return rc;
	}
	struct rs_db *db = open_db(g, &rc);
	const struct planet *planets[MAX_PLANETS];
	struct design d;
	struct out out = {0};
	cJSON *root = NULL, *arr = NULL;
	int np = 0, nreq = 0;
	static struct case_req req[MAX_CASES];
	if (!db)
		goto done;
	if ((rc = design_from(&o, db, "trim", &d, planets, &np)))
		goto done;
	if (!opt(&o, "case")) {
		rc = usage_error("trim: --case is required (try --case all)");
		goto done;
	}
	if ((rc = parse_cases(opt(&o, "case"), d.rotors, req, &nreq)))
		goto done;
	{
		struct rs_error err;
		rs_error_clear(&err);
		if (design_same_vehicle(&d, planets, np, db, &err) != RS_OK) {
			rc = report_error(&err);
			goto done;
		}
	}
	if (!out_open(&out)) {
		rc = CLI_FAIL;
		goto done;
	}
	bool json = flag(&o, "json");
	if (json) {
		root = cJSON_CreateObject();
		arr = cJSON_AddArrayToObject(root, "cases");
	}
	for (int p = 0; p < np; p++) {
		struct design_build b;
		struct rs_error err;
		rs_error_clear(&err);
		d.planet = planets[p];
		if (design_build(&d, db, &b, &err) != RS_OK) {
			rc = report_error(&err);
			goto done;
		}
		if (!json) {
			fprintf(out.f, "%s on %s: %d rotors (%s), all-up mass %.3f kg, weight %.2f N\n",
				d.layout ? d.layout->id : "flat ring", planets[p]->id, b.veh.n,
				b.layout.description, b.veh.mass_kg, b.veh.mass_kg * b.atm.g_mps2);
			fprintf(out.f, "%-14s %-29s %8s %8s %8s %6s %6s %6s %7s\n", "case", "verdict", "acai",
				"no_yaw", "power_w", "tilt", "speed", "climb", "max_thr");
		}
		/* k of the healthy hover, for the failed rotor's column of B */
		struct trimset_case hover;
		struct trim_case hc;
		trim_case_parse("hover", &hc, NULL, NULL, NULL);
		if (trimset_case(&b, &hc, NULL, &hover, &err) != RS_OK) {
			design_build_free(&b);
			rc = report_error(&err);
			goto done;
		}
		for (int k = 0; k < nreq; k++) {
			struct trimset_case tc;
			struct design_build cgb, *use = &b;
			if (req[k].has_cg) {
				struct design dc = d;
				dc.cg_offset_m[0] = req[k].cg[0];
				dc.cg_offset_m[1] = req[k].cg[1];
				if (design_build(&dc, db, &cgb, &err) != RS_OK) {
					design_build_free(&b);
					rc = report_error(&err);
					goto done;
				}
				use = &cgb;
			}
			enum rs_status st = trimset_case(use, &req[k].c, hover.trim.trimmed ? hover.trim.k_m : NULL,
							 &tc, &err);
			if (use != &b)
				design_build_free(&cgb);
			if (st != RS_OK) {
				design_build_free(&b);
				rc = report_error(&err);
				goto done;
			}
			if (json)
				cJSON_AddItemToArray(arr, trim_json(&tc, np > 1 ? planets[p]->id : NULL));
			else
				trim_text(out.f, &tc);
		}
		design_build_free(&b);
		if (!json && p + 1 < np)
			fputc('\n', out.f);
	}
	if (json)
		json_print(out.f, root);
done:
	if (out.f)
		rc = out_close(&out, rc == CLI_OK) ? CLI_FAIL : rc;
	cJSON_Delete(root);
	rs_db_close(db);
	ini_free(&ini);
	return rc;
}

/* ---- rotorsizer control ------------------------------------------------- */

static const char control_help[] =
	"usage: rotorsizer control --frame LAYOUT [--spins S] --arm L --mass M [--g G]\n"
	"                          --max-thrust F --km K [--min-thrust F] [--json]\n"
	"The layout-level controllability analysis of Du, Quan, Yang and Cai (JGCD\n"
	"38(5), 2015): the available control authority index for no failure and for\n"
	"each single rotor failure, with yaw and without (the degraded mode that gives\n"
	"up yaw). Per-rotor thrust bounds [min, max] (N), torque/thrust ratio km (m).\n";

static const struct optdef control_opts[] = {
	{"help", false}, {"frame", true}, {"spins", true}, {"arm", true}, {"mass", true}, {"g", true},
	{"max-thrust", true}, {"min-thrust", true}, {"km", true}, {"json", false}, {NULL, false}};

static int cmd_control(int argc, char **argv, const struct globals *g)
{
	struct opts o;
	int rc = parse_opts(argc, argv, control_opts, &o, "control");
	if (rc)
		return rc;
	if (flag(&o, "help")) {
		fputs(control_help, stdout);
		return CLI_OK;
	}
	if (o.npos)
		return usage_error("control: unexpected argument '%s'", o.pos[0]);
	static const char *const required[] = {"frame", "arm", "mass", "max-thrust", "km"};
	for (size_t i = 0; i < sizeof required / sizeof *required; i++)
		if (!opt(&o, required[i]))
			return usage_error("control: --%s is required", required[i]);
	double arm = 0, mass = 0, gravity = 9.80665, tmax = 0, tmin = 0, km = 0;
	if ((rc = opt_value(&o, "arm", UNIT_LENGTH, 1e-3, 100, &arm)) ||
	    (rc = opt_value(&o, "mass", UNIT_MASS, 1e-3, 1e5, &mass)) ||
	    (rc = opt_value(&o, "g", UNIT_NONE, 0.01, 100, &gravity)) ||
	    (rc = opt_value(&o, "max-thrust", UNIT_FORCE, 1e-6, 1e6, &tmax)) ||
	    (rc = opt_value(&o, "min-thrust", UNIT_FORCE, 0, 1e6, &tmin)) ||
	    (rc = opt_value(&o, "km", UNIT_LENGTH, 0, 10, &km)))
		return rc;
	if (tmin >= tmax)
		return usage_error("control: --min-thrust %g N must be below --max-thrust %g N", tmin, tmax);
	struct rs_db *db = open_db(g, &rc);
	if (!db)
		return rc;
	struct rs_error err;
	rs_error_clear(&err);
	struct out out = {0};
	const struct frame_layout *lp = rs_db_layout(db, opt(&o, "frame"), &err);
	struct frame_layout l;
	if (!lp) {
		rc = report_error(&err);
		goto done;
	}
	l = *lp;
	if (opt(&o, "spins") && frame_set_spins(&l, opt(&o, "spins"), &err) != RS_OK) {
		rc = report_error(&err);
		goto done;
	}
	double x[FRAME_MAX_ROTORS], y[FRAME_MAX_ROTORS], k[FRAME_MAX_ROTORS], lo[FRAME_MAX_ROTORS],
		hi[FRAME_MAX_ROTORS];
	int spin[FRAME_MAX_ROTORS];
	for (int i = 0; i < l.n; i++) {
		x[i] = arm * l.r[i].arm_factor * cos(l.r[i].azimuth_rad);
		y[i] = arm * l.r[i].arm_factor * sin(l.r[i].azimuth_rad);
		spin[i] = l.r[i].spin;
		k[i] = km;
		lo[i] = tmin;
		hi[i] = tmax;
	}
	struct alloc_layout al = {l.n, x, y, spin, k, lo, hi};
	static struct alloc_study study;
	if (alloc_study(&al, mass * gravity, &study, &err) != RS_OK) {
		rc = report_error(&err);
		goto done;
	}
	if (!out_open(&out)) {
		rc = CLI_FAIL;
		goto done;
	}
	if (flag(&o, "json")) {
		cJSON *root = cJSON_CreateObject(), *nf = cJSON_AddObjectToObject(root, "no_failure");
		cJSON_AddStringToObject(root, "frame", l.id);
		rs_json_num(nf, "acai", study.cases[0].acai_yaw);
		rs_json_num(nf, "acai_no_yaw", study.cases[0].acai_noyaw);
		cJSON_AddStringToObject(nf, "verdict", alloc_verdict_str(study.cases[0].verdict_yaw));
		cJSON *fa = cJSON_AddArrayToObject(root, "failures");
		for (int i = 1; i < study.n_cases; i++) {
			cJSON *c = cJSON_CreateObject();
			cJSON_AddNumberToObject(c, "rotor", i);
			rs_json_num(c, "acai", study.cases[i].acai_yaw);
			rs_json_num(c, "acai_no_yaw", study.cases[i].acai_noyaw);
			cJSON_AddStringToObject(c, "verdict", alloc_verdict_str(study.cases[i].verdict_yaw));
			cJSON_AddStringToObject(c, "verdict_no_yaw", alloc_verdict_str(study.cases[i].verdict_noyaw));
			cJSON_AddItemToArray(fa, c);
		}
		json_print(out.f, root);
		cJSON_Delete(root);
	} else {
		fprintf(out.f, "%s (%s), spins ", l.id, l.description);
		for (int i = 0; i < l.n; i++)
			fputc(spin[i] > 0 ? 'P' : 'N', out.f);
		fprintf(out.f, ": arm %.4g m, weight %.4g N, thrust %.4g..%.4g N per rotor, km %.4g m\n", arm,
			mass * gravity, tmin, tmax, km);
		fprintf(out.f, "%-12s %14s %14s  %-29s %s\n", "case", "acai", "acai_no_yaw", "verdict", "without yaw");
		for (int i = 0; i < study.n_cases; i++) {
			char name[32];
			snprintf(name, sizeof name, i ? "rotor %d out" : "no failure", i);
			/* the index inside the zero band prints as 0, not as -0 */
			double a4 = study.cases[i].verdict_yaw == ALLOC_TRIM_ONLY ? 0.0 : study.cases[i].acai_yaw;
			double a3 = study.cases[i].verdict_noyaw == ALLOC_TRIM_ONLY ? 0.0 : study.cases[i].acai_noyaw;
			fprintf(out.f, "%-12s %14.10f %14.10f  %-29s %s\n", name, a4, a3, alloc_verdict_str(study.cases[i].verdict_yaw),
				alloc_verdict_str(study.cases[i].verdict_noyaw));
		}
	}
done:
	if (out.f)
		rc = out_close(&out, rc == CLI_OK) ? CLI_FAIL : rc;
	rs_db_close(db);
	return rc;
}

/* ---- rotorsizer sim and check ------------------------------------------------ */

static const char sim_help[] =
	"usage: rotorsizer sim [DESIGN] --scenario S [--duration T] [--out FILE.csv] [--json]\n"
	"A closed-loop flight with the full 6-DOF dynamics (SUNDIALS CVODE), the rotor\n"
	"and battery dynamics and the flight controller. S: hover | climb | tilt:DEG |\n"
	"forward:SPEED | rotor-out:N[@T] | free-fall | takeoff[:RATE]. --out writes the\n"
	"time series (CSV: time, position, velocity, attitude, rates, rotors, battery).\n" DESIGN_USAGE;

static const struct optdef sim_opts[] = {
	{"help", false}, DESIGN_OPTS, {"scenarios", true}, {"scenario", true}, {"duration", true}, {"out", true},
	{"json", false}, {NULL, false}};

/* The result of a case whose simulation failed: no metric, the reason. */
static void solver_failed(struct scenario_result *r, const struct rs_error *err)
{
	memset(r, 0, sizeof *r);
	snprintf(r->verdict, sizeof r->verdict, "solver failed");
	snprintf(r->detail, sizeof r->detail, "%.300s", err->msg[0] ? err->msg : rs_status_str(err->status));
	struct scenario_metrics *m = &r->m;
	m->duration_s = m->altitude_loss_m = m->max_tilt_deg = m->peak_attitude_error_deg = (double)NAN;
	m->final_yaw_rate_dps = m->climb_rate_mps = m->final_speed_mps = m->position_error_m = (double)NAN;
	m->altitude_error_m = m->time_to_recover_s = m->time_to_ground_s = m->final_altitude_m = (double)NAN;
	m->rotor_speed_error = m->wall_s = (double)NAN;
}

static cJSON *scenario_json(const struct scenario *s, const struct scenario_result *r, const char *planet)
{
	const struct scenario_metrics *m = &r->m;
	cJSON *j = cJSON_CreateObject();
	cJSON_AddStringToObject(j, "scenario", s->name);
	if (planet)
		cJSON_AddStringToObject(j, "planet", planet);
	cJSON_AddStringToObject(j, "verdict", r->verdict);
	cJSON_AddStringToObject(j, "detail", r->detail);
	cJSON *k = cJSON_AddObjectToObject(j, "metrics");
	rs_json_num(k, "duration_s", m->duration_s);
	rs_json_num(k, "altitude_loss_m", m->altitude_loss_m);
	rs_json_num(k, "max_tilt_deg", m->max_tilt_deg);
	rs_json_num(k, "peak_attitude_error_deg", m->peak_attitude_error_deg);
	rs_json_num(k, "final_yaw_rate_dps", m->final_yaw_rate_dps);
	cJSON_AddBoolToObject(k, "recovered", m->recovered);
	cJSON_AddBoolToObject(k, "crashed", m->crashed);
	cJSON_AddBoolToObject(k, "yaw_given_up", m->yaw_given_up);
	rs_json_num(k, "climb_rate_mps", m->climb_rate_mps);
	rs_json_num(k, "final_speed_mps", m->final_speed_mps);
	rs_json_num(k, "position_error_m", m->position_error_m);
	rs_json_num(k, "altitude_error_m", m->altitude_error_m);
	rs_json_num(k, "time_to_recover_s", m->time_to_recover_s);
	rs_json_num(k, "time_to_ground_s", m->time_to_ground_s);
	rs_json_num(k, "final_altitude_m", m->final_altitude_m);
	rs_json_num(k, "rotor_speed_error", m->rotor_speed_error);
	rs_json_num(k, "wall_s", m->wall_s);
	return j;
}

/* The scenarios of sim (--scenario) or check (the standard set) on each
 * planet. A case whose simulation fails (the integrator gives up) is a
 * verdict of its own, "solver failed", and the others still run; a time
 * series (--out) of a failed case is not written, and the exit status is 1. */
static int run_scenarios(const struct opts *o, const struct globals *g, const char *cmd, bool check)
{
	struct ini_ctx ini;
	memset(&ini, 0, sizeof ini);
	int rc = CLI_OK;
	struct opts oo = *o;
	if (oo.npos > 1)
		return usage_error("%s: one design file at most", cmd);
	if (oo.npos == 1 && (rc = read_ini(oo.pos[0], &oo, &ini))) {
		ini_free(&ini);
		return rc;
	}
	struct rs_db *db = open_db(g, &rc);
	const struct planet *planets[MAX_PLANETS];
	struct design d;
	struct out out = {0};
	cJSON *root = NULL, *arr = NULL;
	int np = 0, ns = 0, failed = 0;
	bool shown = false;
	static struct scenario sc[FRAME_MAX_ROTORS + 4];
	double duration = 0;
	struct outfile of;
	FILE *csv = NULL;
	bool json = flag(&oo, "json");
	if (!db)
		goto done;
	if ((rc = design_from(&oo, db, cmd, &d, planets, &np)))
		goto done;
	if (!check && !opt(&oo, "scenario") && !opt(&oo, "scenarios")) {
		rc = usage_error("sim: --scenario is required (or 'scenarios' in the design file)");
		goto done;
	}
	if (!check && (rc = opt_value(&oo, "duration", UNIT_TIME, 0.01, 3600, &duration)))
		goto done;
	{
		struct rs_error err;
		rs_error_clear(&err);
		if (design_same_vehicle(&d, planets, np, db, &err) != RS_OK) {
			rc = report_error(&err);
			goto done;
		}
	}
	if (!check) {
		/* --scenario, else the design file's scenarios: a comma-separated list */
		const char *list = opt(&oo, "scenario") ? opt(&oo, "scenario") : opt(&oo, "scenarios");
		char buf[512];
		snprintf(buf, sizeof buf, "%s", list);
		for (char *save = NULL, *t = strtok_r(buf, ", ", &save); t; t = strtok_r(NULL, ", ", &save)) {
			struct rs_error err;
			if (ns >= (int)(sizeof sc / sizeof sc[0])) {
				rc = usage_error("option --scenario: too many scenarios");
				goto done;
			}
			if (scenario_parse(t, &sc[ns], &err) != RS_OK) {
				rc = usage_error("option --scenario: %.300s", err.msg);
				goto done;
			}
			sc[ns].duration_s = duration;
			if (sc[ns].kind == SCN_ROTOR_OUT && sc[ns].rotor > d.rotors) {
				rc = usage_error("option --scenario: rotor-out:%d, but the design has %d rotors",
						 sc[ns].rotor, d.rotors);
				goto done;
			}
			ns++;
		}
		if (ns == 0) {
			rc = usage_error("sim: no scenario given");
			goto done;
		}
		if (opt(&oo, "out")) {
			if (np > 1 || ns > 1) {
				rc = usage_error("sim: --out takes one scenario on one planet");
				goto done;
			}
			struct rs_error err;
			if (outfile_open(&of, opt(&oo, "out"), "w", &err) != RS_OK) {
				rc = report_error(&err);
				goto done;
			}
			csv = of.f;
		}
	}
	if (!out_open(&out)) {
		rc = CLI_FAIL;
		goto done;
	}
	if (json) {
		root = cJSON_CreateObject();
		if (check || np > 1 || ns > 1)
			arr = cJSON_AddArrayToObject(root, "scenarios");
	}
	for (int p = 0; p < np; p++) {
		struct design_build b;
		struct rs_error err;
		rs_error_clear(&err);
		d.planet = planets[p];
		if (design_build(&d, db, &b, &err) != RS_OK) {
			rc = report_error(&err);
			goto done;
		}
		if (!json && !check && np > 1)
			fprintf(out.f, "%s%s on %s: %d rotors, all-up mass %.3f kg\n", p ? "\n" : "",
				d.layout ? d.layout->id : "flat ring", planets[p]->id, b.veh.n, b.veh.mass_kg);
		if (check) {
			/* the standard set: hover, climb, the largest tilt held in steady
			 * level flight (the tilt of the maximum-speed trim: the static
			 * maximum tilt cannot be held, the vehicle accelerates and the
			 * axial inflow cuts the thrust), every rotor out */
			struct trim_case tc;
			struct trim_result tr;
			trim_case_parse("max-speed", &tc, NULL, NULL, NULL);
			trim_solve(&b.tv, &tc, &tr, &err);
			ns = 0;
			scenario_parse("hover", &sc[ns++], &err);
			scenario_parse("climb", &sc[ns++], &err);
			if (tr.trimmed && tr.tilt_deg > 1) {
				char name[40];
				snprintf(name, sizeof name, "tilt:%.1f", floor(10 * tr.tilt_deg) / 10);
				scenario_parse(name, &sc[ns++], &err);
			}
			for (int i = 0; i < b.veh.n; i++) {
				char name[40];
				snprintf(name, sizeof name, "rotor-out:%d", i + 1);
				scenario_parse(name, &sc[ns++], &err);
			}
			if (!json && check)
				fprintf(out.f, "%s on %s: %d rotors, all-up mass %.3f kg\n",
					d.layout ? d.layout->id : "flat ring", planets[p]->id, b.veh.n, b.veh.mass_kg);
		}
		for (int k = 0; k < ns; k++) {
			struct scenario_result r;
			rs_error_clear(&err);
			if (scenario_run(&b, &sc[k], csv, &r, &err) != RS_OK) {
				if (err.status != RS_ESOLVE) {
					design_build_free(&b);
					rc = report_error(&err);
					goto done;
				}
				solver_failed(&r, &err);
				failed++;
			}
			if (json) {
				cJSON *j = scenario_json(&sc[k], &r, np > 1 ? planets[p]->id : NULL);
				if (arr)
					cJSON_AddItemToArray(arr, j);
				else {
					cJSON_Delete(root);
					root = j;
				}
			} else {
				fprintf(out.f, "%-14s %-24s %s\n", sc[k].name, r.verdict, r.detail);
			}
		}
		design_build_free(&b);
	}
	if (json)
		json_print(out.f, root);
	if (failed) {
		fprintf(stderr, "rotorsizer: %s: %d case%s failed in the solver (see the verdicts)\n", cmd, failed,
			failed > 1 ? "s" : "");
		rc = CLI_FAIL;
		shown = true; /* the verdicts are the output, failures and all */
		if (csv) {
			fprintf(stderr, "rotorsizer: %s: not written (the simulation failed)\n", opt(&oo, "out"));
			goto done;
		}
	}
	if (csv) {
		struct rs_error err;
		csv = NULL;
		if (outfile_commit(&of, &err) != RS_OK) {
			fprintf(stderr, "rotorsizer: %s\n", err.msg);
			rc = CLI_FAIL;
			goto done;
		}
	}
done:
	if (csv)
		outfile_abort(&of);
	if (out.f)
		rc = out_close(&out, rc == CLI_OK || shown) ? CLI_FAIL : rc;
	cJSON_Delete(root);
	rs_db_close(db);
	ini_free(&ini);
	return rc;
}

static int cmd_sim(int argc, char **argv, const struct globals *g)
{
	struct opts o;
	int rc = parse_opts(argc, argv, sim_opts, &o, "sim");
	if (rc)
		return rc;
	if (flag(&o, "help")) {
		fputs(sim_help, stdout);
		return CLI_OK;
	}
	return run_scenarios(&o, g, "sim", false);
}

static const char check_help[] =
	"usage: rotorsizer check [DESIGN] [--json]\n"
	"The standard closed-loop checks of one design: hover, full-power climb, the\n"
	"trim's maximum tilt, and every single rotor failure, one verdict line each.\n" DESIGN_USAGE;

static const struct optdef check_opts[] = {{"help", false}, DESIGN_OPTS, {"json", false}, {NULL, false}};

static int cmd_check(int argc, char **argv, const struct globals *g)
{
	struct opts o;
	int rc = parse_opts(argc, argv, check_opts, &o, "check");
	if (rc)
		return rc;
	if (flag(&o, "help")) {
		fputs(check_help, stdout);
		return CLI_OK;
	}
	return run_scenarios(&o, g, "check", true);
}

/* ---- rotorsizer validate ------------------------------------------------- */

static const char validate_help[] =
	"usage: rotorsizer validate props|motors|stand [--json]\n"
	"       rotorsizer validate stand --write FILE\n"
	"props:  the propeller model against every shipped UIUC measurement (static\n"
	"        and advance ratio), with a momentum-theory baseline;\n"
	"motors: the motor and ESC model against the KDE maker test tables;\n"
	"stand:  the whole drive (propeller, motor, ESC) against every row of the maker\n"
	"        test tables, end to end from the database entries: (a) at the measured\n"
	"        throttle, (b) at the measured thrust, (c) the propeller alone, (d) the\n"
	"        motor and ESC alone; with the fit of the drive's global constants and\n"
	"        leave-one-out figures. --write FILE writes the error band the program\n"
	"        shows next to its figures (shipped as data/" ACCURACY_FILE ").\n"
	"Per item and overall RMS and mean signed errors.\n";

static const struct optdef validate_opts[] = {{"help", false}, {"json", false}, {"write", true}, {NULL, false}};

static int cmd_validate(int argc, char **argv, const struct globals *g)
{
	struct opts o;
	int rc = parse_opts(argc, argv, validate_opts, &o, "validate");
	if (rc)
		return rc;
	if (flag(&o, "help")) {
		fputs(validate_help, stdout);
		return CLI_OK;
	}
	if (o.npos != 1 || (strcmp(o.pos[0], "props") != 0 && strcmp(o.pos[0], "motors") != 0 &&
			    strcmp(o.pos[0], "stand") != 0))
		return usage_error("validate: expected 'validate props', 'validate motors' or 'validate stand'");
	if (opt(&o, "write") && (strcmp(o.pos[0], "stand") != 0 || flag(&o, "json")))
		return usage_error("validate: --write goes with 'validate stand' alone");
	if (opt(&o, "write") && !opt(&o, "write")[0])
		return usage_error("validate: --write needs a file name");
	struct rs_db *db = open_db(g, &rc);
	if (!db)
		return rc;
	struct out out;
	struct rs_error err;
	rs_error_clear(&err);
	if (!out_open(&out)) {
		rs_db_close(db);
		return CLI_FAIL;
	}
	size_t n;
	enum rs_status st;
	if (strcmp(o.pos[0], "props") == 0) {
		const struct prop *p = rs_db_props(db, &n);
		st = validate_prop_run(p, n, rs_db_data_dir(db), flag(&o, "json"), out.f, &err);
	} else if (strcmp(o.pos[0], "stand") == 0 && opt(&o, "write")) {
		st = vstand_write_accuracy_file(db, opt(&o, "write"), &err);
	} else if (strcmp(o.pos[0], "stand") == 0) {
		st = vstand_run(db, flag(&o, "json"), out.f, &err);
	} else {
		const struct motor *m = rs_db_motors(db, &n);
		st = validate_motor_run(m, n, rs_db_data_dir(db), flag(&o, "json"), out.f, &err);
	}
	if (st != RS_OK)
		rc = report_error(&err);
	rc = out_close(&out, rc == CLI_OK) ? CLI_FAIL : rc;
	rs_db_close(db);
	return rc;
}

/* ---- dispatch ------------------------------------------------------------ */

/* ---- rotorsizer sweep / select ----------------------------------------------- */

static const char sweep_help[] =
	"usage: rotorsizer sweep SPACE.ini [--out FILE.csv] [--top K] [--threads N]\n"
	"                        [--checkpoint FILE [--resume]] [--shard I/N] [--checks K]\n"
	"Evaluate every candidate of a design space (doc/sweep.md): static screening,\n"
	"then hover, full throttle, limits and flight time, then the trims and control\n"
	"margins. One CSV row per candidate, in index order (stdout without --out);\n"
	"with --out, also FILE-top.csv (top K per objective and planet), FILE-pareto.csv\n"
	"and FILE-summary.json (counts per reason, the best per planet with the same\n"
	"vehicle on the other planets, the Pareto fronts), and a summary on stdout.\n"
	"The output is the same for any --threads. --checkpoint saves progress (every\n"
	"second and on SIGINT); --resume continues a killed run. --shard I/N runs the\n"
	"I-th of N contiguous parts (whole vehicles); 'rotorsizer merge' joins them.\n"
	"--checks K flies the closed-loop checks of 'rotorsizer check' (hover, climb,\n"
	"tilt, every rotor out) on the top K of each planet (default: the space's top,\n"
	"0 for none; a shard's default is 0) into FILE-checks.csv and the summary.\n"
	"Built with MPI=1, 'mpirun -np N rotorsizer sweep ...' splits the work among\n"
	"the ranks; rank 0 writes the same output.\n";

static const struct optdef sweep_opts[] = {
	{"help", false}, {"out", true}, {"top", true}, {"threads", true}, {"checkpoint", true},
	{"resume", false}, {"shard", true}, {"checks", true}, {NULL, false}};

static volatile sig_atomic_t sweep_stop;

static void on_sigint(int sig)
{
	(void)sig;
	sweep_stop = 1;
}

static int default_threads(void)
{
	long n = sysconf(_SC_NPROCESSORS_ONLN);
	return n > 0 ? (int)n : 1;
}

/* Side outputs: STEM-what, written through a temporary name (outfile.h). */
static void side_path(const char *out, const char *what, char *path, size_t size)
{
	size_t n = strlen(out);
	if (n > 4 && strcmp(out + n - 4, ".csv") == 0)
		n -= 4;
	snprintf(path, size, "%.*s-%s", (int)n, out, what);
}

static int write_side(const char *out, const char *what, const struct sweep *w)
{
	char path[4096];
	struct outfile of;
	struct rs_error err;
	side_path(out, what, path, sizeof path);
	if (outfile_open(&of, path, "w", &err) != RS_OK) {
		fprintf(stderr, "rotorsizer: %s\n", err.msg);
		return CLI_FAIL;
	}
	bool ok = true;
	if (strcmp(what, "state.bin") == 0)
		ok = sweep_write_state(w, of.f);
	else if (strcmp(what, "top.csv") == 0)
		sweep_write_top_csv(w, of.f);
	else if (strcmp(what, "pareto.csv") == 0)
		sweep_write_pareto_csv(w, of.f);
	else if (strcmp(what, "checks.csv") == 0)
		sweep_write_checks_csv(w, of.f);
	else
		ok = sweep_write_summary_json(w, of.f);
	if (!ok) {
		outfile_abort(&of);
		fprintf(stderr, "rotorsizer: %s: cannot write\n", path);
		return CLI_FAIL;
	}
	if (outfile_commit(&of, &err) != RS_OK) {
		fprintf(stderr, "rotorsizer: %s\n", err.msg);
		return CLI_FAIL;
	}
	return CLI_OK;
}

static void sweep_summary_text(FILE *f, const struct sweep_space *s, const struct sweep *w)
{
	const struct sweep_stats *st = sweep_stats(w);
	fprintf(f, "space: %llu candidates (%zu motors x %zu props x %zu batteries x %zu cells x %zu parallel x %zu layouts x %zu payloads x %zu altitudes x %zu planets)\n",
		(unsigned long long)st->size, s->nmotor, s->nprop, s->nbattery, s->ncells, s->nparallel, s->nlayout,
		s->npayload, s->naltitude, s->nplanet);
	fprintf(f, "evaluated %llu in %.1f s, passed %llu\n", (unsigned long long)st->evaluated, st->seconds,
		(unsigned long long)st->passed);
	fprintf(f, "last stage: 1 %llu, 2 %llu, 3 %llu\n", (unsigned long long)st->stage[1],
		(unsigned long long)st->stage[2], (unsigned long long)st->stage[3]);
	fputs("reasons:", f);
	for (int r = 0; r < EVAL_NREASONS; r++)
		if (st->reasons[r])
			fprintf(f, " %s %llu", eval_reason_code((enum eval_reason)r), (unsigned long long)st->reasons[r]);
	fputc('\n', f);
	for (size_t p = 0; p < s->nplanet; p++) {
		const uint64_t *idx;
		const struct eval_result *res;
		int n = sweep_top(w, SWEEP_FLIGHT_TIME, p, &idx, &res);
		if (n == 0) {
			fprintf(f, "best on %s: none passed\n", s->planets[p]->id);
			continue;
		}
		struct eval_candidate c;
		size_t G = sweep_group(s), m = (size_t)(idx[0] % G);
		const struct eval_result *r = &res[m];
		sweep_candidate(w, idx[0], &c);
		fprintf(f, "best on %s (flight time): vehicle %llu, %s, %s, %s, %s %dS%dP: %.3f kg, %.1f min hover, T/W %.2f, hover %.0f W\n",
			s->planets[p]->id, (unsigned long long)(idx[0] / G), c.layout->id, c.motor->id, c.env->prop->id,
			c.battery->id, r->ns, r->np, r->auw_kg, r->flight_time_hover_s / 60, r->thrust_to_weight,
			r->hover_power_w);
		for (size_t q = 0; q < G; q++) {
			if (q == m)
				continue;
			const struct eval_result *o = &res[q];
			struct eval_candidate oc;
			sweep_candidate(w, idx[0] - m + q, &oc);
			if (o->reason == EVAL_PASS)
				fprintf(f, "  same vehicle on %s: %.1f min hover, T/W %.2f, hover %.1f W\n", oc.env->planet->id,
					o->flight_time_hover_s / 60, o->thrust_to_weight, o->hover_power_w);
			else
				fprintf(f, "  same vehicle on %s: %s (%s)\n", oc.env->planet->id, eval_reason_code(o->reason), o->msg);
		}
	}
	/* the closed-loop checks: verdict counts per planet */
	const struct sweep_check *ck;
	enum sweep_objective obj;
	size_t nck = sweep_checks(w, &ck, &obj);
	for (size_t p = 0; nck && p < s->nplanet; p++) {
		const char *verdict[32];
		int count[32], nv = 0, ncand = 0, ns = 0;
		for (size_t i = 0; i < nck; i++) {
			if (ck[i].planet != p)
				continue;
			ns++;
			ncand = ck[i].rank > ncand ? ck[i].rank : ncand;
			int v = 0;
			while (v < nv && strcmp(verdict[v], ck[i].verdict) != 0)
				v++;
			if (v == nv && nv < 32)
				verdict[nv] = ck[i].verdict, count[nv++] = 0;
			if (v < nv)
				count[v]++;
		}
		fprintf(f, "checks on %s (top %d by %s): %d scenarios:", s->planets[p]->id, ncand,
			sweep_objective_name(obj), ns);
		for (int v = 0; v < nv; v++)
			fprintf(f, "%s %s %d", v ? "," : "", verdict[v], count[v]);
		fputc('\n', f);
	}
}

static int sweep_main(int argc, char **argv, const struct globals *g, int rank);

/* Under MPI (RS_MPI builds) every rank runs the sweep; rank 0 writes. A
 * rank that fails takes the others down with it (they would wait for it). */
static int cmd_sweep(int argc, char **argv, const struct globals *g)
{
#ifdef RS_MPI
	int rank = 0, size = 1;
	if (MPI_Init(&argc, &argv) != MPI_SUCCESS) {
		fputs("rotorsizer: sweep: MPI_Init failed\n", stderr);
		return CLI_FAIL;
	}
	MPI_Comm_rank(MPI_COMM_WORLD, &rank);
	MPI_Comm_size(MPI_COMM_WORLD, &size);
	int rc = sweep_main(argc, argv, g, rank);
	fflush(stdout);
	if (rc != CLI_OK && rc != 130 && size > 1)
		MPI_Abort(MPI_COMM_WORLD, rc);
	MPI_Finalize();
	return rc;
#else
	return sweep_main(argc, argv, g, 0);
#endif
}

static int sweep_main(int argc, char **argv, const struct globals *g, int rank)
{
	struct opts o;
	int rc = parse_opts(argc, argv, sweep_opts, &o, "sweep");
	if (rc)
		return rc;
	if (flag(&o, "help")) {
		fputs(sweep_help, stdout);
		return CLI_OK;
	}
	if (o.npos != 1)
		return usage_error("sweep: expected one space file (see 'rotorsizer sweep --help')");
	int top = 0, threads = default_threads(), si = 0, sn = 0, checks = -1;
	if ((rc = opt_int(&o, "top", 1, SWEEP_MAX_TOP, &top)) || (rc = opt_int(&o, "threads", 1, 1024, &threads)) ||
	    (rc = opt_int(&o, "checks", 0, SWEEP_MAX_TOP, &checks)))
		return rc;
	if (!opt(&o, "checks"))
		checks = -1;
	if (opt(&o, "shard")) {
		char extra;
		if (sscanf(opt(&o, "shard"), "%d/%d%c", &si, &sn, &extra) != 2 || sn < 1 || si < 1 || si > sn)
			return usage_error("option --shard: expected I/N with 1 <= I <= N, got \"%s\"", opt(&o, "shard"));
	}
	if (flag(&o, "resume") && !opt(&o, "checkpoint"))
		return usage_error("sweep: --resume needs --checkpoint FILE");
	if (opt(&o, "checkpoint") && !opt(&o, "out"))
		return usage_error("sweep: --checkpoint needs --out FILE.csv");
	struct rs_error err;
	rs_error_clear(&err);
	struct rs_db *db = open_db(g, &rc);
	struct sweep_space s;
	struct sweep *w = NULL;
	FILE *csv = NULL;
	char tmp[4200] = "";
	bool direct = false;
	memset(&s, 0, sizeof s);
	if (!db)
		return rc;
	if (sweep_space_load(o.pos[0], db, &s, &err) != RS_OK) {
		rc = report_error(&err);
		goto done;
	}
	if (top)
		s.top = top;
	if (!(w = sweep_create(&s, db, threads, &err))) {
		rc = report_error(&err);
		goto done;
	}
	struct sweep_run_opts ro = {.threads = threads, .progress = true, .stop = &sweep_stop,
				    .checkpoint = opt(&o, "checkpoint"), .checkpoint_s = 1.0,
				    .resume = flag(&o, "resume")};
	/* killed before the first checkpoint: nothing to resume, start afresh */
	if (ro.resume && access(ro.checkpoint, F_OK) != 0)
		ro.resume = false;
	if (sn) {
		uint64_t nveh = sweep_size(&s) / sweep_group(&s);
		ro.begin = nveh * (uint64_t)(si - 1) / (uint64_t)sn * sweep_group(&s);
		ro.end = nveh * (uint64_t)si / (uint64_t)sn * sweep_group(&s);
		if (ro.end == ro.begin) {
			rc = usage_error("option --shard: part %d of %d is empty (%llu vehicles)", si, sn,
					 (unsigned long long)nveh);
			goto done;
		}
	}
	if (rank != 0) { /* evaluates its part of each block; rank 0 writes */
#ifdef RS_MPI
		ro.mpi = true;
#endif
		ro.checkpoint = NULL;
		ro.resume = false;
		ro.progress = false;
		if (sweep_run(w, &ro, &err) != RS_OK)
			rc = report_error(&err);
		goto done;
	}
#ifdef RS_MPI
	ro.mpi = true;
#endif
	if (opt(&o, "out") && outfile_is_special(opt(&o, "out"))) {
		/* a device or a pipe: written directly (renaming over it would
		 * replace the device node), without checkpoints */
		if (ro.checkpoint) {
			rc = usage_error("sweep: --checkpoint needs --out to be a regular file, not %s", opt(&o, "out"));
			goto done;
		}
		if (!(csv = fopen(opt(&o, "out"), "w"))) {
			rc = usage_error("%s: cannot write: %s", opt(&o, "out"), strerror(errno));
			goto done;
		}
		direct = true;
	} else if (opt(&o, "out")) {
		/* a checkpointed run keeps its partial stream under a fixed name */
		if (ro.checkpoint)
			snprintf(tmp, sizeof tmp, "%s.partial", opt(&o, "out"));
		else
			snprintf(tmp, sizeof tmp, "%s.tmp-%ld", opt(&o, "out"), (long)getpid());
		csv = fopen(tmp, ro.resume ? "r+" : "w");
		if (!csv) {
			rc = usage_error("%s: cannot %s: %s", ro.resume ? tmp : opt(&o, "out"),
					 ro.resume ? "open the partial output to resume" : "write", strerror(errno));
			tmp[0] = '\0';
			goto done;
		}
	}
	ro.csv = csv ? csv : stdout;
	struct sigaction sa, old;
	memset(&sa, 0, sizeof sa);
	sa.sa_handler = on_sigint;
	sigemptyset(&sa.sa_mask);
	sigaction(SIGINT, &sa, &old);
	enum rs_status st = sweep_run(w, &ro, &err);
	sigaction(SIGINT, &old, NULL);
	if (st != RS_OK) {
		rc = report_error(&err);
		goto done;
	}
	if (sweep_stats(w)->stopped) {
		if (csv)
			fflush(csv);
		fprintf(stderr, "rotorsizer: sweep: interrupted after %llu candidates%s%s\n",
			(unsigned long long)sweep_stats(w)->evaluated, ro.checkpoint ? "; continue with --resume (rows so far in " : "",
			ro.checkpoint ? tmp : "");
		if (ro.checkpoint)
			fputs(")\n", stderr);
		if (!ro.checkpoint && csv)
			fprintf(stderr, "rotorsizer: the rows so far are in %s\n", tmp);
		tmp[0] = '\0'; /* keep it */
		rc = 130;
		goto done;
	}
	if (csv) {
		bool ok = fflush(csv) == 0 && !ferror(csv);
		ok = fclose(csv) == 0 && ok;
		csv = NULL;
		if (!ok || (!direct && rename(tmp, opt(&o, "out")) != 0)) {
			rc = usage_error("%s: cannot write: %s", opt(&o, "out"), strerror(errno));
			goto done;
		}
		tmp[0] = '\0';
		if (direct) /* no side files next to a device */
			goto done;
		if (ro.checkpoint)
			remove(ro.checkpoint);
		/* the closed-loop checks of the top K (default: the space's top;
		 * a shard's top is not the sweep's: merge runs them) */
		if (checks < 0)
			checks = sn ? 0 : s.top;
		if (sweep_run_checks(w, checks, threads, &err) != RS_OK) {
			rc = report_error(&err);
			goto done;
		}
		/* a shard's rankings and fronts, for merge --space */
		if (sn && (rc = write_side(opt(&o, "out"), "state.bin", w)))
			goto done;
		if ((rc = write_side(opt(&o, "out"), "top.csv", w)) || (rc = write_side(opt(&o, "out"), "pareto.csv", w)) ||
		    (checks > 0 && (rc = write_side(opt(&o, "out"), "checks.csv", w))) ||
		    (rc = write_side(opt(&o, "out"), "summary.json", w)))
			goto done;
		sweep_summary_text(stdout, &s, w);
	} else if (fflush(stdout) != 0) {
		fprintf(stderr, "rotorsizer: cannot write the output: %s\n", strerror(errno));
		rc = CLI_FAIL;
	}
done:
	if (csv)
		fclose(csv);
	if (tmp[0])
		remove(tmp);
	sweep_free(w);
	sweep_space_free(&s);
	rs_db_close(db);
	return rc;
}

static const char merge_help[] =
	"usage: rotorsizer merge SHARD.csv... --out FILE.csv [--space SPACE.ini [--top K]\n"
	"                        [--checks K] [--threads N]]\n"
	"Join the CSV streams of 'sweep --shard I/N' runs (in any order) into the\n"
	"stream of the whole sweep: one header, the rows in index order. With the\n"
	"sweep's space file (and its --top), also the side files of the whole sweep\n"
	"from the shards' SHARD-state.bin: FILE-top.csv, FILE-pareto.csv,\n"
	"FILE-summary.json and the closed-loop checks (--checks, as sweep).\n";

static const struct optdef merge_opts[] = {{"help", false}, {"out", true}, {"space", true}, {"top", true},
					   {"checks", true}, {"threads", true}, {NULL, false}};

/* The side files of the whole sweep from the shards' states (sorted by index). */
static int merge_side(const struct opts *o, const struct globals *g, const char *const *paths, int n)
{
	int rc = CLI_OK, top = 0, checks = -1, threads = default_threads();
	if ((rc = opt_int(o, "top", 1, SWEEP_MAX_TOP, &top)) || (rc = opt_int(o, "threads", 1, 1024, &threads)) ||
	    (rc = opt_int(o, "checks", 0, SWEEP_MAX_TOP, &checks)))
		return rc;
	struct rs_error err;
	rs_error_clear(&err);
	struct rs_db *db = open_db(g, &rc);
	struct sweep_space s;
	struct sweep *w = NULL;
	memset(&s, 0, sizeof s);
	if (!db)
		return rc;
	if (sweep_space_load(opt(o, "space"), db, &s, &err) != RS_OK) {
		rc = report_error(&err);
		goto done;
	}
	if (top)
		s.top = top;
	if (!opt(o, "checks"))
		checks = s.top;
	if (!(w = sweep_create(&s, db, threads, &err))) {
		rc = report_error(&err);
		goto done;
	}
	for (int i = 0; i < n; i++) {
		char path[4096];
		side_path(paths[i], "state.bin", path, sizeof path);
		if (sweep_merge_state(w, path, &err) != RS_OK) {
			rc = report_error(&err);
			goto done;
		}
	}
	if (sweep_stats(w)->evaluated != sweep_size(&s)) {
		rc = usage_error("merge: the shards cover %llu of %llu candidates (a shard is missing)",
				 (unsigned long long)sweep_stats(w)->evaluated, (unsigned long long)sweep_size(&s));
		goto done;
	}
	if (sweep_run_checks(w, checks, threads, &err) != RS_OK) {
		rc = report_error(&err);
		goto done;
	}
	const char *out = opt(o, "out");
	if ((rc = write_side(out, "top.csv", w)) || (rc = write_side(out, "pareto.csv", w)) ||
	    (checks > 0 && (rc = write_side(out, "checks.csv", w))) || (rc = write_side(out, "summary.json", w)))
		goto done;
done:
	sweep_free(w);
	sweep_space_free(&s);
	rs_db_close(db);
	return rc;
}

static int cmd_merge(int argc, char **argv, const struct globals *g)
{
	struct opts o;
	int rc = parse_opts(argc, argv, merge_opts, &o, "merge");
	if (rc)
		return rc;
	if (flag(&o, "help")) {
		fputs(merge_help, stdout);
		return CLI_OK;
	}
	if (o.npos < 1 || !opt(&o, "out"))
		return usage_error("merge: expected SHARD.csv... --out FILE.csv");
	struct shard {
		FILE *f;
		unsigned long long first;
		const char *path;
	} sh[MAX_POS];
	char header[1024] = "", line[8192];
	int n = o.npos;
	memset(sh, 0, sizeof sh);
	for (int i = 0; i < n; i++) {
		sh[i].path = o.pos[i];
		if (!(sh[i].f = fopen(o.pos[i], "r"))) {
			rc = usage_error("%s: cannot open: %s", o.pos[i], strerror(errno));
			goto done;
		}
		char h[1024];
		if (!fgets(h, sizeof h, sh[i].f) || strncmp(h, "index,vehicle,", 14) != 0) {
			rc = usage_error("%s:1: not a sweep CSV stream", o.pos[i]);
			goto done;
		}
		if (!header[0])
			snprintf(header, sizeof header, "%s", h);
		else if (strcmp(header, h) != 0) {
			rc = usage_error("%s:1: the header differs from %s", o.pos[i], o.pos[0]);
			goto done;
		}
		long pos = ftell(sh[i].f);
		sh[i].first = fgets(line, sizeof line, sh[i].f) ? strtoull(line, NULL, 10) : ~0ULL;
		fseek(sh[i].f, pos, SEEK_SET);
	}
	for (int i = 1; i < n; i++) /* by first index */
		for (int j = i; j > 0 && sh[j].first < sh[j - 1].first; j--) {
			struct shard t = sh[j];
			sh[j] = sh[j - 1];
			sh[j - 1] = t;
		}
	struct outfile of;
	struct rs_error oerr;
	if (outfile_open(&of, opt(&o, "out"), "w", &oerr) != RS_OK) {
		rc = report_error(&oerr);
		goto done;
	}
	FILE *out = of.f;
	fputs(header, out);
	unsigned long long expect = 0;
	bool first = true;
	for (int i = 0; i < n && rc == CLI_OK; i++) {
		long lineno = 1;
		while (fgets(line, sizeof line, sh[i].f)) {
			lineno++;
			unsigned long long idx = strtoull(line, NULL, 10);
			if (!first && idx != expect) {
				rc = usage_error("%s:%ld: index %llu, expected %llu (a shard is missing or repeated)", sh[i].path,
						 lineno, idx, expect);
				break;
			}
			first = false;
			expect = idx + 1;
			fputs(line, out);
		}
	}
	if (rc != CLI_OK)
		outfile_abort(&of);
	else if (outfile_commit(&of, &oerr) != RS_OK)
		rc = report_error(&oerr);
	if (rc == CLI_OK && opt(&o, "space")) {
		const char *paths[MAX_POS];
		for (int i = 0; i < n; i++)
			paths[i] = sh[i].path;
		rc = merge_side(&o, g, paths, n);
	}
done:
	for (int i = 0; i < n; i++)
		if (sh[i].f)
			fclose(sh[i].f);
	return rc;
}

static const char select_help[] =
	"usage: rotorsizer select --payload M [--min-flight-time T] [--planet P]\n"
	"                         [--frames LIST] [--max-span L] [--top K] [--json] [--threads N]\n"
	"Complete builds from the whole database for a payload, ranked by hover flight\n"
	"time: every motor, prop and battery (its own cells, one string) on the frames\n"
	"(default quad-x,hex-x,octo-x), with thrust-to-weight >= 2, hover throttle <= 80 %,\n"
	"tip Mach <= 0.85 and the motor, ESC and battery ratings held at full throttle;\n"
	"the trims and control margins of the top K (default 10). Ids as in the\n"
	"databases: 'rotorsizer point --frame F --motor M --prop P --battery B --payload M'\n"
	"takes a build back.\n";

static const struct optdef select_opts[] = {
	{"help", false}, {"payload", true}, {"min-flight-time", true}, {"planet", true}, {"frames", true},
	{"max-span", true}, {"top", true}, {"json", false}, {"threads", true}, {NULL, false}};

#define SELECT_MIN_TW 2.0

static int cmd_select(int argc, char **argv, const struct globals *g)
{
	struct opts o;
	int rc = parse_opts(argc, argv, select_opts, &o, "select");
	if (rc)
		return rc;
	if (flag(&o, "help")) {
		fputs(select_help, stdout);
		return CLI_OK;
	}
	if (o.npos)
		return usage_error("select: unexpected argument '%s'", o.pos[0]);
	if (!opt(&o, "payload"))
		return usage_error("select: --payload is required");
	double payload = 0, tmin = 0, span = INFINITY;
	int top = 10, threads = default_threads();
	if ((rc = opt_value(&o, "payload", UNIT_MASS, 0, 1000, &payload)) ||
	    (rc = opt_value(&o, "min-flight-time", UNIT_TIME, 0, 1e6, &tmin)) ||
	    (rc = opt_value(&o, "max-span", UNIT_LENGTH, 0.01, 100, &span)) ||
	    (rc = opt_int(&o, "top", 1, SWEEP_MAX_TOP, &top)) || (rc = opt_int(&o, "threads", 1, 1024, &threads)))
		return rc;
	struct rs_error err;
	rs_error_clear(&err);
	struct rs_db *db = open_db(g, &rc);
	struct sweep_space s;
	struct sweep *w = NULL;
	struct out out = {0};
	cJSON *root = NULL;
	memset(&s, 0, sizeof s);
	if (!db)
		return rc;
	if (sweep_space_all(db, opt(&o, "frames"), &s, &err) != RS_OK ||
	    sweep_space_select(&s, db, "planets", opt(&o, "planet") ? opt(&o, "planet") : "earth", NULL, 0, &err) != RS_OK) {
		rc = report_error(&err);
		goto done;
	}
	if (s.nplanet != 1) {
		rc = usage_error("option --planet: one planet");
		goto done;
	}
	s.payloads_kg[0] = payload;
	s.top = top;
	s.lim.min_thrust_to_weight = SELECT_MIN_TW;
	s.lim.max_hover_throttle = POINT_THROTTLE_LIMIT;
	s.lim.max_tip_mach = POINT_TIP_MACH_LIMIT;
	s.lim.current_limits = true;
	s.lim.min_flight_time_s = tmin;
	s.lim.max_span_m = span;
	s.lim.trims = false;
	for (int k = 0; k < SWEEP_NOBJ; k++)
		s.objective[k] = k == SWEEP_FLIGHT_TIME;
	if (!(w = sweep_create(&s, db, threads, &err))) {
		rc = report_error(&err);
		goto done;
	}
	struct sweep_run_opts ro = {.threads = threads, .progress = true};
	if (sweep_run(w, &ro, &err) != RS_OK) {
		rc = report_error(&err);
		goto done;
	}
	const uint64_t *idx;
	const struct eval_result *res;
	int n = sweep_top(w, SWEEP_FLIGHT_TIME, 0, &idx, &res);
	if (!out_open(&out)) {
		rc = CLI_FAIL;
		goto done;
	}
	cJSON *arr = NULL;
	const struct rs_accuracy *acc = rs_db_accuracy(db);
	if (flag(&o, "json")) {
		root = cJSON_CreateObject();
		accuracy_json(root, acc);
		arr = cJSON_AddArrayToObject(root, "builds");
	} else {
		fprintf(out.f, "%llu candidates, %llu pass (payload %.3f kg on %s, %.1f s)\n",
			(unsigned long long)sweep_stats(w)->size, (unsigned long long)sweep_stats(w)->passed, payload,
			s.planets[0]->id, sweep_stats(w)->seconds);
		if (acc->known) {
			char p[64], t[64], ft[64];
			double e = acc->power_mean;
			accuracy_band(e, acc->power_rms, p, sizeof p);
			accuracy_band(-e / (1 + e), acc->power_rms / (1 + e), ft, sizeof ft);
			accuracy_band(acc->thrust_mean, acc->thrust_rms, t, sizeof t);
			fprintf(out.f, "drive model against test stands (%s): hover power and current %s, flight "
				       "times %s, full-throttle thrust %s\n",
				acc->source, p, ft, t);
		}
		fprintf(out.f, "%-4s %-7s %-22s %-14s %-26s %-5s %8s %5s %6s %8s %8s %8s %6s %6s %s\n", "rank", "frame",
			"motor", "prop", "battery", "pack", "auw_kg", "T/W", "thr_%", "hover_W", "ft_min", "mixed", "tilt", "climb",
			"rotor-out");
	}
	for (int k = 0; k < n; k++) {
		struct eval_candidate c;
		struct eval_result r = res[k];
		sweep_candidate(w, idx[k], &c);
		eval_stage3(&c, &r);
		if (arr) {
			cJSON *b = cJSON_CreateObject();
			cJSON_AddNumberToObject(b, "rank", k + 1);
			cJSON_AddStringToObject(b, "frame", c.layout->id);
			cJSON_AddNumberToObject(b, "rotors", c.layout->n);
			cJSON_AddStringToObject(b, "motor", c.motor->id);
			cJSON_AddStringToObject(b, "prop", c.env->prop->id);
			cJSON_AddStringToObject(b, "battery", c.battery->id);
			cJSON_AddNumberToObject(b, "cells", r.ns);
			cJSON_AddNumberToObject(b, "parallel", r.np);
			cJSON_AddStringToObject(b, "planet", c.env->planet->id);
			rs_json_num(b, "payload_kg", payload);
			rs_json_num(b, "auw_kg", r.auw_kg);
			rs_json_num(b, "esc_rating_a", r.esc_rating_a);
			rs_json_num(b, "span_m", r.span_m);
			rs_json_num(b, "thrust_to_weight", r.thrust_to_weight);
			rs_json_num(b, "hover_throttle", r.hover_throttle);
			rs_json_num(b, "hover_rpm", r.hover_rpm);
			rs_json_num(b, "hover_power_w", r.hover_power_w);
			rs_json_num(b, "hover_current_a", r.hover_current_a);
			rs_json_num(b, "max_motor_current_a", r.max_motor_current_a);
			rs_json_num(b, "max_battery_current_a", r.max_battery_current_a);
			rs_json_num(b, "max_tip_mach", r.max_tip_mach);
			rs_json_num(b, "flight_time_hover_min", r.flight_time_hover_s / 60);
			rs_json_num(b, "flight_time_mixed_min", r.flight_time_mixed_s / 60);
			rs_json_num(b, "max_payload_kg", r.max_payload_kg);
			rs_json_num(b, "max_tilt_deg", r.max_tilt_deg);
			rs_json_num(b, "climb_rate_mps", r.climb_rate_mps);
			rs_json_num(b, "max_speed_mps", r.max_speed_mps);
			rs_json_num(b, "rotor_out_margin", r.rotor_out_margin);
			if (r.stage == 3 && r.reason == EVAL_PASS)
				cJSON_AddNumberToObject(b, "rotor_out_controllable", r.rotor_out_controllable);
			else
				cJSON_AddNullToObject(b, "rotor_out_controllable");
			cJSON_AddStringToObject(b, "trims", r.reason == EVAL_PASS ? "ok" : r.msg);
			cJSON_AddItemToArray(arr, b);
		} else {
			char pack[16], rotxt[32];
			snprintf(pack, sizeof pack, "%dS%dP", r.ns, r.np);
			if (r.reason == EVAL_PASS)
				snprintf(rotxt, sizeof rotxt, "%d/%d ok", r.rotor_out_controllable, c.layout->n);
			else
				snprintf(rotxt, sizeof rotxt, "%s", eval_reason_code(r.reason));
			fprintf(out.f, "%-4d %-7s %-22s %-14s %-26s %-5s %8.3f %5.2f %6.1f %8.1f %8.1f %8.1f %6.1f %6.1f %s\n", k + 1,
				c.layout->id, c.motor->id, c.env->prop->id, c.battery->id, pack, r.auw_kg, r.thrust_to_weight,
				100 * r.hover_throttle, r.hover_power_w, r.flight_time_hover_s / 60, r.flight_time_mixed_s / 60,
				isfinite(r.max_tilt_deg) ? r.max_tilt_deg : 0.0, isfinite(r.climb_rate_mps) ? r.climb_rate_mps : 0.0, rotxt);
		}
	}
	if (root)
		json_print(out.f, root);
	else if (n == 0)
		fputs("no build meets the constraints\n", out.f);
done:
	if (out.f)
		rc = out_close(&out, rc == CLI_OK) ? CLI_FAIL : rc;
	cJSON_Delete(root);
	sweep_free(w);
	sweep_space_free(&s);
	rs_db_close(db);
	return rc;
}

static const char main_help[] =
	"usage: rotorsizer [--data DIR] [--motors FILE] [--props FILE] [--batteries FILE]\n"
	"                  COMMAND [ARGS]\n"
	"Multicopter design-space and motor-selection calculator.\n\n"
	"commands:\n"
	"  point      analyse one design (hover, full throttle, flight time, warnings)\n"
	"  trim       steady-flight trims and control margins of one design\n"
	"  control    layout-level controllability (Du et al. 2015 index)\n"
	"  sim        a closed-loop flight with the 6-DOF dynamics (CVODE)\n"
	"  check      the standard closed-loop checks of one design\n"
	"  report     the build report of a design or of a sweep's best builds (HTML, plots)\n"
	"  sweep      evaluate a design space (space file) and rank the survivors\n"
	"  select     complete builds from the whole database for a payload\n"
	"  merge      join the outputs of sharded sweeps\n"
	"  prop       propeller performance from the blade-element model\n"
	"  motor      motor operating point\n"
	"  rotor      one motor, ESC and propeller on a DC supply (a test stand)\n"
	"  validate   the models against the shipped measurements (props | motors)\n"
	"  data       check the databases (data check)\n\n"
	"Global options (before or after the command):\n"
	"  --data DIR        the data folder (default: ./data, else the installed one)\n"
	"  --motors FILE     a motor database in place of the shipped motors.csv\n"
	"  --props FILE      a propeller database in place of propellers.csv\n"
	"  --batteries FILE  a battery database in place of data/batteries.csv\n"
	"Run 'rotorsizer COMMAND --help' for a command's options.\n";

int cli_main(int argc, char **argv)
{
	struct globals g;
	memset(&g, 0, sizeof g);
	static char *rest[256];
	int nrest = 0;
	static char cmdline[8192];
	/* The exact command, for reports (none when it does not fit). */
	bool fits = shell_append(cmdline, sizeof cmdline, "rotorsizer");
	for (int i = 1; i < argc && fits; i++)
		fits = shell_append(cmdline, sizeof cmdline, argv[i]);
	g.cmdline = fits ? cmdline : NULL;
	/* Global options may stand anywhere; take them out first. */
	int seen[4] = {0};
	for (int i = 1; i < argc; i++) {
		static const char *const names[] = {"--data", "--motors", "--props", "--batteries"};
		const char **slots[] = {&g.data_dir, &g.motors, &g.props, &g.batteries};
		bool taken = false;
		for (int k = 0; k < 4; k++) {
			size_t len = strlen(names[k]);
			if (strncmp(argv[i], names[k], len) != 0)
				continue;
			if (argv[i][len] == '=') {
				*slots[k] = argv[i] + len + 1;
			} else if (argv[i][len] == '\0') {
				if (i + 1 >= argc)
					return usage_error("option '%s' needs a value", names[k]);
				*slots[k] = argv[++i];
			} else {
				continue;
			}
			if (!**slots[k])
				return usage_error("option '%s': empty value", names[k]);
			if (seen[k]++)
				return usage_error("option '%s' given twice", names[k]);
			taken = true;
			break;
		}
		if (!taken) {
			if (nrest >= 255)
				return usage_error("too many arguments");
			rest[nrest++] = argv[i];
		}
	}
	if (!g.data_dir)
		g.data_dir = rs_db_default_dir(g.dirbuf, sizeof g.dirbuf);
	if (nrest == 0)
		return usage_error("no command given (try 'rotorsizer --help')");
	const char *cmd = rest[0];
	if (strcmp(cmd, "--help") == 0 || strcmp(cmd, "-h") == 0 || strcmp(cmd, "help") == 0) {
		fputs(main_help, stdout);
		return CLI_OK;
	}
	if (strcmp(cmd, "--version") == 0) {
		puts("rotorsizer " RS_VERSION);
		return CLI_OK;
	}
	static const struct {
		const char *name;
		int (*fn)(int, char **, const struct globals *);
	} cmds[] = {{"data", cmd_data}, {"prop", cmd_prop}, {"motor", cmd_motor}, {"rotor", cmd_rotor},
		    {"point", cmd_point}, {"validate", cmd_validate}, {"trim", cmd_trim},
		    {"control", cmd_control}, {"sim", cmd_sim}, {"check", cmd_check},
		    {"sweep", cmd_sweep}, {"select", cmd_select}, {"merge", cmd_merge},
		    {"report", cmd_report}};
	for (size_t i = 0; i < sizeof cmds / sizeof cmds[0]; i++)
		if (strcmp(cmd, cmds[i].name) == 0)
			return cmds[i].fn(nrest - 1, rest + 1, &g);
	return usage_error("unknown command '%s' (try 'rotorsizer --help')", cmd);
}
