/* battery.h: LiPo packs (DESIGN.md section 4).
 *
 *   V_bus = n_s V_oc,cell(SOC) - I_bus R_pack,  R_pack = n_s R_cell / n_p
 *
 * Flight time integrates the discharge (battery_flight_time), it is not
 * capacity over one current. struct battery is loaded from data/batteries.csv
 * by battery_load() (array, caller frees with free()).
 */
#ifndef RS_BATTERY_H
#define RS_BATTERY_H

#include <stddef.h>

#include "error.h"

struct battery {
	char id[64];
	char manufacturer[64];
	char model[96];
	int cells;                      /* series cells of the catalogue pack */
	double capacity_Ah;
	double c_cont;                  /* continuous C rating */
	double mass_kg;
	double ir_per_cell_ohm;         /* NAN when the source gives none (rule in battery.c) */
	char source[512];
};

struct pack {
	int ns, np;                     /* cells in series, packs (strings) in parallel */
	double capacity_Ah;             /* np * capacity */
	double usable_fraction;         /* share of capacity flown (default 0.8) */
	double r_ohm;                   /* pack resistance */
	double max_current_a;           /* c_cont * capacity */
	double mass_kg;
	double energy_Wh;               /* nominal, ns * 3.7 V * capacity */
};

/* A pack of the catalogue battery's cells: ns in series (0 keeps the catalogue
 * count; another count scales mass and voltage per cell, as a builder would
 * order the same cells in another pack) and np such strings in parallel
 * (np >= 1). usable_fraction in (0, 1]. */
enum rs_status battery_pack(const struct battery *b, int ns, int np, double usable_fraction,
			    struct pack *out, struct rs_error *err);

/* Internal-resistance rule when the catalogue gives none (doc/components.md,
 * "Battery"): a log-log fit to the 182 measured cells of
 * data/battery_cells_ir.csv (2006-2010, 1-6 Ah, 10-45 C):
 *   R_cell = BATTERY_IR_COEF_OHM_AH * c_cont^BATTERY_IR_C_EXPONENT / capacity_Ah
 * (residual scatter factor 1.2; modern packs are usually lower, so this errs
 * on the side of more sag). Pack wiring and connector: BATTERY_WIRING_OHM. */
#define BATTERY_IR_COEF_OHM_AH 0.0635
#define BATTERY_IR_C_EXPONENT (-0.42)
#define BATTERY_WIRING_OHM 0.002
#define BATTERY_CELL_NOMINAL_V 3.7
/* Per-cell resistance of a catalogue battery: ir_per_cell_ohm when given,
 * else the rule above. */
double battery_cell_resistance(const struct battery *b);

/* LiPo open-circuit cell voltage at state of charge soc (0..1), piecewise
 * linear through a 5 %-step resting-voltage table, 4.20 V full to 3.27 V
 * empty (source in battery.c); soc is clamped to [0, 1]. */
double battery_cell_ocv(double soc);
double battery_pack_ocv(const struct pack *p, double soc);

/* The bus current a load draws when the pack's open-circuit voltage is v_oc:
 * the caller's model of the vehicle (it solves the bus sag itself).
 * Returns RS_OK or a failure (for example: cannot hover at this voltage). */
typedef enum rs_status (*battery_load_fn)(double v_oc, void *ctx, double *i_bus_a);

/* Integrate the discharge from full to the usable fraction under the load:
 * dSOC/dt = -I_bus / capacity. Returns the time in seconds, and the mean
 * bus current; ends early (RS_ESOLVE, with the time reached) if the load
 * fails before the usable charge is used.
 *
 * The method: since the load depends on SOC only through the open-circuit
 * voltage, t = 3600 C int ds / I_bus(s) over [1 - usable, 1] (the same
 * integral as dSOC/dt = -I/C, taken in SOC), with 1/I_bus interpolated in
 * the voltage at BATTERY_CHEB_START + 1 Chebyshev points (doubled while the
 * estimated relative error is above BATTERY_CHEB_TOL, up to BATTERY_CHEB_MAX)
 * and integrated exactly over each linear step of the OCV table. When the
 * load fails at a point, or the estimate stays too large, the stepwise rule
 * below gives the figure. tests/test_property.c holds it to 1e-3 of a
 * fine-step time integration. */
#define BATTERY_CHEB_START 6
#define BATTERY_CHEB_MAX 24
#define BATTERY_CHEB_TOL 1e-6
enum rs_status battery_flight_time(const struct pack *p, battery_load_fn load, void *ctx,
				   double *time_s, double *mean_current_a);

/* The stepwise rule: composite Simpson in SOC with per_step intervals on
 * each 5 % step of the OCV table (its kinks fall on interval ends), ending
 * where the load fails (RS_ESOLVE, the time reached). */
#define BATTERY_SIMPSON_PER_STEP 4
enum rs_status battery_flight_time_stepwise(const struct pack *p, battery_load_fn load, void *ctx, int per_step,
					    double *time_s, double *mean_current_a);

struct battery *battery_load(const char *path, size_t *n, struct rs_error *err);
const struct battery *battery_find(const struct battery *b, size_t n, const char *id);

#endif
