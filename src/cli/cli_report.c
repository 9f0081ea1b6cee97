/* cli_report.c: rotorsizer report: the build report of a design or of the best builds of a select or sweep. */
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
			return cli_usage_error("%s: build %d: no string '%s'", path, k + 1, keys[i]);
	const cJSON *cells = cJSON_GetObjectItemCaseSensitive(row, "cells");
	const cJSON *par = cJSON_GetObjectItemCaseSensitive(row, "parallel");
	const cJSON *pay = cJSON_GetObjectItemCaseSensitive(row, "payload_kg");
	const cJSON *alt = cJSON_GetObjectItemCaseSensitive(row, "altitude_m");
	if (!cJSON_IsNumber(cells) || cells->valuedouble < 1 || cells->valuedouble > 30 ||
	    cells->valuedouble != floor(cells->valuedouble))
		return cli_usage_error("%s: build %d: 'cells' must be a whole number 1-30", path, k + 1);
	if (!cJSON_IsNumber(par) || par->valuedouble < 1 || par->valuedouble > 20 ||
	    par->valuedouble != floor(par->valuedouble))
		return cli_usage_error("%s: build %d: 'parallel' must be a whole number 1-20", path, k + 1);
	if (!cJSON_IsNumber(pay) || !(pay->valuedouble >= 0 && pay->valuedouble <= 1000))
		return cli_usage_error("%s: build %d: 'payload_kg' must be a number 0-1000", path, k + 1);
	if (alt && !cJSON_IsNull(alt) && (!cJSON_IsNumber(alt) || !(alt->valuedouble >= -1000 && alt->valuedouble <= 30000)))
		return cli_usage_error("%s: build %d: 'altitude_m' must be a number -1000 to 30000", path, k + 1);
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
	return cli_usage_error("%s: not a results file (expected the JSON of 'select --json' with \"builds\", or a "
			   "sweep summary with \"planets\"[0].\"best\")",
			   path);
}

int cmd_report(int argc, char **argv, const struct globals *g)
{
	struct opts o;
	struct ini_ctx ini;
	int rc;
	memset(&ini, 0, sizeof ini);
	if (cli_begin(argc, argv, report_opts, report_help, "report", &o, &rc))
		return rc;
	const char *from = cli_opt(&o, "from");
	int top = 3;
	if (!from && cli_opt(&o, "top"))
		return cli_usage_error("report: --top goes with --from");
	if (from && o.npos)
		return cli_usage_error("report: --from RESULTS.json or a design, not both");
	if (from) {
		for (int i = 0; cli_design_keys[i]; i++)
			if (cli_opt(&o, cli_design_keys[i]))
				return cli_usage_error("report: --%s does not go with --from", cli_design_keys[i]);
	}
	if ((rc = cli_opt_int(&o, "top", 1, REPORT_MAX_BUILDS, &top)))
		return rc;
	if (o.npos > 1)
		return cli_usage_error("report: one design file at most, got '%s' and '%s'", o.pos[0], o.pos[1]);
	if ((rc = cli_read_design_file(&o, &ini)))
		return rc;
	char dir[PATH_MAX];
	if (cli_opt(&o, "out"))
		snprintf(dir, sizeof dir, "%s", cli_opt(&o, "out"));
	else
		default_report_dir(from ? from : o.npos ? o.pos[0] : NULL, dir, sizeof dir);
	struct rs_db *db = cli_open_db(g, &rc);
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
			rc = cli_report_error(&err);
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
			rc = cli_usage_error("%s:%ld:%ld: malformed JSON", from, line, col);
			goto done;
		}
		if ((rc = results_rows(from, root, &rows)))
			goto done;
		if (cJSON_GetArraySize(rows) == 0) {
			rc = cli_usage_error("%s: no builds in the results (nothing passed?)", from);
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
			bool fits = cli_shell_globals(cmd, sizeof cmd, g);
			const char *args[] = {"report", "--frame", d.layout->id, "--motor", d.motor->id, "--prop", d.prop->id,
					      "--battery", d.battery->id};
			for (size_t i = 0; i < sizeof args / sizeof *args; i++)
				fits = fits && cli_shell_append(cmd, sizeof cmd, args[i]);
			snprintf(num, sizeof num, "%d", d.cells);
			fits = fits && cli_shell_append(cmd, sizeof cmd, "--cells") && cli_shell_append(cmd, sizeof cmd, num);
			snprintf(num, sizeof num, "%d", d.parallel);
			fits = fits && cli_shell_append(cmd, sizeof cmd, "--parallel") && cli_shell_append(cmd, sizeof cmd, num);
			snprintf(num, sizeof num, "%.15gkg", d.payload_kg);
			fits = fits && cli_shell_append(cmd, sizeof cmd, "--payload") && cli_shell_append(cmd, sizeof cmd, num);
			snprintf(num, sizeof num, "%.15gm", d.altitude_m);
			fits = fits && cli_shell_append(cmd, sizeof cmd, "--altitude") && cli_shell_append(cmd, sizeof cmd, num);
			snprintf(list, sizeof list, "%s", planets[0]->id);
			for (int i = 1; i < np; i++)
				snprintf(list + strlen(list), sizeof list - strlen(list), ",%s", planets[i]->id);
			fits = fits && cli_shell_append(cmd, sizeof cmd, "--planet") && cli_shell_append(cmd, sizeof cmd, list);
			bo.cmdline = fits ? cmd : NULL;
			rs_error_clear(&err);
			if (buildreport_collect(&d, planets, np, db, &bo, &reps[nrep], &err) != RS_OK) {
				rc = cli_report_error(&err);
				goto done;
			}
			nrep++;
		}
	} else {
		struct design d;
		const struct planet *planets[MAX_PLANETS];
		int np = 0;
		struct rs_error err;
		if ((rc = cli_design_from(&o, db, "report", &d, planets, &np)))
			goto done;
		struct buildreport_opts bo = {cli_opt(&o, "name"), g->cmdline, NULL};
		rs_error_clear(&err);
		if (buildreport_collect(&d, planets, np, db, &bo, &reps[0], &err) != RS_OK) {
			rc = cli_report_error(&err);
			goto done;
		}
		nrep = 1;
	}
	{
		struct rs_error err;
		rs_error_clear(&err);
		if (buildreport_write((const struct buildreport *const *)reps, nrep, dir, g->cmdline, &err) != RS_OK) {
			rc = cli_report_error(&err);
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
	cli_ini_free(&ini);
	return rc;
}
