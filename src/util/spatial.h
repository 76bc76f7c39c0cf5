/* Spatial algebra in double precision (see spatial_t.h). */
#ifndef SWINGOPT_SPATIAL_H
#define SWINGOPT_SPATIAL_H

#define SO_T double
#define SO_RE(x) (x)
#include "util/spatial_t.h"
#undef SO_T
#undef SO_RE

#endif
