/* cli_common.c: what the commands share: errors and exit codes, buffered
 * output, option parsing and the option helpers, the databases, the design
 * file (INI) and the design from options, lists, the atmosphere. */
#include "cli_common.h"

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

/* ---- errors and output ------------------------------------------------ */

__attribute__((format(printf, 1, 2)))
int cli_usage_error(const char *fmt, ...)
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
int cli_report_error(const struct rs_error *err)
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


bool cli_out_open(struct out *o)
{
	o->buf = NULL;
	o->len = 0;
	o->f = open_memstream(&o->buf, &o->len);
	return o->f != NULL;
}

int cli_out_close(struct out *o, bool emit)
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

/* The epilogue: the buffered output written if rc is CLI_OK and o was
 * opened; the status to exit with. */
int cli_out_end(struct out *o, int rc)
{
	if (o->f)
		rc = cli_out_close(o, rc == CLI_OK) ? CLI_FAIL : rc;
	return rc;
}

bool cli_json_print(FILE *f, cJSON *root)
{
	char *s = cJSON_PrintUnformatted(root);
	if (!s)
		return false;
	fprintf(f, "%s\n", s);
	cJSON_free(s);
	return true;
}

/* ---- options ------------------------------------------------------------ */




int cli_opt_index(const struct optdef *defs, const char *name, size_t len)
{
	for (int i = 0; defs[i].name; i++)
		if (strlen(defs[i].name) == len && strncmp(defs[i].name, name, len) == 0)
			return i;
	return -1;
}

/* Parse "--name value", "--name=value" and flags; anything else is positional. */
int cli_parse_opts(int argc, char **argv, const struct optdef *defs, struct opts *o,
		      const char *cmd)
{
	memset(o, 0, sizeof *o);
	o->defs = defs;
	for (int i = 0; i < argc; i++) {
		const char *a = argv[i];
		if (a[0] == '-' && a[1] != '-' && a[1] != '\0' && !isdigit((unsigned char)a[1]) && a[1] != '.')
			return cli_usage_error("%s: unknown option '%s' (options are spelt --name; see 'rotorsizer %s --help')",
					   cmd, a, cmd);
		if (strncmp(a, "--", 2) != 0 || a[2] == '\0') {
			if (o->npos >= MAX_POS)
				return cli_usage_error("%s: too many arguments (at '%s')", cmd, a);
			o->pos[o->npos++] = a;
			continue;
		}
		const char *name = a + 2, *eq = strchr(name, '=');
		size_t len = eq ? (size_t)(eq - name) : strlen(name);
		int k = cli_opt_index(defs, name, len);
		if (k < 0)
			return cli_usage_error("%s: unknown option '%.*s' (see 'rotorsizer %s --help')", cmd,
					   (int)len + 2, a, cmd);
		if (defs[k].has_arg) {
			if (eq)
				o->val[k] = eq + 1;
			else if (i + 1 < argc)
				o->val[k] = argv[++i];
			else
				return cli_usage_error("%s: option '--%s' needs a value", cmd, defs[k].name);
		} else if (eq) {
			return cli_usage_error("%s: option '--%s' takes no value", cmd, defs[k].name);
		}
		if (o->set[k])
			return cli_usage_error("%s: option '--%s' given twice", cmd, defs[k].name);
		o->set[k] = true;
	}
	return CLI_OK;
}

/* The prologue of every command: its options parsed (a usage error ends
 * it), --help printed (which ends it too). True when the command is done,
 * with its exit status in *rc. */
bool cli_begin(int argc, char **argv, const struct optdef *defs, const char *help, const char *cmd,
	       struct opts *o, int *rc)
{
	if ((*rc = cli_parse_opts(argc, argv, defs, o, cmd)))
		return true;
	if (cli_flag(o, "help")) {
		fputs(help, stdout);
		*rc = CLI_OK;
		return true;
	}
	return false;
}

bool cli_begin_noargs(int argc, char **argv, const struct optdef *defs, const char *help, const char *cmd,
		      struct opts *o, int *rc)
{
	if (cli_begin(argc, argv, defs, help, cmd, o, rc))
		return true;
	if (o->npos) {
		*rc = cli_usage_error("%s: unexpected argument '%s'", cmd, o->pos[0]);
		return true;
	}
	return false;
}

