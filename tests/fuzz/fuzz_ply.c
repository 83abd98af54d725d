/* libFuzzer target for the PLY reader: make fuzz SECONDS=N.
 * Without clang: tests/fuzz/replay.c replays a corpus through it. */
#define WEINGARTEN_IMPLEMENTATION
#include "../../weingarten.h"
#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (wg_fuzz_ply(data, size) != 0) abort();
  return 0;
}
