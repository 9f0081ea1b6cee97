/* fuzz_geometry.c: the propeller geometry reader and the airfoil polar
 * reader, through the model that reads them. Byte 0 picks which one; the
 * rest is the file's text, read from memory (airfoil_parse_polar and
 * prop_model_create_sections_text: the checks of airfoil_load and of a
 * geometry file). The shipped sections the blade-element model borrows are
 * loaded once per process, not per input. */
#include "airfoil.h"
#include "fuzz_util.h"
#include "planet.h"
#include "prop.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* The default sections from data/airfoils, as prop_model_create loads them. */
static void fuzz_geometry_sections(struct airfoil **inner, struct airfoil **outer)
{
	struct prop_bemt_opts o;
	struct prop p;
	struct rs_error err;
	const char *ain, *aout;
	prop_bemt_opts_default(&o);
	memset(&p, 0, sizeof p);
	prop_section_ids(&p, &o, &ain, &aout);
	struct airfoil_opts ao = {.cd_max = o.cd_max,
				  .low_re = (enum airfoil_low_re)o.low_re,
				  .viterna_start = (enum airfoil_viterna_start)o.viterna_start};
	if (!(*inner = airfoil_load_opts("data/airfoils", ain, &ao, &err)) ||
	    !(*outer = airfoil_load_opts("data/airfoils", aout, &ao, &err))) {
		fprintf(stderr, "fuzz_geometry: the shipped sections: %s\n", err.msg);
		abort();
	}
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	static struct airfoil *inner, *outer;
	struct rs_error err;
	if (size < 1)
		return 0;
	const char *text = (const char *)data + 1;
	if (data[0] % 2 == 0) {
		/* a polar file at Re 1e5 */
		struct airfoil *af = airfoil_parse_polar("fz", "re_100000.csv", text, size - 1, 1e5, NULL, &err);
		if (af) {
			struct airfoil_coeffs c;
			for (int k = -40; k <= 40; k++)
				airfoil_eval(af, k * 0.1, 5e4, 0.3, &c);
			airfoil_free(af);
		}
	} else {
		/* a blade geometry file for a 10 x 5 in propeller */
		if (!inner)
			fuzz_geometry_sections(&inner, &outer);
		struct prop p;
		memset(&p, 0, sizeof p);
		snprintf(p.id, sizeof p.id, "fz");
		p.diameter_m = 0.254;
		p.pitch_m = 0.127;
		p.blades = 2;
		p.mass_kg = 0.02;
		struct prop_model *m = prop_model_create_sections_text(&p, "geom.csv", text, size - 1, inner, outer,
								      NULL, &err);
		if (m) {
			struct atmosphere atm = {288.15, 101325, 1.225, 1.789e-5, 340.3, 9.80665};
			struct prop_point pt;
			prop_eval(m, &atm, 5000, 0, &pt);
			if (!(pt.thrust_N == pt.thrust_N))
				abort(); /* never NaN */
			prop_model_free(m);
		}
	}
	return 0;
}
