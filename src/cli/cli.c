/* cli.c: the command table and cli_main (global options, dispatch); each
 * command lives in its own cli_*.c, what they share in cli_common.c. */
#include "cli.h"

#include <stdbool.h>
#include <stdio.h>
#include <string.h>

#include "cli_common.h"

/* ---- dispatch ------------------------------------------------------------ */

static const char main_help[] =
	"usage: rotorsizer [--data DIR] [--motors FILE] [--props FILE] [--batteries FILE]\n"
	"                  COMMAND [ARGS]\n"
	"Multicopter design-space and motor-selection calculator.\n\n"
	"commands:\n"
	"  point      analyse one design (hover, full throttle, flight time, warnings)\n"
	"  trim       steady-flight trims and control margins of one design\n"
	"  control    layout-level controllability (Du et al. 2015 index)\n"
	"  sim        a closed-loop flight with the 6-DOF dynamics (CVODE)\n"
	"  check      the standard closed-loop checks of one design\n"
	"  report     the build report of a design or of a sweep's best builds (HTML, plots)\n"
	"  sweep      evaluate a design space (space file) and rank the survivors\n"
	"  select     complete builds from the whole database for a payload\n"
	"  merge      join the outputs of sharded sweeps\n"
	"  prop       propeller performance from the blade-element model\n"
	"  motor      motor operating point\n"
	"  rotor      one motor, ESC and propeller on a DC supply (a test stand)\n"
	"  validate   the models against the shipped measurements (props | motors)\n"
	"  data       check the databases (data check)\n\n"
	"Global options (before or after the command):\n"
	"  --data DIR        the data folder (default: ./data, else the installed one)\n"
	"  --motors FILE     a motor database in place of the shipped motors.csv\n"
	"  --props FILE      a propeller database in place of propellers.csv\n"
	"  --batteries FILE  a battery database in place of data/batteries.csv\n"
	"Run 'rotorsizer COMMAND --help' for a command's options.\n";

int cli_main(int argc, char **argv)
{
	struct globals g;
	memset(&g, 0, sizeof g);
	static char *rest[256];
	int nrest = 0;
	static char cmdline[8192];
	/* The exact command, for reports (none when it does not fit). */
	bool fits = cli_shell_append(cmdline, sizeof cmdline, "rotorsizer");
	for (int i = 1; i < argc && fits; i++)
		fits = cli_shell_append(cmdline, sizeof cmdline, argv[i]);
	g.cmdline = fits ? cmdline : NULL;
	/* Global options may stand anywhere; take them out first. */
	int seen[4] = {0};
	for (int i = 1; i < argc; i++) {
		static const char *const names[] = {"--data", "--motors", "--props", "--batteries"};
		const char **slots[] = {&g.data_dir, &g.motors, &g.props, &g.batteries};
		bool taken = false;
		for (int k = 0; k < 4; k++) {
			size_t len = strlen(names[k]);
			if (strncmp(argv[i], names[k], len) != 0)
				continue;
			if (argv[i][len] == '=') {
				*slots[k] = argv[i] + len + 1;
			} else if (argv[i][len] == '\0') {
				if (i + 1 >= argc)
					return cli_usage_error("option '%s' needs a value", names[k]);
				*slots[k] = argv[++i];
			} else {
				continue;
			}
			if (!**slots[k])
				return cli_usage_error("option '%s': empty value", names[k]);
			if (seen[k]++)
				return cli_usage_error("option '%s' given twice", names[k]);
			taken = true;
			break;
		}
		if (!taken) {
			if (nrest >= 255)
				return cli_usage_error("too many arguments");
			rest[nrest++] = argv[i];
		}
	}
	if (!g.data_dir)
		g.data_dir = rs_db_default_dir(g.dirbuf, sizeof g.dirbuf);
	if (nrest == 0)
		return cli_usage_error("no command given (try 'rotorsizer --help')");
	const char *cmd = rest[0];
	if (strcmp(cmd, "--help") == 0 || strcmp(cmd, "-h") == 0 || strcmp(cmd, "help") == 0) {
		fputs(main_help, stdout);
		return CLI_OK;
	}
	if (strcmp(cmd, "--version") == 0) {
		puts("rotorsizer " RS_VERSION);
		return CLI_OK;
	}
	static const struct {
		const char *name;
		int (*fn)(int, char **, const struct globals *);
	} cmds[] = {{"data", cmd_data}, {"prop", cmd_prop}, {"motor", cmd_motor}, {"rotor", cmd_rotor},
		    {"point", cmd_point}, {"validate", cmd_validate}, {"trim", cmd_trim},
		    {"control", cmd_control}, {"sim", cmd_sim}, {"check", cmd_check},
		    {"sweep", cmd_sweep}, {"select", cmd_select}, {"merge", cmd_merge},
		    {"report", cmd_report}};
	for (size_t i = 0; i < sizeof cmds / sizeof cmds[0]; i++)
		if (strcmp(cmd, cmds[i].name) == 0)
			return cmds[i].fn(nrest - 1, rest + 1, &g);
	return cli_usage_error("unknown command '%s' (try 'rotorsizer --help')", cmd);
}
