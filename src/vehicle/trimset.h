/* trimset.h: a trim case with its control margin, and the standard set of
 * trims for a design (hover, maximum tilt, climb and speed, and hover with
 * each single rotor failed).
 *
 * Control margin: the available control authority index (ACAI) of Du, Quan,
 * Yang and Cai (JGCD 38(5), 2015; alloc.h) at the trim: B from the vehicle's
 * geometry with each rotor's k = Q/T at its trimmed speed (the failed
 * rotor's k from the healthy hover), thrust bounds from 0 to the thrust at
 * each rotor's upper speed bound (the failed rotor 0..0), and the demand
 * G = (sum of trimmed thrusts, 0, 0, 0). With yaw (4-D) and without (3-D,
 * the degraded mode that gives up yaw).
 *
 * Verdict: "controllable" (trimmed, ACAI > 0), "trimmable but
 * uncontrollable" (trimmed, ACAI <= 0), "cannot hover" (no trim).
 *
 * Ownership: caller-owned structs; the design build is only read.
 */
#ifndef RS_TRIMSET_H
#define RS_TRIMSET_H

#include <stdbool.h>

#include "design.h"
#include "trim.h"

enum trimset_verdict { TS_CONTROLLABLE, TS_TRIM_ONLY, TS_CANNOT_HOVER };

struct trimset_case {
	struct trim_result trim;
	double acai, acai_no_yaw;        /* N (or N m, mixed as in the paper); NAN when not trimmed */
	enum trimset_verdict verdict;
	bool controllable_no_yaw;
	double max_throttle;             /* highest throttle of the working rotors */
	double power_increase;           /* electric power / healthy hover power - 1 */
};

const char *trimset_verdict_str(enum trimset_verdict v);
/* The verdict as said of a case: "no trim" for a failed case that is not a hover. */
const char *trimset_case_verdict(const struct trimset_case *tc);

/* Solve one case and add its margin; hover_k_m (may be NULL) gives k for a
 * failed rotor. */
enum rs_status trimset_case(const struct design_build *b, const struct trim_case *c,
			    const double *hover_k_m, struct trimset_case *out, struct rs_error *err);

struct trimset {
	struct trimset_case hover, max_tilt, max_climb, max_speed;
	int n_out;
	struct trimset_case rotor_out[FRAME_MAX_ROTORS];
	double seconds;                  /* wall time of the whole set */
};

enum rs_status trimset_run(const struct design_build *b, struct trimset *out, struct rs_error *err);

#endif
