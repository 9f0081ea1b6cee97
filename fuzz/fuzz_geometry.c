/* fuzz_geometry.c: the propeller geometry loader and the airfoil polar
 * loader, through the model that reads them. Byte 0 picks which one. What
 * does not depend on the input is made once per process: the scratch
 * airfoil index that points at the fuzzed polar, and the shipped sections
 * the blade-element model borrows (prop_model_create_sections, the same
 * model bit for bit as loading them per propeller). */
#include "airfoil.h"
#include "fuzz_util.h"
#include "planet.h"
#include "prop.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

struct fuzz_geometry_state {
	char adir[160], polar[200], geom[160];
	struct airfoil *inner, *outer; /* the default sections, data/airfoils */
};

static void fuzz_geometry_init(struct fuzz_geometry_state *g)
{
	const char *dir = fuzz_dir();
	char idx[200];
	static const uint8_t index[] = "airfoil_id,name,ncrit,mach,re,file\nfz,F,6,0,100000,fz/re_100000.csv\n";
	snprintf(g->adir, sizeof g->adir, "%s/airfoils", dir);
	mkdir(g->adir, 0700);
	snprintf(idx, sizeof idx, "%s/fz", g->adir);
	mkdir(idx, 0700);
	snprintf(idx, sizeof idx, "%s/index.csv", g->adir);
	fuzz_write(idx, index, sizeof index - 1);
	snprintf(g->polar, sizeof g->polar, "%s/fz/re_100000.csv", g->adir);
	snprintf(g->geom, sizeof g->geom, "%s/geom.csv", dir);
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
	if (!(g->inner = airfoil_load_opts("data/airfoils", ain, &ao, &err)) ||
	    !(g->outer = airfoil_load_opts("data/airfoils", aout, &ao, &err))) {
		fprintf(stderr, "fuzz_geometry: the shipped sections: %s\n", err.msg);
		abort();
	}
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	static struct fuzz_geometry_state g;
	struct rs_error err;
	if (size < 1)
		return 0;
	if (!g.inner)
		fuzz_geometry_init(&g);
	if (data[0] % 2 == 0) {
		/* a polar file behind a valid index */
		fuzz_write(g.polar, data + 1, size - 1);
		struct airfoil *af = airfoil_load(g.adir, "fz", &err);
		if (af) {
			struct airfoil_coeffs c;
			for (int k = -40; k <= 40; k++)
				airfoil_eval(af, k * 0.1, 5e4, 0.3, &c);
			airfoil_free(af);
		}
	} else {
		/* a blade geometry file for a 10 x 5 in propeller */
		fuzz_write(g.geom, data + 1, size - 1);
		struct prop p;
		memset(&p, 0, sizeof p);
		snprintf(p.id, sizeof p.id, "fz");
		p.diameter_m = 0.254;
		p.pitch_m = 0.127;
		p.blades = 2;
		p.mass_kg = 0.02;
		snprintf(p.geometry, sizeof p.geometry, "%s", g.geom);
		struct prop_model *m = prop_model_create_sections(&p, g.inner, g.outer, NULL, &err);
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
