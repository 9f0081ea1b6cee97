/* sweep_check.c: the closed-loop checks (scenario.h, the set `rotorsizer
 * check` flies) of the top K of each planet (sweep_run_checks) or of every
 * member of each planet's Pareto front (sweep_run_checks_pareto).
 *
 * Two parallel passes, each into fixed slots so that the output does not
 * depend on the thread count: the scenario list of each candidate (a design
 * build of the shared table and its maximum-speed trim), then every
 * (candidate, scenario) pair on its own, so that a single candidate's
 * scenarios also share the threads. */
#include "sweep.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "scenario.h"
#include "sweep_impl.h"

struct check_job {
	uint64_t index;
	size_t planet;
	int rank, ns, np;
	int nsc;                        /* scenarios; 0: the build failed (one "build" row) */
	struct scenario sc[SWEEP_CHECK_MAX_SCENARIOS];
	char build_err[150];
	size_t first;                   /* its first slot */
};

static enum sweep_objective first_objective(const struct sweep *w)
{
	for (int o = 0; o < SWEEP_NOBJ; o++)
		if (w->s.objective[o])
			return (enum sweep_objective)o;
	return SWEEP_FLIGHT_TIME;
}

/* The set of `rotorsizer check` (cli_sim_check.c): hover, climb, the largest
 * tilt held in steady level flight (the maximum-speed trim's, when above
 * 1 deg), every rotor out. */
static void plan_one(const struct sweep *w, struct check_job *j)
{
	struct eval_candidate c;
	struct design_build b;
	struct rs_error err;
	rs_error_clear(&err);
	sweep_candidate(w, j->index, &c);
	j->nsc = 0;
	if (eval_build(&c, &b, &err) != RS_OK) {
		snprintf(j->build_err, sizeof j->build_err, "%.140s", err.msg);
		return;
	}
	struct trim_case tc;
	struct trim_result tr;
	int ns = 0;
	trim_case_parse("max-speed", &tc, NULL, NULL, NULL);
	trim_solve(&b.tv, &tc, &tr, &err);
	scenario_parse("hover", &j->sc[ns++], &err);
	scenario_parse("climb", &j->sc[ns++], &err);
	if (tr.trimmed && tr.tilt_deg > 1) {
		char name[40];
		snprintf(name, sizeof name, "tilt:%.1f", floor(10 * tr.tilt_deg) / 10);
		scenario_parse(name, &j->sc[ns++], &err);
	}
	for (int i = 0; i < b.veh.n && ns < SWEEP_CHECK_MAX_SCENARIOS; i++) {
		char name[40];
		snprintf(name, sizeof name, "rotor-out:%d", i + 1);
		scenario_parse(name, &j->sc[ns++], &err);
	}
	j->nsc = ns;
}

static void slot_init(const struct check_job *j, struct sweep_check *o, const char *scenario)
{
	memset(o, 0, sizeof *o);
	o->index = j->index, o->planet = j->planet, o->rank = j->rank, o->ns = j->ns, o->np = j->np;
	snprintf(o->scenario, sizeof o->scenario, "%s", scenario);
	o->altitude_loss_m = o->max_tilt_deg = o->final_yaw_rate_dps = o->climb_rate_mps = NAN;
}

/* Scenario k of job j into o, on the build b of the job's candidate. */
static void fly_one(const struct check_job *j, int k, const struct design_build *b, struct sweep_check *o)
{
	struct scenario_result r;
	struct rs_error err;
	rs_error_clear(&err);
	slot_init(j, o, j->sc[k].name);
	if (scenario_run(b, &j->sc[k], NULL, &r, &err) != RS_OK) {
		snprintf(o->verdict, sizeof o->verdict, "error");
		snprintf(o->detail, sizeof o->detail, "%.300s", err.msg);
		return;
	}
	snprintf(o->verdict, sizeof o->verdict, "%s", r.verdict);
	snprintf(o->detail, sizeof o->detail, "%.300s", r.detail);
	o->altitude_loss_m = r.m.altitude_loss_m;
	o->max_tilt_deg = r.m.max_tilt_deg;
	o->final_yaw_rate_dps = r.m.final_yaw_rate_dps;
	o->climb_rate_mps = r.m.climb_rate_mps;
	o->crashed = r.m.crashed;
}

