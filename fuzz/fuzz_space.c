/* fuzz_space.c: sweep space files (the [space], [constraints] and
 * [objectives] sections and their selections and filters), read from
 * memory against the shipped databases (opened once). Only loaded and
 * validated: nothing is evaluated, so a huge space costs no more than a
 * small one. */
#include "db.h"
#include "fuzz_util.h"
#include "sweep.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	static struct rs_db *db;
	if (!db)
		db = fuzz_db();
	FILE *f = fuzz_stream(data, size);
	struct rs_error err;
	struct sweep_space s;
	if (sweep_space_read(f, "space.ini", db, &s, &err) == RS_OK)
		sweep_space_free(&s);
	fclose(f);
	return 0;
}
