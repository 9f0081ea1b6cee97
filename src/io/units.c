/* units.c: number-with-unit parsing for the CLI and INI files. */
#include "units.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

struct unit {
	enum unit_kind kind;
	const char *name;
	double scale;   /* SI = value * scale + offset */
	double offset;
};

static const struct unit units[] = {
	{UNIT_MASS, "kg", 1.0, 0}, {UNIT_MASS, "g", 1e-3, 0},
	{UNIT_MASS, "lb", 0.45359237, 0}, {UNIT_MASS, "oz", 0.028349523125, 0},
	{UNIT_LENGTH, "m", 1.0, 0}, {UNIT_LENGTH, "cm", 1e-2, 0}, {UNIT_LENGTH, "mm", 1e-3, 0},
	{UNIT_LENGTH, "km", 1e3, 0}, {UNIT_LENGTH, "in", 0.0254, 0}, {UNIT_LENGTH, "ft", 0.3048, 0},
	{UNIT_TIME, "s", 1.0, 0}, {UNIT_TIME, "min", 60.0, 0}, {UNIT_TIME, "h", 3600.0, 0},
	{UNIT_SPEED, "m/s", 1.0, 0}, {UNIT_SPEED, "mps", 1.0, 0},
	{UNIT_SPEED, "km/h", 1.0 / 3.6, 0}, {UNIT_SPEED, "kmh", 1.0 / 3.6, 0},
	{UNIT_SPEED, "kn", 1852.0 / 3600.0, 0},
	{UNIT_ANGLE, "deg", 1.0, 0}, {UNIT_ANGLE, "rad", 180.0 / M_PI, 0},
	{UNIT_TEMPERATURE, "C", 1.0, 273.15}, {UNIT_TEMPERATURE, "degC", 1.0, 273.15},
	{UNIT_TEMPERATURE, "K", 1.0, 0}, {UNIT_TEMPERATURE, "F", 5.0 / 9.0, 273.15 - 32.0 * 5.0 / 9.0},
	{UNIT_CURRENT, "A", 1.0, 0}, {UNIT_CURRENT, "mA", 1e-3, 0},
	{UNIT_VOLTAGE, "V", 1.0, 0}, {UNIT_VOLTAGE, "mV", 1e-3, 0},
	{UNIT_POWER, "W", 1.0, 0}, {UNIT_POWER, "kW", 1e3, 0},
	{UNIT_TORQUE, "Nm", 1.0, 0}, {UNIT_TORQUE, "N.m", 1.0, 0}, {UNIT_TORQUE, "mNm", 1e-3, 0},
	{UNIT_FORCE, "N", 1.0, 0}, {UNIT_FORCE, "kgf", 9.80665, 0}, {UNIT_FORCE, "gf", 9.80665e-3, 0},
	{UNIT_RPM, "rpm", 1.0, 0}, {UNIT_RPM, "rps", 60.0, 0}, {UNIT_RPM, "rad/s", 30.0 / M_PI, 0},
};

const char *units_default(enum unit_kind kind)
{
	switch (kind) {
	case UNIT_NONE: return "";
	case UNIT_MASS: return "kg";
	case UNIT_LENGTH: return "m";
	case UNIT_TIME: return "s";
	case UNIT_SPEED: return "m/s";
	case UNIT_ANGLE: return "deg";
	case UNIT_TEMPERATURE: return "C";
	case UNIT_CURRENT: return "A";
	case UNIT_VOLTAGE: return "V";
	case UNIT_POWER: return "W";
	case UNIT_TORQUE: return "Nm";
	case UNIT_FORCE: return "N";
	case UNIT_RPM: return "rpm";
	}
	return "";
}

static void list_units(enum unit_kind kind, char *buf, size_t n)
{
	buf[0] = '\0';
	for (size_t i = 0; i < sizeof units / sizeof units[0]; i++) {
		if (units[i].kind != kind)
			continue;
		size_t len = strlen(buf);
		if (len + strlen(units[i].name) + 3 >= n)
			break;
		strcat(buf, len ? ", " : "");
		strcat(buf, units[i].name);
	}
}

enum rs_status units_parse(const char *s, enum unit_kind kind, const char *what,
			   double *out, struct rs_error *err)
{
	char *end;
	if (!s || !*s)
		return rs_error_set(err, RS_EINVAL, NULL, 0, 0, "%s: expected a value, got an empty string", what);
	while (isspace((unsigned char)*s))
		s++;
	errno = 0;
	double v = strtod(s, &end);
	if (end == s || errno == ERANGE || !isfinite(v))
		return rs_error_set(err, RS_EINVAL, NULL, 0, 0, "%s: expected a number%s%s, got \"%s\"",
				    what, kind == UNIT_NONE ? "" : " with a unit such as ",
				    units_default(kind), s);
	while (isspace((unsigned char)*end))
		end++;
	/* strtod accepts "inf"/"nan" and hex; only plain decimal numbers are wanted. */
	for (const char *c = s; c < end; c++)
		if (isalpha((unsigned char)*c) && *c != 'e' && *c != 'E')
			return rs_error_set(err, RS_EINVAL, NULL, 0, 0, "%s: expected a decimal number, got \"%s\"", what, s);
	if (*end == '\0') {
		*out = kind == UNIT_TEMPERATURE ? v + 273.15 : v;
		return RS_OK;
	}
	size_t ulen = strlen(end);
	while (ulen > 0 && isspace((unsigned char)end[ulen - 1]))
		ulen--;
	/* The exact spelling first; then any case ("KG", "Rpm"), except where
	 * the case of a leading m is a prefix (milli against mega: "1MA" is not
	 * 1 mA, "20MIN" is refused rather than guessed). */
	const struct unit *hit = NULL;
	for (size_t i = 0; i < sizeof units / sizeof units[0] && !hit; i++)
		if (units[i].kind == kind && strlen(units[i].name) == ulen && strncmp(end, units[i].name, ulen) == 0)
			hit = &units[i];
	for (size_t i = 0; i < sizeof units / sizeof units[0] && !hit; i++)
		if (units[i].kind == kind && strlen(units[i].name) == ulen &&
		    strncasecmp(end, units[i].name, ulen) == 0 &&
		    !(ulen > 1 && (units[i].name[0] == 'm' || units[i].name[0] == 'M') && end[0] != units[i].name[0]))
			hit = &units[i];
	if (hit) {
		*out = v * hit->scale + hit->offset;
		return RS_OK;
	}
	char known[256];
	list_units(kind, known, sizeof known);
	if (kind == UNIT_NONE)
		return rs_error_set(err, RS_EINVAL, NULL, 0, 0, "%s: expected a plain number, got \"%s\"", what, s);
	return rs_error_set(err, RS_EINVAL, NULL, 0, 0, "%s: unknown unit \"%.*s\" in \"%s\" (expected one of: %s)",
			    what, (int)ulen, end, s, known);
}
