/* usage.h - the command line's help (bench/run/usage.c): the options of
 * run and golden as data, each subcommand's usage, and their printing;
 * main.c parses with the same table. Private to bench/run/main.c and
 * usage.c (and fuzz/fuzz_cli.c, which includes main.c). */
#ifndef TB_USAGE_H
#define TB_USAGE_H

#include <stdio.h>

/* The options of run and golden: what parse_cli takes, what their --help
 * lists and what a misspelt option is compared with. arg is the value's
 * form (NULL: a flag); help is lines joined by '\n'. */
enum { IN_RUN = 1, IN_GOLDEN = 2 };
typedef struct tb__cli_option {
	const char *name, *arg;
	unsigned in;
	const char *help;
} tb__cli_option;

extern const tb__cli_option tb__cli_options[];
extern const int tb__cli_option_count;

/* A subcommand's help: its usage lines, what it does, its options (for run
 * and golden, tb__cli_options of that `in`), and its exit status. */
typedef struct tb__command_help {
	const char *name;
	const char *usage;
	const char *about;
	unsigned in;
	const char *end;
} tb__command_help;

extern const tb__command_help tb__commands[];
extern const int tb__command_count;

/* The help of the command of that name; NULL when there is none. */
const tb__command_help *tb__command_find(const char *name);
/* A command's usage, what it does, its options and its exit status. */
void tb__print_command_help(FILE *f, const tb__command_help *c);
/* Every command's usage line and where the help is. */
void tb__print_usage(FILE *f);

#endif
