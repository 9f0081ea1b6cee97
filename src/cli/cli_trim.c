/* cli_trim.c: rotorsizer trim: steady-flight trims and control margins of one design. */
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
				return cli_usage_error("option --case: at most %d cases", MAX_CASES);
			struct case_req *r = &req[(*nreq)++];
			char what[160];
			if (trim_case_parse(expand[k], &r->c, r->cg, &r->has_cg, &err) != RS_OK) {
				snprintf(what, sizeof what, "option --case: %.140s", err.msg);
				return cli_usage_error("%s", what);
			}
			if (r->c.failed_rotor > n_rotors)
				return cli_usage_error("option --case: rotor-out:%d, but the design has %d rotors",
						   r->c.failed_rotor, n_rotors);
		}
	}
	if (*nreq == 0)
		return cli_usage_error("option --case: no case given");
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

int cmd_trim(int argc, char **argv, const struct globals *g)
{
	struct opts o;
	struct ini_ctx ini;
	memset(&ini, 0, sizeof ini);
	int rc;
	if (cli_begin(argc, argv, trim_opts, trim_help, "trim", &o, &rc))
		return rc;
	if (o.npos > 1)
		return cli_usage_error("trim: one design file at most");
	if ((rc = cli_read_design_file(&o, &ini)))
		return rc;
	struct rs_db *db = cli_open_db(g, &rc);
	const struct planet *planets[MAX_PLANETS];
	struct design d;
	struct out out = {0};
	cJSON *root = NULL, *arr = NULL;
	int np = 0, nreq = 0;
	static struct case_req req[MAX_CASES];
	if (!db)
		goto done;
	if ((rc = cli_design_from(&o, db, "trim", &d, planets, &np)))
		goto done;
	if (!cli_opt(&o, "case")) {
		rc = cli_usage_error("trim: --case is required (try --case all)");
		goto done;
	}
	if ((rc = parse_cases(cli_opt(&o, "case"), d.rotors, req, &nreq)))
		goto done;
	if ((rc = cli_same_vehicle(&d, planets, np, db)))
		goto done;
	if (!cli_out_open(&out)) {
		rc = CLI_FAIL;
		goto done;
	}
	bool json = cli_flag(&o, "json");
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
			rc = cli_report_error(&err);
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
			rc = cli_report_error(&err);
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
					rc = cli_report_error(&err);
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
				rc = cli_report_error(&err);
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
		cli_json_print(out.f, root);
done:
	rc = cli_out_end(&out, rc);
	cJSON_Delete(root);
	rs_db_close(db);
	cli_ini_free(&ini);
	return rc;
}
