/* planet.h: planetary atmospheres (Earth 1976 standard atmosphere, Titan, Mars).
 *
 * Constants come from data/planets.csv (one row per planet, each with its
 * source). planet_load() returns an array the caller frees with free().
 */
#ifndef RS_PLANET_H
#define RS_PLANET_H

#include <stddef.h>

#include "error.h"

#define RS_R_UNIVERSAL 8.314462618 /* J/(mol K), CODATA 2018 */

struct planet {
	char id[32];                   /* "earth", "titan", "mars" */
	char name[64];
	double g_mps2;                 /* surface gravity */
	double radius_m;               /* reference radius: altitudes are geometric, the
					  profile is in geopotential height r h / (r + h) */
	double p0_Pa;                  /* surface pressure */
	double T0_K;                   /* surface temperature */
	double molar_mass_kg_per_mol;  /* mean molar mass of the atmosphere */
	double gamma;                  /* ratio of specific heats */
	double lapse_K_per_m;          /* temperature lapse rate, > 0 when T falls with height */
	double layer_top_m;            /* top of the constant-lapse layer (isothermal above) */
	double compressibility;        /* Z at the surface: rho = p M / (Z R T) */
	double mu_ref_Pa_s;            /* Sutherland: mu = mu_ref (T/T_ref)^1.5 (T_ref+S)/(T+S) */
	double mu_ref_T_K;
	double sutherland_S_K;
	char source[512];
};

struct atmosphere {
	double T_K;
	double p_Pa;
	double rho_kg_per_m3;
	double mu_Pa_s;               /* dynamic viscosity */
	double a_mps;                 /* speed of sound */
	double g_mps2;
};

/* Atmosphere at geometric altitude alt_m above the reference surface with a
 * temperature offset dT_K added to the standard profile (pressure profile
 * unchanged, as in ISA+dT practice). RS_ERANGE for altitudes below -1 km or
 * above PLANET_ALT_MAX_M, or where the profile gives T <= 0. */
#define PLANET_ALT_MIN_M (-1000.0)
#define PLANET_ALT_MAX_M 30000.0
enum rs_status planet_atmosphere(const struct planet *pl, double alt_m, double dT_K,
				 struct atmosphere *out, struct rs_error *err);

/* Load data/planets.csv. Returns a malloc'd array of *n planets, or NULL. */
struct planet *planet_load(const char *path, size_t *n, struct rs_error *err);
/* The same from the file's text in memory (len bytes); path names it in
 * messages. */
struct planet *planet_parse(const char *path, const char *text, size_t len, size_t *n, struct rs_error *err);
const struct planet *planet_find(const struct planet *pl, size_t n, const char *id);

#endif
