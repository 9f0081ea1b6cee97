/* cli_sweep.c: rotorsizer sweep: a design space evaluated, ranked, written with its side files (and under MPI). */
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

/* ---- rotorsizer sweep / select ----------------------------------------------- */

static const char sweep_help[] =
	"usage: rotorsizer sweep SPACE.ini [--out FILE.csv] [--top K] [--threads N]\n"
	"                        [--checkpoint FILE [--resume]] [--shard I/N] [--checks K|pareto]\n"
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
	"0 for none; a shard's default is 0), --checks pareto on every member of each\n"
	"planet's Pareto front, into FILE-checks.csv and the summary.\n"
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

int cli_default_threads(void)
{
	long n = sysconf(_SC_NPROCESSORS_ONLN);
	return n > 0 ? (int)n : 1;
}

/* Side outputs: STEM-what, written through a temporary name (outfile.h). */
void cli_side_path(const char *out, const char *what, char *path, size_t size)
{
	size_t n = strlen(out);
	if (n > 4 && strcmp(out + n - 4, ".csv") == 0)
		n -= 4;
	snprintf(path, size, "%.*s-%s", (int)n, out, what);
}

int cli_write_side(const char *out, const char *what, const struct sweep *w)
{
	char path[4096];
	struct outfile of;
	struct rs_error err;
	cli_side_path(out, what, path, sizeof path);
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

int cli_opt_checks(const struct opts *o, int *k, bool *pareto)
{
	const char *v = cli_opt(o, "checks");
	*k = -1;
	*pareto = false;
	if (!v)
		return 0;
	if (strcmp(v, "pareto") == 0) {
		*pareto = true;
		return 0;
	}
	char *end;
	errno = 0;
	long n = strtol(v, &end, 10);
	if (end == v || *end || errno || n < 0 || n > SWEEP_MAX_TOP)
		return cli_usage_error("option --checks: expected a count 0..%d or 'pareto', got \"%s\"", SWEEP_MAX_TOP, v);
	*k = (int)n;
	return 0;
}

int cli_run_checks(struct sweep *w, int k, bool pareto, int threads)
{
	struct rs_error err;
	rs_error_clear(&err);
	enum rs_status st = pareto ? sweep_run_checks_pareto(w, threads, &err) : sweep_run_checks(w, k, threads, &err);
	return st == RS_OK ? 0 : cli_report_error(&err);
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
		if (strcmp(sweep_checks_source(w), "pareto") == 0)
			fprintf(f, "checks on %s (Pareto front, %d members): %d scenarios:", s->planets[p]->id, ncand, ns);
		else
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
int cmd_sweep(int argc, char **argv, const struct globals *g)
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

/* The CSV stream of --out: a device or a pipe written directly (renaming
 * over it would replace the device node), without checkpoints; else a
 * temporary file in tmp renamed into place at the end (a checkpointed run
 * keeps its partial stream under a fixed name, reopened to resume). 0, or
 * the usage error's exit status; no --out: *csv stays NULL. */
static int sweep_open_out(const char *out, const struct sweep_run_opts *ro, char *tmp, size_t ntmp, FILE **csv,
			  bool *direct)
{
	if (out && outfile_is_special(out)) {
		if (ro->checkpoint)
			return cli_usage_error("sweep: --checkpoint needs --out to be a regular file, not %s", out);
		if (!(*csv = fopen(out, "w")))
			return cli_usage_error("%s: cannot write: %s", out, strerror(errno));
		*direct = true;
	} else if (out) {
		if (ro->checkpoint)
			snprintf(tmp, ntmp, "%s.partial", out);
		else
			snprintf(tmp, ntmp, "%s.tmp-%ld", out, (long)getpid());
		*csv = fopen(tmp, ro->resume ? "r+" : "w");
		if (!*csv) {
			int rc = cli_usage_error("%s: cannot %s: %s", ro->resume ? tmp : out,
						 ro->resume ? "open the partial output to resume" : "write", strerror(errno));
			tmp[0] = '\0';
			return rc;
		}
	}
	return 0;
}

/* The side files next to --out once the stream is in place: the closed-loop
 * checks of the top K first (checks; a shard's top is not the sweep's: merge
 * runs them), a shard's rankings and fronts (for merge --space), top,
 * pareto, checks and the summary. 0, or the exit status. */
static int sweep_side_files(const char *out, struct sweep *w, bool shard, int checks, bool pareto, int threads)
{
	int rc;
	if ((rc = cli_run_checks(w, checks, pareto, threads)))
		return rc;
	if (shard && (rc = cli_write_side(out, "state.bin", w)))
		return rc;
	if ((rc = cli_write_side(out, "top.csv", w)) || (rc = cli_write_side(out, "pareto.csv", w)) ||
	    ((pareto || checks > 0) && (rc = cli_write_side(out, "checks.csv", w))) ||
	    (rc = cli_write_side(out, "summary.json", w)))
		return rc;
	return 0;
}

static int sweep_main(int argc, char **argv, const struct globals *g, int rank)
{
	struct opts o;
	int rc;
	if (cli_begin(argc, argv, sweep_opts, sweep_help, "sweep", &o, &rc))
		return rc;
	if (o.npos != 1)
		return cli_usage_error("sweep: expected one space file (see 'rotorsizer sweep --help')");
	int top = 0, threads = cli_default_threads(), si = 0, sn = 0, checks = -1;
	bool pareto = false;
	if ((rc = cli_opt_int(&o, "top", 1, SWEEP_MAX_TOP, &top)) || (rc = cli_opt_int(&o, "threads", 1, 1024, &threads)) ||
	    (rc = cli_opt_checks(&o, &checks, &pareto)))
		return rc;
	if (cli_opt(&o, "shard")) {
		char extra;
		if (sscanf(cli_opt(&o, "shard"), "%d/%d%c", &si, &sn, &extra) != 2 || sn < 1 || si < 1 || si > sn)
			return cli_usage_error("option --shard: expected I/N with 1 <= I <= N, got \"%s\"", cli_opt(&o, "shard"));
	}
	if (cli_flag(&o, "resume") && !cli_opt(&o, "checkpoint"))
		return cli_usage_error("sweep: --resume needs --checkpoint FILE");
	if (cli_opt(&o, "checkpoint") && !cli_opt(&o, "out"))
		return cli_usage_error("sweep: --checkpoint needs --out FILE.csv");
	struct rs_error err;
	rs_error_clear(&err);
	struct rs_db *db = cli_open_db(g, &rc);
	struct sweep_space s;
	struct sweep *w = NULL;
	FILE *csv = NULL;
	char tmp[4200] = "";
	bool direct = false;
	memset(&s, 0, sizeof s);
	if (!db)
		return rc;
	if (sweep_space_load(o.pos[0], db, &s, &err) != RS_OK) {
		rc = cli_report_error(&err);
		goto done;
	}
	if (top)
		s.top = top;
	if (!(w = sweep_create(&s, db, threads, &err))) {
		rc = cli_report_error(&err);
		goto done;
	}
	struct sweep_run_opts ro = {.threads = threads, .progress = true, .stop = &sweep_stop,
				    .checkpoint = cli_opt(&o, "checkpoint"), .checkpoint_s = 1.0,
				    .resume = cli_flag(&o, "resume")};
	/* killed before the first checkpoint: nothing to resume, start afresh */
	if (ro.resume && access(ro.checkpoint, F_OK) != 0)
		ro.resume = false;
	if (sn) {
		uint64_t nveh = sweep_size(&s) / sweep_group(&s);
		ro.begin = nveh * (uint64_t)(si - 1) / (uint64_t)sn * sweep_group(&s);
		ro.end = nveh * (uint64_t)si / (uint64_t)sn * sweep_group(&s);
		if (ro.end == ro.begin) {
			rc = cli_usage_error("option --shard: part %d of %d is empty (%llu vehicles)", si, sn,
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
			rc = cli_report_error(&err);
		goto done;
	}
#ifdef RS_MPI
	ro.mpi = true;
#endif
	if ((rc = sweep_open_out(cli_opt(&o, "out"), &ro, tmp, sizeof tmp, &csv, &direct)))
		goto done;
	ro.csv = csv ? csv : stdout;
	struct sigaction sa, old;
	memset(&sa, 0, sizeof sa);
	sa.sa_handler = on_sigint;
	sigemptyset(&sa.sa_mask);
	sigaction(SIGINT, &sa, &old);
	enum rs_status st = sweep_run(w, &ro, &err);
	sigaction(SIGINT, &old, NULL);
	if (st != RS_OK) {
		rc = cli_report_error(&err);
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
		if (!ok || (!direct && rename(tmp, cli_opt(&o, "out")) != 0)) {
			rc = cli_usage_error("%s: cannot write: %s", cli_opt(&o, "out"), strerror(errno));
			goto done;
		}
		tmp[0] = '\0';
		if (direct) /* no side files next to a device */
			goto done;
		if (ro.checkpoint)
			remove(ro.checkpoint);
		if ((rc = sweep_side_files(cli_opt(&o, "out"), w, sn > 0, checks < 0 ? (sn ? 0 : s.top) : checks, pareto,
					   threads)))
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
