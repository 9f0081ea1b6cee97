/* utf8.c: strict UTF-8 (utf8.h), after the Unicode Standard's table of
 * well-formed byte sequences (chapter 3, table 3-7). */
#include "utf8.h"

static int cont(unsigned char c, unsigned char lo, unsigned char hi)
{
	return c >= lo && c <= hi;
}

size_t utf8_char_len(const unsigned char *s)
{
	unsigned char a = s[0];
	if (a < 0x80)
		return 1;
	if (a >= 0xC2 && a <= 0xDF)
		return cont(s[1], 0x80, 0xBF) ? 2 : 0;
	if (a >= 0xE0 && a <= 0xEF) {
		unsigned char lo = a == 0xE0 ? 0xA0 : 0x80, hi = a == 0xED ? 0x9F : 0xBF;
		if (!cont(s[1], lo, hi) || !cont(s[2], 0x80, 0xBF))
			return 0;
		if (a == 0xEF && s[1] == 0xBF && (s[2] == 0xBE || s[2] == 0xBF))
			return 0; /* U+FFFE, U+FFFF: not characters in XML */
		return 3;
	}
	if (a >= 0xF0 && a <= 0xF4) {
		unsigned char lo = a == 0xF0 ? 0x90 : 0x80, hi = a == 0xF4 ? 0x8F : 0xBF;
		return cont(s[1], lo, hi) && cont(s[2], 0x80, 0xBF) && cont(s[3], 0x80, 0xBF) ? 4 : 0;
	}
	return 0;
}
