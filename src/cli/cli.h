/* cli.h: the rotorsizer subcommands, over the library.
 *
 * Exit codes: 0 success; 1 an analysis could not be completed (solver
 * failure, I/O error writing output); 2 bad command line, bad value, unknown
 * id or a bad input file. Errors go to stderr as "rotorsizer: <message>";
 * results go to stdout only when the whole command succeeded.
 */
#ifndef RS_CLI_H
#define RS_CLI_H

enum { CLI_OK = 0, CLI_FAIL = 1, CLI_USAGE = 2 };

int cli_main(int argc, char **argv);

#endif
