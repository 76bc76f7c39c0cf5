/* Writing a rendered page as a PNG file (zlib, two halves compressed at
 * once), tuned for plots. */
#ifndef SWINGOPT_REPORT_PNG_WRITE_H
#define SWINGOPT_REPORT_PNG_WRITE_H

#include "swingopt/common.h"

#include <stdint.h>

/* Write the w x h page (rows top to bottom, stride bytes apart; pixels are
 * native-endian 32-bit words 0xXXRRGGBB, cairo's CAIRO_FORMAT_RGB24, the
 * top byte ignored) to file as an 8-bit RGB PNG.  name is the file named
 * in error messages (the final name when file is a temporary one).
 * The bytes depend only on the page, never on the machine (the split is
 * fixed by the size).  Returns SO_OK, or the status with the reason in err. */
int so_png_write_xrgb32(const char *file, const char *name, const unsigned char *page,
                        int w, int h, int stride, so_error *err);

#endif
