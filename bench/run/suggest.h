/* suggest.h - "did you mean": the name nearest to a misspelt word among
 * candidates, for the messages of usage errors (a technique, an option, a
 * value, a backend, a case name). Implemented in bench/run/options.c.
 *
 * The distance is the edit distance (insertions, deletions, substitutions
 * and two neighbours swapped count one each; case ignored). A name is kept
 * only when it is near enough to be a slip: at most about a third of the
 * longer of the two changed, or the word begins the name (written in
 * part); of equals, the first.
 *
 *   tb_suggest s = tb_suggest_start(word);
 *   tb_suggest_names(&s, "repeat|clamp_to_edge", "|");  (or tb_suggest_try per name)
 *   char near[320];
 *   fprintf(stderr, "no value '%s'%s\n", word, tb_suggest_text(&s, near, sizeof near));
 *
 * Nothing is allocated: a tb_suggest is a value, and the word it points
 * to must outlive it. */
#ifndef TB_SUGGEST_H
#define TB_SUGGEST_H

#include <stddef.h>

typedef struct tb_suggest {
	const char *word;
	char best[256]; /* the nearest name so far */
	int score;      /* lower is nearer; -1 while no name is near */
} tb_suggest;

tb_suggest tb_suggest_start(const char *word);
/* Considers the name name[0..len) (not NUL-terminated: a part of a list). */
void tb_suggest_try(tb_suggest *s, const char *name, size_t len);
/* Considers each name of a list split at any of the separator characters
 * ("|" for allowed values, ", " for "gl, gl:egl, vk"). */
void tb_suggest_names(tb_suggest *s, const char *names, const char *separators);
/* Writes "; did you mean 'NAME'?" into out, or "" when no name was near;
 * returns out. */
const char *tb_suggest_text(const tb_suggest *s, char *out, size_t outlen);

#endif
