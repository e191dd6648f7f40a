/* html_impl.h - what html.c (the page, its summary, plots and status
 * matrix), html_choice.c (what to use on each device) and html_detail.c
 * (the failures' images, the frame-time distributions, across APIs, the
 * environment) share; not for other files. */
#ifndef TB_HTML_IMPL_H
#define TB_HTML_IMPL_H

#include "writers.h"

#include <stdbool.h>
#include <stdio.h>

void tb__html_tag(FILE *f, const char *t, const char *cls, const char *text);
void tb__html_column_heads(FILE *f, const tb__report *r, const char *first);
void tb__html_failures(FILE *f, const tb__report *r, const char *html_path, tb__embedded *e);
void tb__html_busy_banner(FILE *f, const tb__report *r);
void tb__html_timing(FILE *f, const tb__report *r);
void tb__html_across_apis(FILE *f, const tb__report *r, const char *html_path, tb__embedded *e);
void tb__html_environment(FILE *f, const tb__report *r);
/* html_choice.c: the section; returns which cells (row x col, row-major)
 * are their family scene's pick on their device, for the plots (malloc'd;
 * NULL when out of memory). */
bool *tb__html_choice(FILE *f, const tb__report *r);

#endif
