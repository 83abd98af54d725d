/* The one translation unit of the test programs that holds the
 * implementation; every test file includes only the declarations, so each
 * test program also checks that two translation units link into one.
 * Built with WG_SHARED_LIBRARY and -fvisibility=hidden in the gcc variant
 * it is also build/libweingarten.so and .a (Makefile, V_gcc_IMPL); with
 * WG_NO_SIMD it is the portable object the examples run on. */
#define WEINGARTEN_IMPLEMENTATION
#include "../weingarten.h"
#if defined(WG_NO_SIMD) && defined(WG__SP_X86)
#error "WG_NO_SIMD left the AVX2/AVX-512 Cholesky tiles in"
#endif
