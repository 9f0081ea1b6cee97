/* cli_rotor.c: rotorsizer rotor: one motor, ESC and propeller on a DC supply (a test stand) at a list of throttles, thrusts or rpms. */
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
		return cli_usage_error("%s: expected a throttle as a fraction 0..1 or a percentage (0.5, 50%%), got \"%s\"",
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
		return cli_usage_error("%s, or a mass (kg, g, lb, oz) for its weight in kilogram-force", err.msg);
	return cli_usage_error("%s", err.msg);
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

/* Every point of the list solved: at a throttle, for a thrust or at a speed;
 * beyond full throttle, the error says how far the rotor gets. */
static enum rs_status bench_solve(const struct rotor *rot, const struct atmosphere *atm, double volts, double speed,
				  const struct list_kind *kind, const double *val, int n, struct rotor_op *ops,
				  struct rs_error *err)
{
	for (int i = 0; i < n; i++) {
		enum rs_status st = kind == &throttle_list ? rotor_at_throttle(rot, atm, volts, val[i], speed, &ops[i], err)
				    : kind == &thrust_list ? rotor_for_thrust(rot, atm, volts, val[i], speed, &ops[i], err)
							   : rotor_at_rpm(rot, atm, volts, val[i], speed, &ops[i], err);
		struct rotor_op full;
		if (st == RS_ERANGE && rotor_at_throttle(rot, atm, volts, 1.0, speed, &full, err) == RS_OK) {
			if (kind == &thrust_list)
				rs_error_set(err, RS_ERANGE, NULL, 0, 0,
					     "rotor: a thrust of %.4g N (%.0f g) is beyond full throttle: %s with %s reaches at most %.4g N (%.0f g) on %.2f V",
					     val[i], val[i] / ROTOR_G0_MPS2 * 1000, rot->motor->id, rot->prop->id,
					     full.thrust_N, full.thrust_N / ROTOR_G0_MPS2 * 1000, volts);
			else
				rs_error_set(err, RS_ERANGE, NULL, 0, 0,
					     "rotor: %.0f rpm is beyond full throttle: %s with %s reaches at most %.0f rpm on %.2f V",
					     val[i], rot->motor->id, rot->prop->id, full.rpm, volts);
		}
		if (st != RS_OK)
			return st;
	}
	return RS_OK;
}

enum bench_format { BENCH_TEXT, BENCH_JSON, BENCH_CSV };

/* The table's head: the CSV header, or the text's line on the parts and the
 * air and its two heading lines (JSON has none). */
static void bench_head(FILE *f, enum bench_format fmt, const struct rotor *rot, const struct planet *pl, double alt,
		       const struct atmosphere *atm, double volts, double speed)
{
	static const char *const keys[] = {"throttle", "rpm", "thrust_n", "torque_nm", "shaft_power_w",
					   "motor_current_a", "motor_voltage_v", "supply_current_a",
					   "electric_power_w", "g_per_w", "warnings"};
	if (fmt == BENCH_CSV) {
		for (size_t k = 0; k < sizeof keys / sizeof *keys; k++)
			fprintf(f, "%s%s", k ? "," : "", keys[k]);
		fputc('\n', f);
	} else if (fmt == BENCH_TEXT) {
		fprintf(f, "%s (%s %s) with %s (%s %s, %.1f x %.1f in), ESC %.0f A, on %.2f V DC; "
			   "%s at %.0f m: T %.1f K, rho %.4g kg/m3, a %.1f m/s; inflow %.1f m/s\n",
			rot->motor->id, rot->motor->manufacturer, rot->motor->model, rot->prop->id,
			rot->prop->manufacturer, rot->prop->model, rot->prop->diameter_m / 0.0254,
			rot->prop->pitch_m / 0.0254, rot->esc.max_current_a, volts, pl->id, alt, atm->T_K,
			atm->rho_kg_per_m3, atm->a_mps, speed);
		fprintf(f, "%8s %7s %8s %7s %8s %7s %7s %7s %7s %7s %7s\n", "throttle", "speed", "thrust",
			"thrust", "torque", "shaft", "motor", "motor", "supply", "supply", "thrust");
		fprintf(f, "%8s %7s %8s %7s %8s %7s %7s %7s %7s %7s %7s\n", "%", "rpm", "N", "g", "N m", "W",
			"A", "V", "A", "W", "g/W");
	}
}

/* One point: a JSON object into pts, a CSV row or a text row. */
static void bench_point(FILE *f, enum bench_format fmt, cJSON *pts, const struct rotor_op *op,
			char (*w)[200], int nw)
{
	double gpw = bench_g_per_w(op);
	if (fmt == BENCH_JSON) {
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
	} else if (fmt == BENCH_CSV) {
		const double v[] = {op->throttle, op->rpm, op->thrust_N, op->torque_Nm, op->shaft_power_w,
				    op->motor_current_a, op->motor_voltage_v, op->bus_current_a,
				    op->bus_power_w, gpw};
		char joined[ROTOR_MAX_WARNINGS * 201] = "";
		for (size_t k = 0; k < sizeof v / sizeof *v; k++) {
			cli_csv_num(f, v[k]);
			fputc(',', f);
		}
		for (int k = 0; k < nw; k++) {
			strcat(joined, k ? ";" : "");
			strcat(joined, w[k]);
		}
		cli_csv_field(f, joined);
		fputc('\n', f);
	} else {
		char gbuf[16];
		if (isfinite(gpw))
			snprintf(gbuf, sizeof gbuf, "%.2f", gpw);
		else
			snprintf(gbuf, sizeof gbuf, "-");
		fprintf(f, "%8.1f %7.0f %8.3f %7.0f %8.4f %7.1f %7.2f %7.2f %7.2f %7.1f %7s\n",
			100 * op->throttle, op->rpm, op->thrust_N, op->thrust_N / ROTOR_G0_MPS2 * 1000,
			op->torque_Nm, op->shaft_power_w, op->motor_current_a, op->motor_voltage_v,
			op->bus_current_a, op->bus_power_w, gbuf);
	}
}

/* The points in the format asked for: the text lists the warnings after
 * the table; JSON is printed whole (false: it could not be). */
static bool bench_write(FILE *f, enum bench_format fmt, const struct rotor *rot, const struct planet *pl, double alt,
			const struct atmosphere *atm, double volts, double speed, const struct rotor_op *ops, int n)
{
	cJSON *root = NULL, *pts = NULL;
	if (fmt == BENCH_JSON) {
		root = cJSON_CreateObject();
		pts = cJSON_AddArrayToObject(root, "points");
	}
	bench_head(f, fmt, rot, pl, alt, atm, volts, speed);
	bool any_warning = false;
	for (int i = 0; i < n; i++) {
		char w[ROTOR_MAX_WARNINGS][200];
		int nw = bench_warnings(rot, atm, volts, &ops[i], w);
		any_warning = any_warning || nw > 0;
		bench_point(f, fmt, pts, &ops[i], w, nw);
	}
	if (fmt == BENCH_TEXT && any_warning) {
		fputs("\nWarnings\n", f);
		for (int i = 0; i < n; i++) {
			char w[ROTOR_MAX_WARNINGS][200];
			int nw = bench_warnings(rot, atm, volts, &ops[i], w);
			for (int k = 0; k < nw; k++)
				fprintf(f, "  %.1f %% throttle, %.0f rpm: %s\n", 100 * ops[i].throttle,
					ops[i].rpm, w[k]);
		}
	}
	bool ok = fmt != BENCH_JSON || cli_json_print(f, root);
	cJSON_Delete(root);
	return ok;
}

int cmd_rotor(int argc, char **argv, const struct globals *g)
{
	struct opts o;
	int rc;
	if (cli_begin_noargs(argc, argv, rotor_opts, rotor_help, "rotor", &o, &rc))
		return rc;
	if (!cli_opt(&o, "motor") || !cli_opt(&o, "prop") || !cli_opt(&o, "volts"))
		return cli_usage_error("rotor: --motor ID, --prop ID and --volts V are required");
	int modes = !!cli_opt(&o, "throttle") + !!cli_opt(&o, "thrust") + !!cli_opt(&o, "rpm");
	if (modes != 1)
		return cli_usage_error("rotor: give exactly one of --throttle LIST, --thrust LIST and --rpm LIST%s",
				   modes ? "" : " (none given)");
	bool json = cli_flag(&o, "json"), csv = cli_flag(&o, "csv");
	if (json && csv)
		return cli_usage_error("rotor: --json and --csv exclude each other");
	enum bench_format fmt = json ? BENCH_JSON : csv ? BENCH_CSV : BENCH_TEXT;
	const struct list_kind *kind = cli_opt(&o, "throttle") ? &throttle_list
				       : cli_opt(&o, "thrust") ? &thrust_list : &cli_rpm_list;
	static double val[MAX_LIST_POINTS];
	int n = 0;
	double volts = 0, speed = 0;
	if ((rc = cli_opt_value(&o, "volts", UNIT_VOLTAGE, 0.1, 1000, &volts)) ||
	    (rc = cli_opt_value(&o, "speed", UNIT_SPEED, 0, 300, &speed)) ||
	    (rc = cli_parse_list(kind, cli_opt(&o, kind->name), val, &n)))
		return rc;
	struct rs_db *db = cli_open_db(g, &rc);
	if (!db)
		return rc;
	struct rs_error err;
	rs_error_clear(&err);
	struct prop_model *pm = NULL;
	struct rotor_op *ops = NULL;
	struct out out = {0};
	const struct planet *pl;
	struct atmosphere atm;
	double alt;
	struct rotor rot = {0};
	if (!(rot.motor = rs_db_motor(db, cli_opt(&o, "motor"), &err)) ||
	    !(rot.prop = rs_db_prop(db, cli_opt(&o, "prop"), &err))) {
		rc = cli_report_error(&err);
		goto done;
	}
	if ((rc = cli_atmosphere_from(&o, db, &pl, &alt, &atm)))
		goto done;
	if (!(pm = prop_model_create(rot.prop, "bemt", rs_db_airfoil_dir(db), &err))) {
		rc = cli_report_error(&err);
		goto done;
	}
	rot.model = pm;
	if (bench_esc(&rot, &atm, volts, &err) != RS_OK || !(ops = calloc((size_t)n, sizeof *ops))) {
		rc = err.msg[0] ? cli_report_error(&err) : CLI_FAIL;
		goto done;
	}
	if (bench_solve(&rot, &atm, volts, speed, kind, val, n, ops, &err) != RS_OK) {
		rc = cli_report_error(&err);
		goto done;
	}
	if (!cli_out_open(&out)) {
		rc = CLI_FAIL;
		goto done;
	}
	if (!bench_write(out.f, fmt, &rot, pl, alt, &atm, volts, speed, ops, n))
		rc = CLI_FAIL;
done:
	rc = cli_out_end(&out, rc);
	free(ops);
	prop_model_free(pm);
	rs_db_close(db);
	return rc;
}
