/* utf8.h: strict UTF-8 for text that goes into XHTML, SVG and JSON. */
#ifndef RS_UTF8_H
#define RS_UTF8_H

#include <stddef.h>

/* The byte length (1 to 4) of the well-formed UTF-8 character at s whose
 * code point XML 1.0 can hold (no surrogates, overlong forms, code points
 * above U+10FFFF, U+FFFE or U+FFFF), or 0. Control characters are left to
 * the caller (they are 1). s must be NUL-terminated. */
size_t utf8_char_len(const unsigned char *s);

#endif
