/* cli_merge.c: rotorsizer merge: the outputs of sharded sweeps joined. */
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

static const char merge_help[] =
	"usage: rotorsizer merge SHARD.csv... --out FILE.csv [--space SPACE.ini [--top K]\n"
	"                        [--checks K|pareto] [--threads N]]\n"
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
	int rc = CLI_OK, top = 0, checks = -1, threads = cli_default_threads();
	bool pareto = false;
	if ((rc = cli_opt_int(o, "top", 1, SWEEP_MAX_TOP, &top)) || (rc = cli_opt_int(o, "threads", 1, 1024, &threads)) ||
	    (rc = cli_opt_checks(o, &checks, &pareto)))
		return rc;
	struct rs_error err;
	rs_error_clear(&err);
	struct rs_db *db = cli_open_db(g, &rc);
	struct sweep_space s;
	struct sweep *w = NULL;
	memset(&s, 0, sizeof s);
	if (!db)
		return rc;
	if (sweep_space_load(cli_opt(o, "space"), db, &s, &err) != RS_OK) {
		rc = cli_report_error(&err);
		goto done;
	}
	if (top)
		s.top = top;
	if (checks < 0)
		checks = s.top;
	if (!(w = sweep_create(&s, db, threads, &err))) {
		rc = cli_report_error(&err);
		goto done;
	}
	for (int i = 0; i < n; i++) {
		char path[4096];
		cli_side_path(paths[i], "state.bin", path, sizeof path);
		if (sweep_merge_state(w, path, &err) != RS_OK) {
			rc = cli_report_error(&err);
			goto done;
		}
	}
	if (sweep_stats(w)->evaluated != sweep_size(&s)) {
		rc = cli_usage_error("merge: the shards cover %llu of %llu candidates (a shard is missing)",
				 (unsigned long long)sweep_stats(w)->evaluated, (unsigned long long)sweep_size(&s));
		goto done;
	}
	if ((rc = cli_run_checks(w, checks, pareto, threads)))
		goto done;
	const char *out = cli_opt(o, "out");
	if ((rc = cli_write_side(out, "top.csv", w)) || (rc = cli_write_side(out, "pareto.csv", w)) ||
	    ((pareto || checks > 0) && (rc = cli_write_side(out, "checks.csv", w))) ||
	    (rc = cli_write_side(out, "summary.json", w)))
		goto done;
done:
	sweep_free(w);
	sweep_space_free(&s);
	rs_db_close(db);
	return rc;
}

int cmd_merge(int argc, char **argv, const struct globals *g)
{
	struct opts o;
	int rc;
	if (cli_begin(argc, argv, merge_opts, merge_help, "merge", &o, &rc))
		return rc;
	if (o.npos < 1 || !cli_opt(&o, "out"))
		return cli_usage_error("merge: expected SHARD.csv... --out FILE.csv");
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
			rc = cli_usage_error("%s: cannot open: %s", o.pos[i], strerror(errno));
			goto done;
		}
		char h[1024];
		if (!fgets(h, sizeof h, sh[i].f) || strncmp(h, "index,vehicle,", 14) != 0) {
			rc = cli_usage_error("%s:1: not a sweep CSV stream", o.pos[i]);
			goto done;
		}
		if (!header[0])
			snprintf(header, sizeof header, "%s", h);
		else if (strcmp(header, h) != 0) {
			rc = cli_usage_error("%s:1: the header differs from %s", o.pos[i], o.pos[0]);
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
	if (outfile_open(&of, cli_opt(&o, "out"), "w", &oerr) != RS_OK) {
		rc = cli_report_error(&oerr);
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
				rc = cli_usage_error("%s:%ld: index %llu, expected %llu (a shard is missing or repeated)", sh[i].path,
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
		rc = cli_report_error(&oerr);
	if (rc == CLI_OK && cli_opt(&o, "space")) {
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
