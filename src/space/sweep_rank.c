/* sweep_rank.c: the rankings and Pareto fronts: the bounded top K per
 * objective and planet (each entry with its vehicle group), the front per
 * planet, and the closed-loop checks of the top K (sweep_run_checks). */
#include "sweep.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "scenario.h"
#include "sweep_impl.h"

/* The objective's value, larger is better; NAN when not ranked. */
static double objective_key(enum sweep_objective o, const struct eval_result *r)
{
	if (r->reason != EVAL_PASS)
		return NAN;
	switch (o) {
	case SWEEP_FLIGHT_TIME: return r->flight_time_hover_s;
	case SWEEP_AUW: return -r->auw_kg;
	case SWEEP_HOVER_POWER: return -r->hover_power_w;
	case SWEEP_ROTOR_OUT: return r->stage == 3 ? r->rotor_out_margin : (double)NAN;
	case SWEEP_NOBJ: break;
	}
	return NAN;
}

void sweep_rank_offer(struct sweep *w, struct ranking *rk, enum sweep_objective o, uint64_t index, size_t member,
		      const struct eval_result *group)
{
	double v = objective_key(o, &group[member]);
	int K = w->s.top;
	size_t G = w->G;
	if (!isfinite(v))
		return;
	/* position: after every entry at least as good (ties: lower index first,
	 * and indices arrive in increasing order) */
	int pos = rk->n;
	while (pos > 0 && objective_key(o, &rk->group[(size_t)(pos - 1) * G + sweep_member_of(w, rk->index[pos - 1])]) < v)
		pos--;
	if (pos >= K)
		return;
	int last = rk->n < K ? rk->n : K - 1;
	memmove(&rk->index[pos + 1], &rk->index[pos], (size_t)(last - pos) * sizeof *rk->index);
	memmove(&rk->group[(size_t)(pos + 1) * G], &rk->group[(size_t)pos * G], (size_t)(last - pos) * G * sizeof *rk->group);
	rk->index[pos] = index;
	memcpy(&rk->group[(size_t)pos * G], group, G * sizeof *group);
	if (rk->n < K)
		rk->n++;
}

static bool dominates(const struct eval_result *a, const struct eval_result *b, bool margin)
{
	bool ge = a->flight_time_hover_s >= b->flight_time_hover_s && a->auw_kg <= b->auw_kg &&
		  (!margin || a->rotor_out_margin >= b->rotor_out_margin);
	bool gt = a->flight_time_hover_s > b->flight_time_hover_s || a->auw_kg < b->auw_kg ||
		  (margin && a->rotor_out_margin > b->rotor_out_margin);
	return ge && gt;
}

bool sweep_pareto_offer(struct pareto *p, uint64_t index, const struct eval_result *r, bool margin)
{
	if (r->reason != EVAL_PASS || !isfinite(r->flight_time_hover_s) || (margin && !isfinite(r->rotor_out_margin)))
		return true;
	for (size_t i = 0; i < p->n; i++)
		if (dominates(&p->e[i].r, r, margin))
			return true;
	size_t m = 0;
	for (size_t i = 0; i < p->n; i++)
		if (!dominates(r, &p->e[i].r, margin))
			p->e[m++] = p->e[i];
	p->n = m;
	if (p->n == p->cap) {
		size_t cap = p->cap ? 2 * p->cap : 64;
		struct pareto_entry *e = realloc(p->e, cap * sizeof *e);
		if (!e)
			return false;
		p->e = e;
		p->cap = cap;
	}
	p->e[p->n].index = index;
	p->e[p->n].r = *r;
	p->n++;
	return true;
}

int sweep_top(const struct sweep *w, enum sweep_objective o, size_t planet, const uint64_t **index,
	      const struct eval_result **result)
{
	const struct ranking *rk = &w->rank[(size_t)o * w->s.nplanet + planet];
	*index = rk->index;
	*result = rk->group;
	return rk->n;
}

const struct eval_result *sweep_top_group(const struct sweep *w, enum sweep_objective o, size_t planet, int k)
{
	return &w->rank[(size_t)o * w->s.nplanet + planet].group[(size_t)k * w->G];
}

/* ---- closed-loop checks of the top K -------------------------------------------------- */

static enum sweep_objective first_objective(const struct sweep *w)
{
	for (int o = 0; o < SWEEP_NOBJ; o++)
		if (w->s.objective[o])
			return (enum sweep_objective)o;
	return SWEEP_FLIGHT_TIME;
}

/* One candidate's checks into out[0..SWEEP_CHECK_MAX_SCENARIOS): the set of
 * `rotorsizer check` (cli.c): hover, climb, the largest tilt held in steady
 * level flight (the maximum-speed trim's, when above 1 deg), every rotor out.
 * Returns the number of scenarios. */
