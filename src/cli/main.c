/* main.c: the rotorsizer program, a thin layer over librotorsizer.a. */
#include <signal.h>

#include "cli.h"

int main(int argc, char **argv)
{
	/* A closed pipe is a write error with a message (EPIPE), not a silent death. */
	signal(SIGPIPE, SIG_IGN);
	return cli_main(argc, argv);
}
