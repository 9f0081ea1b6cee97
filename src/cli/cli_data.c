/* cli_data.c: rotorsizer data check: the databases, every row read and cross-checked. */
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

/* ---- rotorsizer data check ------------------------------------------------ */

static const char data_help[] =
	"usage: rotorsizer data check\n"
	"Load and validate every database file (motors, propellers and their geometry,\n"
	"batteries, planets, airfoil polars) and print the counts.\n";

int cmd_data(int argc, char **argv, const struct globals *g)
{
	struct opts o;
	int rc;
	if (cli_begin(argc, argv, cli_help_only, data_help, "data", &o, &rc))
		return rc;
	if (o.npos != 1 || strcmp(o.pos[0], "check") != 0)
		return cli_usage_error("data: expected 'data check'");
	struct rs_db *db = cli_open_db(g, &rc);
	if (!db)
		return rc;
	struct out out;
	if (!cli_out_open(&out)) {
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
			rc = cli_report_error(&err);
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
		rc = cli_report_error(&err);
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
			rc = cli_report_error(&err);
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
		rc = cli_report_error(&err);
		goto done;
	}
	size_t nvp = vp.n_props, nstatic = vp.n_points, nadv = vp.n_advance, napc = vp.n_apc;
	validate_prop_summary_free(&vp);
	if (validate_motor_compute(rs_db_motors(db, &nm), nm, rs_db_data_dir(db), &mo, &vm, &err) != RS_OK) {
		rc = cli_report_error(&err);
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
	rc = cli_out_end(&out, rc);
	rs_db_close(db);
	return rc;
}