static int check_one(const struct sweep *w, uint64_t index, size_t planet, int rank, struct sweep_check *out)
{
	struct eval_candidate c;
	struct design_build b;
	struct rs_error err;
	struct scenario sc[SWEEP_CHECK_MAX_SCENARIOS];
	int ns = 0;
	rs_error_clear(&err);
	sweep_candidate(w, index, &c);
	memset(out, 0, sizeof *out);
	out->index = index, out->planet = planet, out->rank = rank;
	if (eval_build(&c, &b, &err) != RS_OK) {
		snprintf(out->scenario, sizeof out->scenario, "build");
		snprintf(out->verdict, sizeof out->verdict, "error");
		snprintf(out->detail, sizeof out->detail, "%.150s", err.msg);
		out->altitude_loss_m = out->max_tilt_deg = out->final_yaw_rate_dps = out->climb_rate_mps = NAN;
		return 1;
	}
	struct trim_case tc;
	struct trim_result tr;
	trim_case_parse("max-speed", &tc, NULL, NULL, NULL);
	trim_solve(&b.tv, &tc, &tr, &err);
	scenario_parse("hover", &sc[ns++], &err);
	scenario_parse("climb", &sc[ns++], &err);
	if (tr.trimmed && tr.tilt_deg > 1) {
		char name[40];
		snprintf(name, sizeof name, "tilt:%.1f", floor(10 * tr.tilt_deg) / 10);
		scenario_parse(name, &sc[ns++], &err);
	}
	for (int i = 0; i < b.veh.n && ns < SWEEP_CHECK_MAX_SCENARIOS; i++) {
		char name[40];
		snprintf(name, sizeof name, "rotor-out:%d", i + 1);
		scenario_parse(name, &sc[ns++], &err);
	}
	for (int k = 0; k < ns; k++) {
		struct sweep_check *o = &out[k];
		struct scenario_result r;
		memset(o, 0, sizeof *o);
		o->index = index, o->planet = planet, o->rank = rank;
		snprintf(o->scenario, sizeof o->scenario, "%s", sc[k].name);
		rs_error_clear(&err);
		if (scenario_run(&b, &sc[k], NULL, &r, &err) != RS_OK) {
			snprintf(o->verdict, sizeof o->verdict, "error");
			snprintf(o->detail, sizeof o->detail, "%.150s", err.msg);
			o->altitude_loss_m = o->max_tilt_deg = o->final_yaw_rate_dps = o->climb_rate_mps = NAN;
			continue;
		}
		snprintf(o->verdict, sizeof o->verdict, "%s", r.verdict);
		snprintf(o->detail, sizeof o->detail, "%.150s", r.detail);
		o->altitude_loss_m = r.m.altitude_loss_m;
		o->max_tilt_deg = r.m.max_tilt_deg;
		o->final_yaw_rate_dps = r.m.final_yaw_rate_dps;
		o->climb_rate_mps = r.m.climb_rate_mps;
		o->crashed = r.m.crashed;
	}
	return ns;
}

enum rs_status sweep_run_checks(struct sweep *w, int k, int threads, struct rs_error *err)
{
	free(w->checks);
	w->checks = NULL;
	w->nchecks = 0;
	w->check_obj = first_objective(w);
	if (k > w->s.top)
		k = w->s.top;
	if (k <= 0)
		return RS_OK;
	size_t np = w->s.nplanet, nj = 0;
	uint64_t *job_index = malloc(np * (size_t)k * sizeof *job_index);
	size_t *job_planet = malloc(np * (size_t)k * sizeof *job_planet);
	int *job_rank = malloc(np * (size_t)k * sizeof *job_rank), *job_n = calloc(np * (size_t)k, sizeof *job_n);
	struct sweep_check *slots = malloc(np * (size_t)k * SWEEP_CHECK_MAX_SCENARIOS * sizeof *slots);
	enum rs_status st = RS_OK;
	if (!job_index || !job_planet || !job_rank || !job_n || !slots) {
		st = rs_error_set(err, RS_ENOMEM, NULL, 0, 0, "out of memory");
		goto done;
	}
	for (size_t p = 0; p < np; p++) {
		const struct ranking *rk = &w->rank[(size_t)w->check_obj * np + p];
		for (int j = 0; j < rk->n && j < k; j++, nj++) {
			job_index[nj] = rk->index[j];
			job_planet[nj] = p;
			job_rank[nj] = j + 1;
		}
	}
	if ((st = sweep_complete(w, job_index, nj, threads, err)) != RS_OK) /* the dynamics need the full tables */
		goto done;
	long nl = (long)nj;
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads > 0 ? threads : 1)
	for (long j = 0; j < nl; j++)
		job_n[j] = check_one(w, job_index[j], job_planet[j], job_rank[j], &slots[(size_t)j * SWEEP_CHECK_MAX_SCENARIOS]);
	size_t total = 0;
	for (size_t j = 0; j < nj; j++)
		total += (size_t)job_n[j];
	if (total && !(w->checks = malloc(total * sizeof *w->checks))) {
		st = rs_error_set(err, RS_ENOMEM, NULL, 0, 0, "out of memory");
		goto done;
	}
	for (size_t j = 0; j < nj; j++)
		for (int q = 0; q < job_n[j]; q++)
			w->checks[w->nchecks++] = slots[j * SWEEP_CHECK_MAX_SCENARIOS + (size_t)q];
done:
	free(job_index);
	free(job_planet);
	free(job_rank);
	free(job_n);
	free(slots);
	return st;
}

size_t sweep_checks(const struct sweep *w, const struct sweep_check **checks, enum sweep_objective *objective)
{
	*checks = w->checks;
	if (objective)
		*objective = w->check_obj;
	return w->nchecks;
}

int sweep_pareto_cmp(const void *a, const void *b)
{
	uint64_t x = ((const struct pareto_entry *)a)->index, y = ((const struct pareto_entry *)b)->index;
	return x < y ? -1 : x > y;
}
