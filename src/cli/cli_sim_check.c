/* cli_sim_check.c: rotorsizer sim (a closed-loop flight) and rotorsizer check (the standard closed-loop checks). */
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

/* sim's scenarios: --scenario, else the design file's 'scenarios', a
 * comma-separated list, each of the given duration (0: its own), into
 * sc[0..max); 0, or the usage error's exit status. */
static int sim_scenarios(const struct opts *o, const struct design *d, double duration, struct scenario *sc, int max,
			 int *n)
{
	const char *list = cli_opt(o, "scenario") ? cli_opt(o, "scenario") : cli_opt(o, "scenarios");
	char buf[512];
	int ns = 0;
	snprintf(buf, sizeof buf, "%s", list);
	for (char *save = NULL, *t = strtok_r(buf, ", ", &save); t; t = strtok_r(NULL, ", ", &save)) {
		struct rs_error err;
		if (ns >= max)
			return cli_usage_error("option --scenario: too many scenarios");
		if (scenario_parse(t, &sc[ns], &err) != RS_OK)
			return cli_usage_error("option --scenario: %.300s", err.msg);
		sc[ns].duration_s = duration;
		if (sc[ns].kind == SCN_ROTOR_OUT && sc[ns].rotor > d->rotors)
			return cli_usage_error("option --scenario: rotor-out:%d, but the design has %d rotors",
					       sc[ns].rotor, d->rotors);
		ns++;
	}
	if (ns == 0)
		return cli_usage_error("sim: no scenario given");
	*n = ns;
	return 0;
}

/* check's standard set into sc (room for FRAME_MAX_ROTORS + 3): hover,
 * climb, the largest tilt held in steady level flight (the tilt of the
 * maximum-speed trim: the static maximum tilt cannot be held, the vehicle
 * accelerates and the axial inflow cuts the thrust), every rotor out. The
 * number of scenarios. */
static int check_scenarios(const struct design_build *b, struct scenario *sc)
{
	struct rs_error err;
	rs_error_clear(&err);
	struct trim_case tc;
	struct trim_result tr;
	int ns = 0;
	trim_case_parse("max-speed", &tc, NULL, NULL, NULL);
	trim_solve(&b->tv, &tc, &tr, &err);
	scenario_parse("hover", &sc[ns++], &err);
	scenario_parse("climb", &sc[ns++], &err);
	if (tr.trimmed && tr.tilt_deg > 1) {
		char name[40];
		snprintf(name, sizeof name, "tilt:%.1f", floor(10 * tr.tilt_deg) / 10);
		scenario_parse(name, &sc[ns++], &err);
	}
	for (int i = 0; i < b->veh.n; i++) {
		char name[40];
		snprintf(name, sizeof name, "rotor-out:%d", i + 1);
		scenario_parse(name, &sc[ns++], &err);
	}
	return ns;
}

/* One scenario's JSON into the array, or as the whole document when there
 * is no array (one scenario on one planet); the document. */
static cJSON *scenario_add_json(cJSON *root, cJSON *arr, cJSON *j)
{
	if (arr) {
		cJSON_AddItemToArray(arr, j);
		return root;
	}
	cJSON_Delete(root);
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
		return cli_usage_error("%s: one design file at most", cmd);
	if ((rc = cli_read_design_file(&oo, &ini)))
		return rc;
	struct rs_db *db = cli_open_db(g, &rc);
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
	bool json = cli_flag(&oo, "json");
	if (!db)
		goto done;
	if ((rc = cli_design_from(&oo, db, cmd, &d, planets, &np)))
		goto done;
	if (!check && !cli_opt(&oo, "scenario") && !cli_opt(&oo, "scenarios")) {
		rc = cli_usage_error("sim: --scenario is required (or 'scenarios' in the design file)");
		goto done;
	}
	if (!check && (rc = cli_opt_value(&oo, "duration", UNIT_TIME, 0.01, 3600, &duration)))
		goto done;
	if ((rc = cli_same_vehicle(&d, planets, np, db)))
		goto done;
	if (!check) {
		if ((rc = sim_scenarios(&oo, &d, duration, sc, (int)(sizeof sc / sizeof sc[0]), &ns)))
			goto done;
		if (cli_opt(&oo, "out")) {
			if (np > 1 || ns > 1) {
				rc = cli_usage_error("sim: --out takes one scenario on one planet");
				goto done;
			}
			struct rs_error err;
			if (outfile_open(&of, cli_opt(&oo, "out"), "w", &err) != RS_OK) {
				rc = cli_report_error(&err);
				goto done;
			}
			csv = of.f;
		}
	}
	if (!cli_out_open(&out)) {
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
			rc = cli_report_error(&err);
			goto done;
		}
		if (!json && !check && np > 1)
			fprintf(out.f, "%s%s on %s: %d rotors, all-up mass %.3f kg\n", p ? "\n" : "",
				d.layout ? d.layout->id : "flat ring", planets[p]->id, b.veh.n, b.veh.mass_kg);
		if (check) {
			ns = check_scenarios(&b, sc);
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
					rc = cli_report_error(&err);
					goto done;
				}
				solver_failed(&r, &err);
				failed++;
			}
			if (json)
				root = scenario_add_json(root, arr, scenario_json(&sc[k], &r, np > 1 ? planets[p]->id : NULL));
			else
				fprintf(out.f, "%-14s %-24s %s\n", sc[k].name, r.verdict, r.detail);
		}
		design_build_free(&b);
	}
	if (json)
		cli_json_print(out.f, root);
	if (failed) {
		fprintf(stderr, "rotorsizer: %s: %d case%s failed in the solver (see the verdicts)\n", cmd, failed,
			failed > 1 ? "s" : "");
		rc = CLI_FAIL;
		shown = true; /* the verdicts are the output, failures and all */
		if (csv) {
			fprintf(stderr, "rotorsizer: %s: not written (the simulation failed)\n", cli_opt(&oo, "out"));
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
		rc = cli_out_close(&out, rc == CLI_OK || shown) ? CLI_FAIL : rc;
	cJSON_Delete(root);
	rs_db_close(db);
	cli_ini_free(&ini);
	return rc;
}

int cmd_sim(int argc, char **argv, const struct globals *g)
{
	struct opts o;
	int rc;
	if (cli_begin(argc, argv, sim_opts, sim_help, "sim", &o, &rc))
		return rc;
	return run_scenarios(&o, g, "sim", false);
}

static const char check_help[] =
	"usage: rotorsizer check [DESIGN] [--json]\n"
	"The standard closed-loop checks of one design: hover, full-power climb, the\n"
	"trim's maximum tilt, and every single rotor failure, one verdict line each.\n" DESIGN_USAGE;

static const struct optdef check_opts[] = {{"help", false}, DESIGN_OPTS, {"json", false}, {NULL, false}};

int cmd_check(int argc, char **argv, const struct globals *g)
{
	struct opts o;
	int rc;
	if (cli_begin(argc, argv, check_opts, check_help, "check", &o, &rc))
		return rc;
	return run_scenarios(&o, g, "check", true);
}
