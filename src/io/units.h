/* units.h: values with units on the command line and in INI files
 * ("2.5kg", "900g", "20min", "1500m", "15C"), converted to SI.
 *
 * A bare number takes the kind's default unit (kg, m, s, m/s, deg, degC,
 * A, V, W, N m, rpm). Whitespace between number and unit is allowed.
 */
#ifndef RS_UNITS_H
#define RS_UNITS_H

#include "error.h"

enum unit_kind {
	UNIT_NONE,        /* a plain number */
	UNIT_MASS,        /* -> kg: kg, g, lb, oz */
	UNIT_LENGTH,      /* -> m: m, cm, mm, km, in, ft */
	UNIT_TIME,        /* -> s: s, min, h */
	UNIT_SPEED,       /* -> m/s: m/s, mps, km/h, kmh, kn */
	UNIT_ANGLE,       /* -> deg (kept in degrees): deg, rad */
	UNIT_TEMPERATURE, /* -> K: C, degC, K, F */
	UNIT_CURRENT,     /* -> A: A, mA */
	UNIT_VOLTAGE,     /* -> V: V, mV */
	UNIT_POWER,       /* -> W: W, kW */
	UNIT_TORQUE,      /* -> N m: Nm, N.m, mNm */
	UNIT_FORCE,       /* -> N: N, kgf, gf */
	UNIT_RPM          /* -> rpm: rpm, rps, rad/s */
};

/* Parse s as a number with an optional unit of the given kind. `what` names
 * the option or key for the message ("option --payload: ..."). The result
 * must be finite; RS_EINVAL with a message otherwise. */
enum rs_status units_parse(const char *s, enum unit_kind kind, const char *what,
			   double *out, struct rs_error *err);

const char *units_default(enum unit_kind kind);

#endif