/* The jobs' scenarios into w->checks, in job order. */
static enum rs_status run_jobs(struct sweep *w, struct check_job *jobs, size_t nj, int threads, struct rs_error *err)
{
	long nl = (long)nj;
	threads = threads > 0 ? threads : 1;
	/* the trims and the dynamics need the full propeller tables */
	uint64_t *idx = calloc(nj ? nj : 1, sizeof *idx);
	if (!idx)
		return rs_error_set(err, RS_ENOMEM, NULL, 0, 0, "out of memory");
	for (size_t j = 0; j < nj; j++)
		idx[j] = jobs[j].index;
	enum rs_status st = sweep_complete(w, idx, nj, threads, err);
	free(idx);
	if (st != RS_OK)
		return st;
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
	for (long j = 0; j < nl; j++)
		plan_one(w, &jobs[j]);
	size_t total = 0;
	for (size_t j = 0; j < nj; j++) {
		jobs[j].first = total;
		total += jobs[j].nsc ? (size_t)jobs[j].nsc : 1;
	}
	size_t *job_of = malloc((total ? total : 1) * sizeof *job_of);
	if (!job_of || (total && !(w->checks = malloc(total * sizeof *w->checks)))) {
		free(job_of);
		return rs_error_set(err, RS_ENOMEM, NULL, 0, 0, "out of memory");
	}
	for (size_t j = 0; j < nj; j++)
		for (size_t q = 0; q < (jobs[j].nsc ? (size_t)jobs[j].nsc : 1); q++)
			job_of[jobs[j].first + q] = j;
	long ntot = (long)total;
#pragma omp parallel num_threads(threads)
	{
		struct design_build b; /* the last candidate's build, per thread (a pure function of it) */
		size_t built = (size_t)-1;
#pragma omp for schedule(dynamic, 1)
		for (long q = 0; q < ntot; q++) {
			const struct check_job *j = &jobs[job_of[q]];
			struct sweep_check *o = &w->checks[q];
			if (!j->nsc) {
				slot_init(j, o, "build");
				snprintf(o->verdict, sizeof o->verdict, "error");
				snprintf(o->detail, sizeof o->detail, "%s", j->build_err);
				continue;
			}
			if (built != job_of[q]) {
				struct eval_candidate c;
				sweep_candidate(w, j->index, &c);
				built = eval_build(&c, &b, NULL) == RS_OK ? job_of[q] : (size_t)-1;
			}
			if (built == job_of[q]) {
				fly_one(j, (int)((size_t)q - j->first), &b, o);
			} else { /* not reached: the first pass built it */
				slot_init(j, o, j->sc[(size_t)q - j->first].name);
				snprintf(o->verdict, sizeof o->verdict, "error");
				snprintf(o->detail, sizeof o->detail, "no design build");
			}
		}
	}
	w->nchecks = total;
	free(job_of);
	return RS_OK;
}

static void checks_clear(struct sweep *w)
{
	free(w->checks);
	w->checks = NULL;
	w->nchecks = 0;
	w->check_pareto = false;
	w->check_obj = first_objective(w);
}

enum rs_status sweep_run_checks(struct sweep *w, int k, int threads, struct rs_error *err)
{
	checks_clear(w);
	if (k > w->s.top)
		k = w->s.top;
	if (k <= 0)
		return RS_OK;
	size_t np = w->s.nplanet, nj = 0;
	struct check_job *jobs = calloc(np * (size_t)k, sizeof *jobs);
	if (!jobs)
		return rs_error_set(err, RS_ENOMEM, NULL, 0, 0, "out of memory");
	for (size_t p = 0; p < np; p++) {
		const struct ranking *rk = &w->rank[(size_t)w->check_obj * np + p];
		for (int j = 0; j < rk->n && j < k; j++, nj++) {
			const struct eval_result *r = &rk->group[(size_t)j * w->G + sweep_member_of(w, rk->index[j])];
			jobs[nj].index = rk->index[j];
			jobs[nj].planet = p;
			jobs[nj].rank = j + 1;
			jobs[nj].ns = r->ns, jobs[nj].np = r->np;
		}
	}
	enum rs_status st = run_jobs(w, jobs, nj, threads, err);
	free(jobs);
	return st;
}

enum rs_status sweep_run_checks_pareto(struct sweep *w, int threads, struct rs_error *err)
{
	checks_clear(w);
	w->check_pareto = true;
	size_t nj = 0;
	for (size_t p = 0; p < w->s.nplanet; p++) {
		sweep_pareto_sort(&w->par[p]);
		nj += w->par[p].n;
	}
	if (nj == 0)
		return RS_OK;
	struct check_job *jobs = calloc(nj, sizeof *jobs);
	if (!jobs)
		return rs_error_set(err, RS_ENOMEM, NULL, 0, 0, "out of memory");
	nj = 0;
	for (size_t p = 0; p < w->s.nplanet; p++)
		for (size_t i = 0; i < w->par[p].n; i++, nj++) {
			const struct pareto_entry *e = &w->par[p].e[i];
			jobs[nj].index = e->index;
			jobs[nj].planet = p;
			jobs[nj].rank = (int)i + 1;
			jobs[nj].ns = e->r.ns, jobs[nj].np = e->r.np;
		}
	enum rs_status st = run_jobs(w, jobs, nj, threads, err);
	free(jobs);
	return st;
}

size_t sweep_checks(const struct sweep *w, const struct sweep_check **checks, enum sweep_objective *objective)
{
	*checks = w->checks;
	if (objective)
		*objective = w->check_obj;
	return w->nchecks;
}

const char *sweep_checks_source(const struct sweep *w)
{
	return w->check_pareto ? "pareto" : sweep_objective_name(w->check_obj);
}