const char *cli_opt(const struct opts *o, const char *name)
{
	int k = cli_opt_index(o->defs, name, strlen(name));
	return k >= 0 && o->set[k] ? (o->val[k] ? o->val[k] : "") : NULL;
}

bool cli_flag(const struct opts *o, const char *name)
{
	return cli_opt(o, name) != NULL;
}

/* How a message names option name: "FILE:LINE:COL: key 'payload'" when its
 * value came from the design file, else "option --payload". */
const char *cli_opt_what(const struct opts *o, const char *name, char *buf, size_t n)
{
	int k = cli_opt_index(o->defs, name, strlen(name));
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
int cli_opt_report(const struct opts *o, const char *name, const struct rs_error *err)
{
	int k = cli_opt_index(o->defs, name, strlen(name));
	if (k < 0 || !o->file || o->file_line[k] <= 0)
		return cli_report_error(err);
	char what[640];
	struct rs_error e = *err;
	cli_opt_what(o, name, what, sizeof what);
	snprintf(e.msg, sizeof e.msg, "%.600s: %.400s", what, err->msg);
	return cli_report_error(&e);
}

int cli_opt_value(const struct opts *o, const char *name, enum unit_kind kind, double lo,
		     double hi, double *out)
{
	const char *s = cli_opt(o, name);
	if (!s)
		return CLI_OK;
	char what[640];
	struct rs_error err;
	cli_opt_what(o, name, what, sizeof what);
	if (units_parse(s, kind, what, out, &err) != RS_OK)
		return cli_usage_error("%s", err.msg);
	if (!(*out >= lo && *out <= hi))
		return cli_usage_error("%s: %s is outside the accepted range [%g, %g] %s", what, s,
				   kind == UNIT_TEMPERATURE ? lo - 273.15 : lo,
				   kind == UNIT_TEMPERATURE ? hi - 273.15 : hi,
				   kind == UNIT_TEMPERATURE ? "C" : units_default(kind));
	return CLI_OK;
}

int cli_opt_int(const struct opts *o, const char *name, long lo, long hi, int *out)
{
	const char *s = cli_opt(o, name);
	char what[640];
	long v;
	if (!s)
		return CLI_OK;
	if (!rs_parse_long(s, &v) || v < lo || v > hi)
		return cli_usage_error("%s: expected a whole number in [%ld, %ld], got \"%s\"",
				   cli_opt_what(o, name, what, sizeof what), lo, hi, s);
	*out = (int)v;
	return CLI_OK;
}

/* ---- global state: the databases ---------------------------------------- */


/* Append arg to the command line in buf as the shell reads it (single
 * quotes where it holds anything but [A-Za-z0-9_./:=,@%+-]); false when buf
 * is too short. */
bool cli_shell_append(char *buf, size_t n, const char *arg)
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
bool cli_shell_globals(char *buf, size_t n, const struct globals *g)
{
	buf[0] = '\0';
	bool ok = cli_shell_append(buf, n, "rotorsizer");
	const char *names[] = {"--data", "--motors", "--props", "--batteries"};
	const char *vals[] = {g->data_dir, g->motors, g->props, g->batteries};
	for (int i = 0; i < 4; i++)
		if (vals[i])
			ok = ok && cli_shell_append(buf, n, names[i]) && cli_shell_append(buf, n, vals[i]);
	return ok;
}

struct rs_db *cli_open_db(const struct globals *g, int *rc)
{
	struct rs_error err;
	rs_error_clear(&err);
	struct rs_db_paths p = {g->data_dir, g->motors, g->props, g->batteries, NULL};
	struct rs_db *db = rs_db_open(&p, &err);
	if (!db)
		*rc = cli_report_error(&err);
	return db;
}

const struct optdef cli_help_only[] = {{"help", false}, {NULL, false}};



static bool cli_list_in_range(const struct list_kind *k, double v)
{
	return (k->lo_open ? v > k->lo : v >= k->lo) && v <= k->hi;
}

/* A LIST: comma-separated items, or A:B:STEP (A, B and STEP read like an
 * item, A <= B, STEP > 0; A, A+STEP, ... up to B inclusive within rounding),
 * at most MAX_LIST_POINTS values, each in the kind's range. */
int cli_parse_list(const struct list_kind *k, const char *s, double *v, int *n)
{
	char what[80], buf[4096];
	int rc;
	*n = 0;
	snprintf(what, sizeof what, "option --%s", k->name);
	if (strlen(s) >= sizeof buf)
		return cli_usage_error("%s: the list is longer than %zu characters", what, sizeof buf - 1);
	snprintf(buf, sizeof buf, "%s", s);
	char *item[3];
	int nitem = 0;
	bool range = strchr(buf, ':') != NULL;
	for (char *rest = buf, *tok; (tok = strsep(&rest, range ? ":" : ","));) {
		if (!tok[strspn(tok, " \t")])
			return cli_usage_error(range ? "%s: expected A:B:STEP, got \"%s\"" : "%s: an empty item in the list \"%s\"",
					   what, s);
		if (range) {
			if (nitem >= 3)
				return cli_usage_error("%s: expected A:B:STEP, got \"%s\"", what, s);
			item[nitem++] = tok;
			continue;
		}
		if (*n >= MAX_LIST_POINTS)
			return cli_usage_error("%s: at most %d values, got \"%s\"", what, MAX_LIST_POINTS, s);
		if ((rc = k->parse(what, tok, &v[*n])))
			return rc;
		if (!cli_list_in_range(k, v[*n]))
			return cli_usage_error("%s: %s is outside %s", what, tok, k->range);
		(*n)++;
	}
	if (!range)
		return CLI_OK;
	double a, b, step;
	if (nitem != 3)
		return cli_usage_error("%s: expected A:B:STEP, got \"%s\"", what, s);
	if ((rc = k->parse(what, item[0], &a)) || (rc = k->parse(what, item[1], &b)) ||
	    (rc = k->parse(what, item[2], &step)))
		return rc;
	if (!(b >= a) || !(step > 0) || !((b - a) / step < MAX_LIST_POINTS))
		return cli_usage_error("%s: expected A:B:STEP with A <= B, STEP > 0 and at most %d points, got \"%s\"",
				   what, MAX_LIST_POINTS, s);
	if (!cli_list_in_range(k, a) || !cli_list_in_range(k, b))
		return cli_usage_error("%s: %s is outside %s", what, item[cli_list_in_range(k, a)], k->range);
	/* B is in the list when it lies within 1e-9 STEP of a step */
	int count = (int)floor((b - a) / step + 1e-9) + 1;
	for (int i = 0; i < count; i++)
		v[i] = fmin(a + i * step, b);
	*n = count;
	return CLI_OK;
}

static int cli_parse_rpm_item(const char *what, const char *item, double *out)
{
	struct rs_error err;
	if (units_parse(item, UNIT_RPM, what, out, &err) != RS_OK)
		return cli_usage_error("%s", err.msg);
	return CLI_OK;
}

const struct list_kind cli_rpm_list = {"rpm", cli_parse_rpm_item, 0, 1e6, true, "(0, 1e6] rpm"};

int cli_parse_rpm_list(const char *s, double *rpm, int *n)
{
	return cli_parse_list(&cli_rpm_list, s, rpm, n);
}

/* The atmosphere from --planet, --altitude and --temperature. */
int cli_atmosphere_from(const struct opts *o, const struct rs_db *db, const struct planet **pl,
			   double *alt, struct atmosphere *atm)
{
	struct rs_error err;
	double temp = NAN;
	int rc;
	*alt = 0;
	if ((rc = cli_opt_value(o, "altitude", UNIT_LENGTH, -1000, 30000, alt)) ||
	    (rc = cli_opt_value(o, "temperature", UNIT_TEMPERATURE, 1, 1000, &temp)))
		return rc;
	*pl = rs_db_planet(db, cli_opt(o, "planet") ? cli_opt(o, "planet") : "earth", &err);
	if (!*pl || planet_atmosphere(*pl, *alt, 0, atm, &err) != RS_OK ||
	    (isfinite(temp) && planet_atmosphere(*pl, *alt, temp - atm->T_K, atm, &err) != RS_OK))
		return cli_report_error(&err);
	return CLI_OK;
}

void cli_csv_field(FILE *f, const char *s)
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

void cli_csv_num(FILE *f, double v)
{
	if (isfinite(v))
		fprintf(f, "%.9g", v);
}

/* ---- rotorsizer point ---------------------------------------------------- */


void cli_accuracy_json(cJSON *j, const struct rs_accuracy *a)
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
