/* The shared library (`make lib`: build/libweingarten.so): the whole
 * implementation, exported through WGDEF with WG_SHARED_LIBRARY, built
 * with -fvisibility=hidden so that only the public wg_ functions are
 * visible (check-static checks the export list). */
#define WEINGARTEN_IMPLEMENTATION
#include "../weingarten.h"
