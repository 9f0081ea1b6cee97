/* fuzz_ini.c: the INI design file, through the program's own reading of
 * it: what `trim FILE --case -` runs before its analysis (cli_read_ini on
 * the file, then cli_design_from resolving the design against the shipped
 * databases; the bad case then ends that run). The input is read from
 * memory and the databases are opened once, not per input. Must never
 * crash or hang. */
#include "cli_common.h"
#include "fuzz_util.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* trim's options (cli_trim.c), which the design file's keys fill */
static const struct optdef fuzz_ini_opts[] = {
	{"help", false}, DESIGN_OPTS, {"case", true}, {"json", false}, {NULL, false}};

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	static struct rs_db *db;
	if (!db)
		db = fuzz_db();
	FILE *f = fuzz_stream(data, size);
	struct opts o;
	struct ini_ctx ini;
	memset(&ini, 0, sizeof ini);
	if (cli_parse_opts(0, NULL, fuzz_ini_opts, &o, "trim") == CLI_OK &&
	    cli_read_ini_stream(f, "design.ini", &o, &ini) == CLI_OK) {
		struct design d;
		const struct planet *planets[MAX_PLANETS];
		int np = 0;
		if (cli_design_from(&o, db, "trim", &d, planets, &np) == CLI_OK && !(np >= 1 && np <= MAX_PLANETS))
			abort(); /* a resolved design has its planets */
	}
	cli_ini_free(&ini);
	fclose(f);
	return 0;
}
