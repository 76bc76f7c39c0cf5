/* Writing a rendered page as a PNG file with libpng, tuned for plots. */
#ifndef SWINGOPT_REPORT_PNG_WRITE_H
#define SWINGOPT_REPORT_PNG_WRITE_H

#include "swingopt/common.h"

#include <stdint.h>

/* Write the w x h page (rows top to bottom, stride bytes apart; pixels are
 * native-endian 32-bit words 0xXXRRGGBB, cairo's CAIRO_FORMAT_RGB24, the
 * top byte ignored) to file as an 8-bit RGB PNG.  name is the file named
 * in error messages (the final name when file is a temporary one).
 * Returns SO_OK, or SO_EINPUT with the reason in err. */
int so_png_write_xrgb32(const char *file, const char *name, const unsigned char *page,
                        int w, int h, int stride, so_error *err);

#endif
