/* hover.c: a program of its own over librotorsizer (built against an
 * installed copy with `pkg-config --cflags --libs --static rotorsizer`).
 *
 * Opens the databases in the installed data folder (rs_db_default_dir), builds
 * one design, the shipped default mission's parts unless ids are given, and
 * prints its hover electric power on Earth at sea level:
 *   hover [FRAME MOTOR PROP BATTERY PAYLOAD_KG]
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include <db.h>      /* installed in include/rotorsizer/; Cflags: -I${includedir}/rotorsizer */
#include <design.h>
#include <point.h>

int main(int argc, char **argv)
{
	/* data/missions/default.ini's parts */
	const char *frame = "hex-x", *motor = "kde2814xf-515", *prop = "apce_11x5.5",
		   *battery = "gens-ace-6s-5000-45c";
	double payload_kg = 1.0;
	if (argc == 6) {
		frame = argv[1], motor = argv[2], prop = argv[3], battery = argv[4];
		payload_kg = atof(argv[5]);
	} else if (argc != 1) {
		fprintf(stderr, "usage: hover [FRAME MOTOR PROP BATTERY PAYLOAD_KG]\n");
		return 2;
	}
	char dir[4096];
	struct rs_error err;
	rs_error_clear(&err);
	struct rs_db_paths paths = {rs_db_default_dir(dir, sizeof dir), NULL, NULL, NULL, NULL};
	struct rs_db *db = rs_db_open(&paths, &err);
	struct point_result *res = malloc(sizeof *res);
	int rc = 1;
	if (!db || !res)
		goto done;
	struct design d;
	design_defaults(&d);
	if (!(d.layout = rs_db_layout(db, frame, &err)) || !(d.motor = rs_db_motor(db, motor, &err)) ||
	    !(d.prop = rs_db_prop(db, prop, &err)) || !(d.battery = rs_db_battery(db, battery, &err)) ||
	    !(d.planet = rs_db_planet(db, "earth", &err)))
		goto done;
	d.rotors = d.layout->n;
	d.payload_kg = payload_kg;
	if (point_analyse(&d, db, res, &err) != RS_OK)
		goto done;
	if (res->can_hover)
		printf("%s, %d x %s, %s, %s, payload %.3f kg: hover electric power %.1f W\n", frame, d.rotors,
		       motor, prop, battery, payload_kg, res->hover_bus.power_w);
	else
		printf("%s: cannot hover: %s\n", frame, res->hover_reason);
	rc = 0;
done:
	if (rc)
		fprintf(stderr, "hover: %s\n", err.msg[0] ? err.msg : rs_status_str(err.status));
	free(res);
	rs_db_close(db);
	return rc;
}
