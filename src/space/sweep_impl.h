/* sweep_impl.h: the inside of a sweep, shared by the sweep_*.c files only
 * (not installed): the handle, its rankings and fronts, and what one part
 * calls in another. Callers use sweep.h. */
#ifndef RS_SWEEP_IMPL_H
#define RS_SWEEP_IMPL_H

#include "sweep.h"

struct ranking {
	int n;
	uint64_t *index;                /* [top] */
	struct eval_result *group;      /* [top][G] */
};

struct pareto_entry {
	uint64_t index;
	struct eval_result r;
};

struct pareto {
	size_t n, cap;
	struct pareto_entry *e;
};

struct sweep {
	struct sweep_space s;           /* a shallow copy (the caller owns the lists) */
	const struct rs_db *db;
	struct eval_env *envs;          /* [prop][altitude][planet] */
	const struct eval_env **envp;   /* pointers to the same */
	size_t G;
	struct ranking *rank;           /* [objective][planet] */
	struct pareto *par;             /* [planet] */
	bool check_pareto;              /* the checks (below) are of the Pareto fronts */
	struct sweep_stats st;
	uint64_t next;                  /* first index not yet written */
	uint64_t begin, end;            /* the range of the last sweep_run */
	struct sweep_check *checks;     /* sweep_run_checks */
	size_t nchecks;
	enum sweep_objective check_obj;
	/* stage 1's full throttle, solved once (sweep_static): [motor][env][slot]
	 * with slot = ns_slot[cells in series] */
	struct eval_static *stat;
	int ns_slot[31], nslot;
};

/* A candidate's member in its vehicle group (altitude x planet). */
static inline size_t sweep_member_of(const struct sweep *w, uint64_t index)
{
	return (size_t)(index % w->G);
}

/* sweep_rank.c: offer a candidate's group to a top-K list (ties keep the
 * earlier index), a result to a front (false: out of memory); the order of
 * front entries by index, for qsort. */
void sweep_rank_offer(struct sweep *w, struct ranking *rk, enum sweep_objective o, uint64_t index, size_t member,
		      const struct eval_result *group);
bool sweep_pareto_offer(struct pareto *p, uint64_t index, const struct eval_result *r, bool margin);
int sweep_pareto_cmp(const void *a, const void *b);
/* A front into index order (an empty front may have no array). */
void sweep_pareto_sort(struct pareto *p);

#endif
