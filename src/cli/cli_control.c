/* cli_control.c: rotorsizer control: layout-level controllability (the ACAI of Du et al. 2015). */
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

int cmd_control(int argc, char **argv, const struct globals *g)
{
	struct opts o;
	int rc;
	if (cli_begin_noargs(argc, argv, control_opts, control_help, "control", &o, &rc))
		return rc;
	static const char *const required[] = {"frame", "arm", "mass", "max-thrust", "km"};
	for (size_t i = 0; i < sizeof required / sizeof *required; i++)
		if (!cli_opt(&o, required[i]))
			return cli_usage_error("control: --%s is required", required[i]);
	double arm = 0, mass = 0, gravity = 9.80665, tmax = 0, tmin = 0, km = 0;
	if ((rc = cli_opt_value(&o, "arm", UNIT_LENGTH, 1e-3, 100, &arm)) ||
	    (rc = cli_opt_value(&o, "mass", UNIT_MASS, 1e-3, 1e5, &mass)) ||
	    (rc = cli_opt_value(&o, "g", UNIT_NONE, 0.01, 100, &gravity)) ||
	    (rc = cli_opt_value(&o, "max-thrust", UNIT_FORCE, 1e-6, 1e6, &tmax)) ||
	    (rc = cli_opt_value(&o, "min-thrust", UNIT_FORCE, 0, 1e6, &tmin)) ||
	    (rc = cli_opt_value(&o, "km", UNIT_LENGTH, 0, 10, &km)))
		return rc;
	if (tmin >= tmax)
		return cli_usage_error("control: --min-thrust %g N must be below --max-thrust %g N", tmin, tmax);
	struct rs_db *db = cli_open_db(g, &rc);
	if (!db)
		return rc;
	struct rs_error err;
	rs_error_clear(&err);
	struct out out = {0};
	const struct frame_layout *lp = rs_db_layout(db, cli_opt(&o, "frame"), &err);
	struct frame_layout l;
	if (!lp) {
		rc = cli_report_error(&err);
		goto done;
	}
	l = *lp;
	if (cli_opt(&o, "spins") && frame_set_spins(&l, cli_opt(&o, "spins"), &err) != RS_OK) {
		rc = cli_report_error(&err);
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
		rc = cli_report_error(&err);
		goto done;
	}
	if (!cli_out_open(&out)) {
		rc = CLI_FAIL;
		goto done;
	}
	if (cli_flag(&o, "json")) {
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
		cli_json_print(out.f, root);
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
	rc = cli_out_end(&out, rc);
	rs_db_close(db);
	return rc;
}
