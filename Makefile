# weingarten.h - build, test, bench, fuzz.
#   make            build/wg and the examples
#   make test       every test program in every build variant, one summary
#   make demo       the main job on a built-in surface (writes out/)
#   make bench      benchmarks (figures go to docs/PERFORMANCE.md by hand)
#   make fuzz SECONDS=N   libFuzzer on the OBJ and OFF readers (clang)

CC     ?= gcc
CXX    ?= g++
CLANG  := $(shell command -v clang 2>/dev/null)
CLANGXX:= $(shell command -v clang++ 2>/dev/null)
WARN   := -Wall -Wextra -Wpedantic -Werror -Wshadow
# POSIX clock_gettime for wall-clock seconds in the solver reports (the
# header falls back to clock() where a host does not ask for POSIX).
POSIX  := -D_POSIX_C_SOURCE=200809L
SHARED ?= ../shared
SECONDS ?= 60
B      := build

TEST_SRCS := $(sort $(wildcard tests/test_*.c))
TEST_NAMES:= $(patsubst tests/%.c,%,$(TEST_SRCS))
EXAMPLE_SRCS := $(filter-out examples/wg.c examples/wg_%.c,$(wildcard examples/*.c))
EXAMPLES  := $(patsubst examples/%.c,$(B)/examples/%,$(EXAMPLE_SRCS))
WG_SRCS   := examples/wg.c $(wildcard examples/wg_*.c)
BENCH_SRCS:= $(sort $(wildcard tests/bench/bench_*.c))
BENCHES   := $(patsubst tests/bench/%.c,$(B)/bench/%,$(BENCH_SRCS))

# Build variants of the test programs: name, compiler, flags.
V_gcc_CC     := gcc
V_gcc_FLAGS  := -std=c99 -O2 -g
V_gxx_CC     := g++
V_gxx_FLAGS  := -x c++ -std=c++11 -O2 -g
V_asan_CC    := gcc
V_asan_FLAGS := -std=c99 -O1 -g -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
V_clang_CC   := clang
V_clang_FLAGS:= -std=c99 -O2 -g
V_clangxx_CC := clang++
V_clangxx_FLAGS := -x c++ -std=c++11 -O2 -g
VARIANTS := gcc gxx asan
ifneq ($(CLANG),)
VARIANTS += clang
endif
ifneq ($(CLANGXX),)
VARIANTS += clangxx
endif
LINKFLAGS_asan := -fsanitize=address,undefined

.PHONY: all test demo bench fuzz clean check-static
all: $(B)/wg $(EXAMPLES)

$(B)/wg: $(WG_SRCS) weingarten.h
	@mkdir -p $(B)
	$(CC) -std=c99 -O2 $(POSIX) $(WARN) -o $@ examples/wg.c -lm

$(B)/examples/%: examples/%.c weingarten.h
	@mkdir -p $(B)/examples
	$(CC) -std=c99 -O2 $(POSIX) $(WARN) -o $@ $< -lm

# ---- tests ---------------------------------------------------------------
# One object with the implementation per variant; each test file includes
# only the declarations and links against it (two translation units).
define VARIANT_RULES
$(B)/$(1)/impl.o: tests/impl.c weingarten.h
	@mkdir -p $(B)/$(1)
	$(V_$(1)_CC) $(V_$(1)_FLAGS) $(POSIX) $(WARN) -c -o $$@ tests/impl.c
$(B)/$(1)/%: tests/%.c $(B)/$(1)/impl.o tests/wgtest.h tests/wgt_surfaces.h tests/wgt_zone.h weingarten.h
	$(V_$(1)_CC) $(V_$(1)_FLAGS) $(POSIX) $(WARN) -c -o $$@.o $$<
	$(V_$(1)_CC) $(LINKFLAGS_$(1)) -o $$@ $$@.o $(B)/$(1)/impl.o -lm
endef
$(foreach v,$(VARIANTS),$(eval $(call VARIANT_RULES,$(v))))

TEST_BINS := $(foreach v,$(VARIANTS),$(addprefix $(B)/$(v)/,$(TEST_NAMES)))

# WEINGARTEN_STATIC: the implementation private to one file, as C and C++;
# WG_NO_STDIO (C and C++) and host allocator macros.
check-static: tests/static_build.c tests/config_build.c weingarten.h
	@mkdir -p $(B)/static
	gcc -std=c99 -O1 $(WARN) -o $(B)/static/static_c tests/static_build.c -lm
	g++ -x c++ -std=c++11 -O1 $(WARN) -o $(B)/static/static_cxx tests/static_build.c -lm
	$(B)/static/static_c > $(B)/static/static_c.out
	$(B)/static/static_cxx > $(B)/static/static_cxx.out
	gcc -std=c99 -O1 $(WARN) -DWG_NO_STDIO -o $(B)/static/no_stdio tests/config_build.c -lm
	g++ -x c++ -std=c++11 -O1 $(WARN) -DWG_NO_STDIO -o $(B)/static/no_stdio_cxx tests/config_build.c -lm
	gcc -std=c99 -O1 $(WARN) -DCONFIG_HOST_ALLOCATOR -o $(B)/static/host_alloc tests/config_build.c -lm
	$(B)/static/no_stdio > /dev/null && $(B)/static/no_stdio_cxx > /dev/null && $(B)/static/host_alloc > /dev/null

test: $(TEST_BINS) check-static $(B)/wg $(EXAMPLES)
	@WG_SHARED=$(SHARED) B=$(B) VARIANTS="$(VARIANTS)" TESTS="$(TEST_NAMES)" \
	  bash tests/run.sh

# ---- demo, bench ----------------------------------------------------------
demo: $(B)/wg
	$(B)/wg demo --out out

bench: $(B)/wg $(BENCHES)
	@for b in $(BENCHES); do echo "== $$b"; WG_SHARED=$(SHARED) $$b || exit 1; done
	$(B)/wg bench iso

$(B)/bench/%: tests/bench/%.c weingarten.h tests/wgt_zone.h
	@mkdir -p $(B)/bench
	$(CC) -std=c99 -O2 -march=native $(POSIX) $(WARN) -o $@ $< -lm

# ---- fuzz -----------------------------------------------------------------
FUZZ_SRCS := $(wildcard tests/fuzz/fuzz_*.c)
FUZZ_TARGETS := $(patsubst tests/fuzz/%.c,%,$(FUZZ_SRCS))
fuzz:
	@if ! printf 'int LLVMFuzzerTestOneInput(const char*d,unsigned long n){(void)d;(void)n;return 0;}' | \
	    clang -fsanitize=fuzzer -x c - -o /dev/null 2>/dev/null; then \
	  echo "installing clang's fuzzer runtime (libclang-rt-14-dev)"; \
	  (apt-get update -qq && apt-get install -y -qq libclang-rt-14-dev clang) >/dev/null; fi
	@mkdir -p $(B)/fuzz
	@for t in $(FUZZ_TARGETS); do \
	  clang -std=c99 -O1 -g -fsanitize=fuzzer,address,undefined $(WARN) \
	    -o $(B)/fuzz/$$t tests/fuzz/$$t.c -lm || exit 1; \
	  mkdir -p $(B)/fuzz/corpus_$$t; cp tests/fuzz/corpus/$$t/* $(B)/fuzz/corpus_$$t/ 2>/dev/null; \
	  $(B)/fuzz/$$t -max_total_time=$(SECONDS) -max_len=4096 $(B)/fuzz/corpus_$$t || exit 1; \
	done

clean:
	rm -rf $(B) out
