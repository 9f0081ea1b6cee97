/* planet.c: one-layer-plus-isothermal atmospheres from data/planets.csv.
 *
 * Profile in geopotential height H = r h / (r + h) (1976 US standard
 * atmosphere practice; the same rule is applied to Titan and Mars):
 *   T_std(H) = T0 - L H                  for H <= H_top
 *   p(H)     = p0 (T_std / T0)^(g M / (Z R L))           (hydrostatic, L > 0)
 *   p(H)     = p_top exp(-g M (H - H_top) / (Z R T_top))  above H_top
 *   T        = T_std + dT   (ISA+dT: pressure as standard, temperature shifted)
 *   rho      = p M / (Z R T)
 *   mu       = mu_ref (T / T_ref)^1.5 (T_ref + S) / (T + S)   (Sutherland)
 *   a        = sqrt(gamma Z R T / M)  (Z held constant: a first-order
 *                                      real-gas correction, see doc/components.md)
 *   g(h)     = g0 (r / (r + h))^2
 */
#include "planet.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "csvdb.h"

enum rs_status planet_atmosphere(const struct planet *pl, double alt_m, double dT_K,
				 struct atmosphere *out, struct rs_error *err)
{
	if (!(alt_m >= PLANET_ALT_MIN_M && alt_m <= PLANET_ALT_MAX_M) || !isfinite(dT_K))
		return rs_error_set(err, RS_ERANGE, NULL, 0, 0,
				    "%s: altitude %g m outside [%g, %g] m (or bad dT %g K)",
				    pl->id, alt_m, PLANET_ALT_MIN_M, PLANET_ALT_MAX_M, dT_K);
	const double R = RS_R_UNIVERSAL;
	const double Z = pl->compressibility;
	const double r = pl->radius_m;
	const double H = r > 0 ? r * alt_m / (r + alt_m) : alt_m;
	const double gMZR = pl->g_mps2 * pl->molar_mass_kg_per_mol / (Z * R);
	double T_std, p;
	if (pl->lapse_K_per_m > 0) {
		const double L = pl->lapse_K_per_m;
		const double Htop = pl->layer_top_m;
		if (H <= Htop) {
			T_std = pl->T0_K - L * H;
			if (T_std <= 0)
				goto cold;
			p = pl->p0_Pa * pow(T_std / pl->T0_K, gMZR / L);
		} else {
			double Ttop = pl->T0_K - L * Htop;
			if (Ttop <= 0)
				goto cold;
			double ptop = pl->p0_Pa * pow(Ttop / pl->T0_K, gMZR / L);
			T_std = Ttop;
			p = ptop * exp(-gMZR * (H - Htop) / Ttop);
		}
	} else { /* isothermal planet */
		T_std = pl->T0_K;
		p = pl->p0_Pa * exp(-gMZR * H / T_std);
	}
	double T = T_std + dT_K;
	if (T <= 0)
		goto cold;
	out->T_K = T;
	out->p_Pa = p;
	out->rho_kg_per_m3 = p * pl->molar_mass_kg_per_mol / (Z * R * T);
	out->mu_Pa_s = pl->mu_ref_Pa_s * pow(T / pl->mu_ref_T_K, 1.5) *
		       (pl->mu_ref_T_K + pl->sutherland_S_K) / (T + pl->sutherland_S_K);
	out->a_mps = sqrt(pl->gamma * Z * R * T / pl->molar_mass_kg_per_mol);
	out->g_mps2 = r > 0 ? pl->g_mps2 * (r / (r + alt_m)) * (r / (r + alt_m)) : pl->g_mps2;
	return RS_OK;
cold:
	return rs_error_set(err, RS_ERANGE, NULL, 0, 0,
			    "%s: temperature at %g m with dT %g K is not positive",
			    pl->id, alt_m, dT_K);
}

/* The table t (named path) as planet_load reads it; t is freed. */
static struct planet *planet_from_table(struct csvdb *t, const char *path, size_t *n, struct rs_error *err)
{
	struct planet *pl = NULL;
	*n = 0;
	if (!t)
		return NULL;
	size_t rows = csvdb_rows(t);
	int c_id = csvdb_col(t, "id", true, err);
	if (c_id < 0 || csvdb_unique(t, c_id, err) != RS_OK)
		goto fail;
	int c_name = csvdb_col(t, "name", false, err);
	int c_src = csvdb_col(t, "source", true, err);
	if (c_src < 0)
		goto fail;
	static const struct {
		const char *name;
		size_t off;
		double lo, hi;
	} num[] = {
		{"g_mps2", offsetof(struct planet, g_mps2), 1e-3, 1e3},
		{"radius_m", offsetof(struct planet, radius_m), 1e3, 1e9},
		{"p0_Pa", offsetof(struct planet, p0_Pa), 1e-3, 1e9},
		{"T0_K", offsetof(struct planet, T0_K), 1, 5000},
		{"molar_mass_kg_per_mol", offsetof(struct planet, molar_mass_kg_per_mol), 1e-3, 1},
		{"gamma", offsetof(struct planet, gamma), 1.0, 1.7},
		{"lapse_K_per_m", offsetof(struct planet, lapse_K_per_m), 0, 0.1},
		{"layer_top_m", offsetof(struct planet, layer_top_m), 0, 1e6},
		{"compressibility", offsetof(struct planet, compressibility), 0.5, 1.5},
		{"mu_ref_Pa_s", offsetof(struct planet, mu_ref_Pa_s), 1e-7, 1e-3},
		{"mu_ref_T_K", offsetof(struct planet, mu_ref_T_K), 1, 5000},
		{"sutherland_S_K", offsetof(struct planet, sutherland_S_K), 0, 5000},
	};
	int cols[sizeof num / sizeof num[0]];
	for (size_t k = 0; k < sizeof num / sizeof num[0]; k++)
		if ((cols[k] = csvdb_col(t, num[k].name, true, err)) < 0)
			goto fail;
	pl = calloc(rows ? rows : 1, sizeof *pl);
	if (!pl) {
		rs_error_set(err, RS_ENOMEM, path, 0, 0, "out of memory");
		goto fail;
	}
	for (size_t i = 0; i < rows; i++) {
		struct planet *p = &pl[i];
		if (csvdb_text(t, i, c_id, true, p->id, sizeof p->id, err) != RS_OK ||
		    csvdb_text(t, i, c_name, false, p->name, sizeof p->name, err) != RS_OK ||
		    csvdb_text(t, i, c_src, true, p->source, sizeof p->source, err) != RS_OK)
			goto fail;
		for (size_t k = 0; k < sizeof num / sizeof num[0]; k++) {
			double *dst = (double *)(void *)((char *)p + num[k].off);
			if (csvdb_double(t, i, cols[k], true, num[k].lo, num[k].hi, NAN, dst,
					 err) != RS_OK)
				goto fail;
		}
	}
	*n = rows;
	csvdb_free(t);
	return pl;
fail:
	free(pl);
	csvdb_free(t);
	return NULL;
}

struct planet *planet_load(const char *path, size_t *n, struct rs_error *err)
{
	return planet_from_table(csvdb_read(path, err), path, n, err);
}

struct planet *planet_parse(const char *path, const char *text, size_t len, size_t *n, struct rs_error *err)
{
	return planet_from_table(csvdb_parse(path, text, len, err), path, n, err);
}

const struct planet *planet_find(const struct planet *pl, size_t n, const char *id)
{
	for (size_t i = 0; i < n; i++)
		if (strcmp(pl[i].id, id) == 0)
			return &pl[i];
	return NULL;
}
