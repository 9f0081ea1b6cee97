/* sweep_enum.c: the enumeration: candidate index <-> digits over the lists
 * (a mixed-radix number, outermost first, sweep.h) and a candidate's parts
 * from its index (sweep_candidate). */
#include "sweep.h"

#include "sweep_impl.h"

uint64_t sweep_size(const struct sweep_space *s)
{
	return (uint64_t)s->npayload * s->nlayout * s->nmotor * s->nprop * s->nbattery * s->ncells *
	       s->nparallel * s->naltitude * s->nplanet;
}

size_t sweep_group(const struct sweep_space *s)
{
	return s->naltitude * s->nplanet;
}

void sweep_decode(const struct sweep_space *s, uint64_t i, struct sweep_digits *d)
{
	d->planet = (size_t)(i % s->nplanet), i /= s->nplanet;
	d->altitude = (size_t)(i % s->naltitude), i /= s->naltitude;
	d->parallel = (size_t)(i % s->nparallel), i /= s->nparallel;
	d->cells = (size_t)(i % s->ncells), i /= s->ncells;
	d->battery = (size_t)(i % s->nbattery), i /= s->nbattery;
	d->prop = (size_t)(i % s->nprop), i /= s->nprop;
	d->motor = (size_t)(i % s->nmotor), i /= s->nmotor;
	d->layout = (size_t)(i % s->nlayout), i /= s->nlayout;
	d->payload = (size_t)i;
}

uint64_t sweep_encode(const struct sweep_space *s, const struct sweep_digits *d)
{
	uint64_t i = d->payload;
	i = i * s->nlayout + d->layout;
	i = i * s->nmotor + d->motor;
	i = i * s->nprop + d->prop;
	i = i * s->nbattery + d->battery;
	i = i * s->ncells + d->cells;
	i = i * s->nparallel + d->parallel;
	i = i * s->naltitude + d->altitude;
	i = i * s->nplanet + d->planet;
	return i;
}

void sweep_candidate(const struct sweep *w, uint64_t index, struct eval_candidate *c)
{
	const struct sweep_space *s = &w->s;
	struct sweep_digits d;
	sweep_decode(s, index, &d);
	size_t g = d.prop * w->G;
	c->layout = s->layouts[d.layout];
	c->motor = s->motors[d.motor];
	c->battery = s->batteries[d.battery];
	c->cells = s->cells[d.cells];
	c->parallel = s->parallel[d.parallel];
	c->payload_kg = s->payloads_kg[d.payload];
	c->env = w->envp[g + d.altitude * s->nplanet + d.planet];
	c->group = w->envp + g;
	c->ngroup = (int)w->G;
	int ns = c->cells > 0 ? c->cells : c->battery->cells;
	int slot = w->stat && ns >= 1 && ns <= 30 ? w->ns_slot[ns] : -1;
	size_t env = g + d.altitude * s->nplanet + d.planet;
	c->stat = slot >= 0 ? &w->stat[(d.motor * s->nprop * w->G + env) * (size_t)w->nslot + (size_t)slot] : NULL;
}
