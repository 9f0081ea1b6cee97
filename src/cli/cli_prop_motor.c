/* cli_prop_motor.c: rotorsizer prop (propeller performance) and rotorsizer motor (a motor operating point). */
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

int cmd_prop(int argc, char **argv, const struct globals *g)
{
	struct opts o;
	int rc;
	if (cli_begin_noargs(argc, argv, prop_opts, prop_help, "prop", &o, &rc))
		return rc;
	if (!cli_opt(&o, "prop"))
		return cli_usage_error("prop: --prop ID is required");
	static double rpm[MAX_RPM_POINTS];
	int n = 0;
	double speed = 0;
	if ((rc = cli_parse_rpm_list(cli_opt(&o, "rpm") ? cli_opt(&o, "rpm") : "2000:8000:1000", rpm, &n)) ||
	    (rc = cli_opt_value(&o, "speed", UNIT_SPEED, 0, 300, &speed)))
		return rc;
	const char *kind = cli_opt(&o, "model") ? cli_opt(&o, "model") : "bemt";
	if (strcmp(kind, "bemt") != 0 && strcmp(kind, "momentum") != 0)
		return cli_usage_error("option --model: expected bemt or momentum, got \"%s\"", kind);
	struct rs_db *db = cli_open_db(g, &rc);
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
	const struct prop *p = rs_db_prop(db, cli_opt(&o, "prop"), &err);
	if (!p) {
		rc = cli_report_error(&err);
		goto done;
	}
	if ((rc = cli_atmosphere_from(&o, db, &pl, &alt, &atm)))
		goto done;
	if (!(pm = prop_model_create(p, kind, rs_db_airfoil_dir(db), &err))) {
		rc = cli_report_error(&err);
		goto done;
	}
	bool json = cli_flag(&o, "json"), csv = cli_flag(&o, "csv");
	if (json && csv) {
		rc = cli_usage_error("prop: --json and --csv exclude each other");
		goto done;
	}
	if (!cli_out_open(&out)) {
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
			rc = cli_usage_error("prop: the model failed at %.0f rpm", rpm[i]);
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
	if (json && !cli_json_print(out.f, root))
		rc = CLI_FAIL;
done:
	rc = cli_out_end(&out, rc);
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

int cmd_motor(int argc, char **argv, const struct globals *g)
{
	struct opts o;
	int rc;
	if (cli_begin_noargs(argc, argv, motor_opts, motor_help, "motor", &o, &rc))
		return rc;
	if (!cli_opt(&o, "motor") || !cli_opt(&o, "volts"))
		return cli_usage_error("motor: --motor ID and --volts V are required");
	if (!!cli_opt(&o, "torque") == !!cli_opt(&o, "current"))
		return cli_usage_error("motor: give exactly one of --torque Q and --current I");
	double volts = 0, torque = NAN, current = NAN;
	if ((rc = cli_opt_value(&o, "volts", UNIT_VOLTAGE, 0.1, 1000, &volts)) ||
	    (rc = cli_opt_value(&o, "torque", UNIT_TORQUE, 0, 1000, &torque)) ||
	    (rc = cli_opt_value(&o, "current", UNIT_CURRENT, 0, 10000, &current)))
		return rc;
	struct rs_db *db = cli_open_db(g, &rc);
	if (!db)
		return rc;
	struct rs_error err;
	rs_error_clear(&err);
	struct motor_op mo;
	struct out out = {0};
	const struct motor *m = rs_db_motor(db, cli_opt(&o, "motor"), &err);
	enum rs_status st = RS_OK;
	if (m)
		st = isfinite(torque) ? motor_from_torque(m, volts, torque, &mo)
				      : motor_from_current(m, volts, current, &mo);
	if (!m) {
		rc = cli_report_error(&err);
		goto done;
	}
	if (st != RS_OK) {
		rc = cli_usage_error("motor: %s cannot run at %.3g V with %s %.4g %s (it stalls)", m->id, volts,
				 isfinite(torque) ? "torque" : "current", isfinite(torque) ? torque : current,
				 isfinite(torque) ? "N m" : "A");
		goto done;
	}
	if (!cli_out_open(&out)) {
		rc = CLI_FAIL;
		goto done;
	}
	if (cli_flag(&o, "json")) {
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
		cli_json_print(out.f, r);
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
	rc = cli_out_end(&out, rc);
	rs_db_close(db);
	return rc;
}
