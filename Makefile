# weingarten.h - build, test, bench, fuzz.
#   make            build/wg and the examples
#                   needs: a C99 compiler (CC, default gcc) and make
#   make test       every test program in every build variant, one summary
#                   (built in parallel, -j$(JOBS) unless -j is given; run
#                   two programs at a time, TEST_JOBS=1 for one by one)
#                   needs: CC (gcc) and CXX (g++); clang and clang++ for the
#                   clang variants, which are skipped, saying so, when
#                   missing (apt-get install clang adds them); ../shared
#                   (or SHARED=DIR) for the tests on shared data, which
#                   skip, saying so, when it is absent; python3 (each
#                   one found: PATH and /usr/bin) for tests/python, one
#                   named skip without any. Installs nothing (.ci/run
#                   installs blender and python3-numpy).
#   make demo       the main job on a built-in surface (writes out/)
#                   needs: CC
#   make bench      benchmarks (figures go to docs/PERFORMANCE.md by hand)
#                   needs: CC (with -march=native), ../shared for the NIST
#                   and mesh benchmarks; for the CGAL curvature comparison
#                   (tests/bench/bench_curvature_cgal.cpp) CXX and Debian's
#                   libcgal-dev and libeigen3-dev, which it installs with
#                   apt-get when missing (and skips, saying so, when it
#                   cannot). Nothing else is installed; no test uses CGAL.
#   make figures    docs/figures/*.png (the demo's panels, zebra and
#                   histograms, isolines, the bent shapes); needs: CC
#   make lib        build/libweingarten.so (soname libweingarten.so.MAJOR)
#                   and build/libweingarten.a for hosts (ctypes,
#                   Blender, plugins): only the wg_ functions exported;
#                   needs: CC
#   make test-blender  the Blender add-on inside Blender (blender -b);
#                   needs: blender (apt-get install blender; .ci/run
#                   installs it), skips saying so without it
#   make fuzz SECONDS=N   libFuzzer on the OBJ and OFF readers (clang)
#                   needs: clang with its fuzzer runtime; installs both
#                   (apt-get install clang libclang-rt-VERSION-dev, as root)
#                   when missing.
#
# Compilers: CC and CXX are taken from the command line or the environment
# (make CC=clang CXX=clang++); make's built-in defaults (cc, g++) become
# gcc and g++. The gcc and asan variants use CC, the gxx variant CXX, the
# clang variants CLANG and CLANGXX.

ifeq ($(origin CC),default)
CC := gcc
endif
ifeq ($(origin CXX),default)
CXX := g++
endif
CLANG   ?= clang
CLANGXX ?= clang++
HAVE_CLANG   := $(shell command -v $(CLANG) 2>/dev/null)
HAVE_CLANGXX := $(shell command -v $(CLANGXX) 2>/dev/null)
WARN   := -Wall -Wextra -Wpedantic -Werror -Wshadow
# POSIX clock_gettime for wall-clock seconds in the solver reports (the
# header falls back to clock() where a host does not ask for POSIX).
POSIX  := -D_POSIX_C_SOURCE=200809L
SHARED ?= ../shared
SECONDS ?= 60
JOBS   ?= 2
B      := build

# A compiler the target needs, or stop saying which and how to get it.
need = $(if $(shell command -v $(firstword $(1)) 2>/dev/null),,$(error $(2)))
need_cc = $(call need,$(1),the compiler $(1) is not found: install it (apt-get install gcc g++ for the defaults) or name another with CC=... CXX=...)
TEST_HDRS := tests/wgtest.h $(wildcard tests/wgt_*.h) weingarten.h

TEST_SRCS := $(sort $(wildcard tests/test_*.c))
TEST_NAMES:= $(patsubst tests/%.c,%,$(TEST_SRCS))
EXAMPLE_SRCS := $(filter-out examples/wg.c examples/wg_%.c,$(wildcard examples/*.c))
EXAMPLES  := $(patsubst examples/%.c,$(B)/examples/%,$(EXAMPLE_SRCS))
EXAMPLE_CHECKS := $(patsubst examples/%.c,$(B)/examples-check/%.ok,$(EXAMPLE_SRCS))
EXAMPLE_NAMES := $(patsubst examples/%.c,%,$(EXAMPLE_SRCS))
EXAMPLE_RUNS := $(patsubst examples/%.c,$(B)/examples-run/%,$(EXAMPLE_SRCS))
WG_SRCS   := examples/wg.c $(wildcard examples/wg_*.c)
BENCH_SRCS:= $(sort $(wildcard tests/bench/bench_*.c))
BENCHES   := $(patsubst tests/bench/%.c,$(B)/bench/%,$(BENCH_SRCS))

# Build variants of the test programs: name, compiler, flags. The slow
# numerical cases run at full size in FULL_VARIANT only; the others run
# them smaller (WGT_QUICK, tests/wgtest.h). -g1: line tables only (the
# sanitizers' and gdb's backtraces keep file:line); full -g made the
# implementation's one translation unit take 29 s instead of 20 under asan.
V_gcc_CC     := $(CC)
V_gcc_FLAGS  := -std=c99 -O2 -g1
# The gcc variant's implementation object is also the libraries' (below):
# position-independent, wg_ names of default visibility, the rest hidden;
# no semantic interposition, so calls between wg_ functions inline as in
# a static build. One optimised compile of the header less per make test.
V_gcc_IMPL   := -fPIC -fvisibility=hidden -fno-semantic-interposition -DWG_SHARED_LIBRARY
V_gxx_CC     := $(CXX)
V_gxx_FLAGS  := -x c++ -std=c++11 -O2 -g1
V_asan_CC    := $(CC)
V_asan_FLAGS := -std=c99 -O1 -g1 -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
V_clang_CC   := $(CLANG)
V_clang_FLAGS:= -std=c99 -O2 -g1
V_clangxx_CC := $(CLANGXX)
V_clangxx_FLAGS := -x c++ -std=c++11 -O2 -g1
FULL_VARIANT := gcc
VARIANTS := gcc gxx asan
MISSING_VARIANTS :=
ifneq ($(HAVE_CLANG),)
VARIANTS += clang
else
MISSING_VARIANTS += clang: $(CLANG) not found (apt-get install clang adds it);
endif
ifneq ($(HAVE_CLANGXX),)
VARIANTS += clangxx
else
MISSING_VARIANTS += clangxx: $(CLANGXX) not found (apt-get install clang adds it);
endif
LINKFLAGS_asan := -fsanitize=address,undefined

.PHONY: all test test-build examples-expected check-tools demo bench fuzz clean check-static lib figures test-blender
all: $(B)/wg $(EXAMPLES)

# wg links the gcc variant's implementation object (the same compiler and
# -O2; its own is skipped through the header's inner guard), so that
# make test compiles the header optimised once less.
$(B)/wg: $(WG_SRCS) $(B)/gcc/impl.o weingarten.h
	$(call need_cc,$(CC))
	@mkdir -p $(B)
	$(CC) -std=c99 -O2 -DWEINGARTEN_IMPLEMENTATION_DONE $(POSIX) $(WARN) -o $@ examples/wg.c $(B)/gcc/impl.o -lm

$(B)/examples/%: examples/%.c weingarten.h
	$(call need_cc,$(CC))
	@mkdir -p $(B)/examples
	$(CC) -std=c99 -O2 $(POSIX) $(WARN) -o $@ $< -lm

# ---- tests ---------------------------------------------------------------
# One object with the implementation per variant; each test file includes
# only the declarations and links against it (two translation units).
define VARIANT_RULES
$(B)/$(1)/impl.o: tests/impl.c weingarten.h
	$$(call need_cc,$(V_$(1)_CC))
	@mkdir -p $(B)/$(1)
	$(V_$(1)_CC) $(V_$(1)_FLAGS) $(V_$(1)_IMPL) $(POSIX) $(WARN) -c -o $$@ tests/impl.c
$(B)/$(1)/%: tests/%.c $(B)/$(1)/impl.o $(TEST_HDRS)
	$(V_$(1)_CC) $(V_$(1)_FLAGS) $(POSIX) $(WARN) -c -o $$@.o $$<
	$(V_$(1)_CC) $(LINKFLAGS_$(1)) -o $$@ $$@.o $(B)/$(1)/impl.o -lm
endef
$(foreach v,$(VARIANTS),$(eval $(call VARIANT_RULES,$(v))))

TEST_BINS := $(foreach v,$(VARIANTS),$(addprefix $(B)/$(v)/,$(TEST_NAMES)))

# WEINGARTEN_STATIC: the implementation private to one file, as C and C++;
# WG_NO_STDIO (C and C++) and host allocator macros (WG_NO_SIMD is the
# portable object the examples run on, below). One target per
# program, so that they build in parallel with the rest; at -O0, as they
# check that the configurations compile and link (the variants compile
# the same code optimised, with every warning).
STATIC_BINS := $(addprefix $(B)/static/,static_c static_cxx no_stdio no_stdio_cxx host_alloc)
$(B)/static/static_c: tests/static_build.c weingarten.h
	@mkdir -p $(B)/static
	$(CC) -std=c99 -O0 $(WARN) -o $@ $< -lm
$(B)/static/static_cxx: tests/static_build.c weingarten.h
	@mkdir -p $(B)/static
	$(CXX) -x c++ -std=c++11 -O0 $(WARN) -o $@ $< -lm
$(B)/static/no_stdio: tests/config_build.c weingarten.h
	@mkdir -p $(B)/static
	$(CC) -std=c99 -O0 $(WARN) -DWG_NO_STDIO -o $@ $< -lm
$(B)/static/no_stdio_cxx: tests/config_build.c weingarten.h
	@mkdir -p $(B)/static
	$(CXX) -x c++ -std=c++11 -O0 $(WARN) -DWG_NO_STDIO -o $@ $< -lm
$(B)/static/host_alloc: tests/config_build.c weingarten.h
	@mkdir -p $(B)/static
	$(CC) -std=c99 -O0 $(WARN) -DCONFIG_HOST_ALLOCATOR -o $@ $< -lm

# The libraries for hosts (Python's ctypes, Blender, a plugin's build):
# build/libweingarten.so exports only the wg_ names (-fvisibility=hidden,
# WGDEF with WG_SHARED_LIBRARY) under the soname libweingarten.so.MAJOR
# (a link of that name beside it); build/libweingarten.a is the same code
# as a static archive. The version is the header's WG_VERSION_STRING.
LIB_VERSION := $(shell sed -n 's/^\#define WG_VERSION_STRING "\(.*\)"/\1/p' weingarten.h)
LIB_MAJOR   := $(firstword $(subst ., ,$(LIB_VERSION)))
lib: $(B)/libweingarten.so $(B)/libweingarten.a
# One object for both, the gcc variant's implementation (V_gcc_IMPL):
# position-independent, wg_ names of default visibility, everything else
# hidden (a static link sees them all the same).
$(B)/libweingarten.so: $(B)/gcc/impl.o
	$(CC) -shared -Wl,-soname,libweingarten.so.$(LIB_MAJOR) -o $@ $< -lm
	@ln -sf libweingarten.so $(B)/libweingarten.so.$(LIB_MAJOR)
$(B)/libweingarten.a: $(B)/gcc/impl.o
	rm -f $@ && ar rcs $@ $<

# The Python module's tests (run by tests/run.sh with each python3 found).
PY_TESTS := $(sort $(wildcard tests/python/test_*.py))

check-static: $(STATIC_BINS) $(B)/libweingarten.so $(B)/libweingarten.a
	$(CC) -std=c99 -O1 $(WARN) -o $(B)/static/lib_client_a tests/lib_client.c $(B)/libweingarten.a -lm
	$(CC) -std=c99 -O1 $(WARN) -o $(B)/static/lib_client_so tests/lib_client.c -L$(B) -lweingarten -Wl,-rpath,'$$ORIGIN/..' -lm
	$(B)/static/lib_client_a && $(B)/static/lib_client_so
	$(B)/static/static_c > $(B)/static/static_c.out
	$(B)/static/static_cxx > $(B)/static/static_cxx.out
	$(B)/static/no_stdio > /dev/null && $(B)/static/no_stdio_cxx > /dev/null && $(B)/static/host_alloc > /dev/null
	@if command -v nm > /dev/null; then \
	  n=$$(nm -D --defined-only $(B)/libweingarten.so | awk 'NF == 3 {print $$3}' | grep -c '^wg_'); \
	  bad=$$(nm -D --defined-only $(B)/libweingarten.so | awk 'NF == 3 {print $$3}' | grep -v '^wg_' | head -3); \
	  if [ -n "$$bad" ] || [ "$$n" -lt 50 ]; then echo "libweingarten.so exports $$n wg_ functions and: $$bad"; exit 1; fi; \
	  echo "libweingarten.so: $$n wg_ functions exported, nothing else"; \
	  bad=$$(nm --defined-only -g $(B)/libweingarten.a | awk 'NF == 3 {print $$3}' | grep -v '^wg_' | head -3); \
	  if [ -n "$$bad" ]; then echo "libweingarten.a defines global names other than wg_: $$bad"; exit 1; fi; \
	  so=$$(objdump -p $(B)/libweingarten.so 2>/dev/null | awk '$$1 == "SONAME" {print $$2}'); \
	  if [ -n "$$so" ] && [ "$$so" != "libweingarten.so.$(LIB_MAJOR)" ]; then echo "libweingarten.so: soname $$so"; exit 1; fi; \
	else echo "skip: nm not found (binutils): export list of libweingarten.so not checked"; fi

# Plain `make test` builds with -j$(JOBS); `make -jN test` keeps N.
test: check-tools
	@echo "make test: variants $(VARIANTS) (gcc and asan: $(CC), gxx: $(CXX)$(if $(HAVE_CLANG),$(comma) clang: $(CLANG))$(if $(HAVE_CLANGXX),$(comma) clangxx: $(CLANGXX))); full size in $(FULL_VARIANT), quick in the others"
	$(if $(MISSING_VARIANTS),@echo "make test: variants not built: $(MISSING_VARIANTS)")
	@$(MAKE) --no-print-directory $(if $(filter -j%,$(MAKEFLAGS)),,-j$(JOBS)) test-build
	@$(MAKE) --no-print-directory check-static
	@WG_SHARED=$(SHARED) B=$(B) VARIANTS="$(VARIANTS)" TESTS="$(TEST_NAMES)" \
	  PY_TESTS="$(PY_TESTS)" EXAMPLE_NAMES="$(EXAMPLE_NAMES)" FULL_VARIANT=$(FULL_VARIANT) MISSING_VARIANTS="$(MISSING_VARIANTS)" \
	  bash tests/run.sh

test-build: $(TEST_BINS) $(STATIC_BINS) $(B)/libweingarten.so $(B)/libweingarten.a $(B)/wg $(EXAMPLE_CHECKS) $(EXAMPLE_RUNS)

# make test checks that every example compiles, implementation included,
# without a warning, and runs each one (tests/examples.sh: its output
# against tests/examples/NAME.out). The runs link the example's own code
# (its implementation skipped through the header's inner guard) against
# one portable build of the implementation (WG_NO_SIMD: the same figures
# on every x86-64 CPU), so the six examples cost one -O2 build of the
# header, not six. `make examples-expected` rewrites the expected outputs.
$(B)/examples-check/%.ok: examples/%.c weingarten.h
	@mkdir -p $(B)/examples-check
	$(CC) -std=c99 -fsyntax-only $(POSIX) $(WARN) $< && touch $@
$(B)/portable/weingarten.o: tests/impl.c weingarten.h
	@mkdir -p $(B)/portable
	$(CC) -std=c99 -O2 -DWG_NO_SIMD $(POSIX) $(WARN) -c -o $@ $<
$(B)/examples-run/%: examples/%.c $(B)/portable/weingarten.o weingarten.h
	@mkdir -p $(B)/examples-run
	$(CC) -std=c99 -O2 -DWEINGARTEN_IMPLEMENTATION_DONE $(POSIX) $(WARN) -o $@ $< $(B)/portable/weingarten.o -lm
examples-expected: $(EXAMPLE_RUNS)
	@for e in $(EXAMPLE_NAMES); do B=$(B) bash tests/examples.sh --update $$e || exit 1; done

# The Blender add-on inside Blender, headless; its own summary line. Skips,
# saying so, without blender (.ci/run installs Debian's package first).
test-blender: $(B)/libweingarten.so
	@if command -v blender > /dev/null; then \
	  echo "make test-blender: $$(blender --version 2>/dev/null | head -n 1), log in $(B)/test-blender.log"; \
	  WG_SHARED=$(SHARED) B=$(B) blender -b --factory-startup -noaudio --python-exit-code 1 \
	    --python tests/blender/test_addon.py > $(B)/test-blender.log 2>&1; rc=$$?; \
	  grep -E '^(FAIL|skip:|note:|expected failure:|[0-9]+ passed)' $(B)/test-blender.log; \
	  if [ $$rc -ne 0 ]; then tail -n 20 $(B)/test-blender.log; fi; exit $$rc; \
	else \
	  echo "skip: blender not found (apt-get install blender): the add-on's tests did not run"; \
	  echo "0 passed, 0 failed, 1 skipped"; \
	fi

comma := ,
check-tools:
	$(call need,$(CC),make test needs a C compiler: CC=$(CC) not found (apt-get install gcc$(comma) or make CC=...))
	$(call need,$(CXX),make test needs a C++ compiler: CXX=$(CXX) not found (apt-get install g++$(comma) or make CXX=...))
	@command -v bash > /dev/null || { echo "make test needs bash (tests/run.sh)"; exit 1; }

# ---- demo, bench, figures ---------------------------------------------------
demo: $(B)/wg
	$(B)/wg demo --out out

# docs/figures/: the demo's pictures (panels by mold, zebra, histograms), the
# k1 and k2 isolines of a roof before and after its Weingarten design (the
# paper's Fig. 3 a), its molds, and the bent shapes of the isometry examples.
FIG := docs/figures
FIGTMP := $(B)/figures
figures: $(B)/wg $(B)/examples/weingarten_fig3 $(B)/examples/bend_sphere $(B)/examples/bend_revolution
	@mkdir -p $(FIG) $(FIGTMP)
	$(B)/wg demo --out $(FIGTMP)/demo > $(FIGTMP)/demo.txt
	cp $(FIGTMP)/demo/panels.png $(FIGTMP)/demo/zebra.png $(FIGTMP)/demo/gaps.png $(FIGTMP)/demo/kinks.png $(FIG)/
	$(B)/examples/weingarten_fig3 $(FIGTMP) > $(FIGTMP)/fig3.txt
	$(B)/wg render $(FIGTMP)/fig3_roof.obj --isolines k1,k2 --view -90,90 --size 900x900 -o $(FIG)/isolines_roof.png
	$(B)/wg render $(FIGTMP)/fig3_weingarten.obj --isolines k1,k2 --view -90,90 --size 900x900 -o $(FIG)/isolines_weingarten.png
	$(B)/wg render $(FIGTMP)/fig3_weingarten.obj --labels $(FIGTMP)/fig3_labels.csv --size 900x700 -o $(FIG)/fig3_molds.png
	$(B)/examples/bend_sphere $(FIGTMP) > $(FIGTMP)/bend_sphere.txt
	$(B)/examples/bend_revolution $(FIGTMP) > $(FIGTMP)/bend_revolution.txt
	@for f in $(FIGTMP)/sphere_*.obj $(FIGTMP)/revolution_*.obj; do \
	  n=$$(basename $$f .obj); echo "$(B)/wg render $$f --color K -o $(FIG)/bent_$$n.png"; \
	  $(B)/wg render $$f --color K --size 800x600 -o $(FIG)/bent_$$n.png || exit 1; done

bench: $(B)/wg $(BENCHES) $(B)/libweingarten.so
	@for b in $(BENCHES); do echo "== $$b"; WG_SHARED=$(SHARED) $$b || exit 1; done
	$(B)/wg bench iso
	@if command -v python3 > /dev/null; then echo "== tests/bench/bench_hosts.py"; B=$(B) python3 tests/bench/bench_hosts.py; \
	else echo "skip: python3 not found: bench_hosts (the Python module and Blender) not run"; fi
	@$(MAKE) --no-print-directory bench-cgal

# The curvature estimator beside CGAL's Monge_via_jet_fitting (accuracy on
# stretched grids, docs/curvature.md): C++, CGAL is header-only (Debian
# libcgal-dev) and needs Eigen for its SVD (libeigen3-dev). Only make bench
# builds it; the packages are installed with apt-get when missing; without
# them (no apt-get, not root, offline) it is skipped, saying so.
CGAL_HDR := /usr/include/CGAL/Monge_via_jet_fitting.h
EIGEN_DIR := /usr/include/eigen3
.PHONY: bench-cgal
bench-cgal:
	@if [ ! -f $(CGAL_HDR) ] || [ ! -d $(EIGEN_DIR) ]; then \
	  echo "bench: installing libcgal-dev libeigen3-dev (apt-get) for bench_curvature_cgal"; \
	  (apt-get install -y -qq libcgal-dev libeigen3-dev || \
	   (apt-get update -qq && apt-get install -y -qq libcgal-dev libeigen3-dev)) > /dev/null 2>&1; fi; \
	if [ -f $(CGAL_HDR) ] && [ -d $(EIGEN_DIR) ]; then \
	  $(MAKE) --no-print-directory $(B)/bench/bench_curvature_cgal && \
	  echo "== $(B)/bench/bench_curvature_cgal" && $(B)/bench/bench_curvature_cgal; \
	else echo "skip: bench_curvature_cgal: libcgal-dev and libeigen3-dev are not installed and apt-get could not install them"; fi

$(B)/bench/bench_curvature_cgal: tests/bench/bench_curvature_cgal.cpp tests/wgt_stretched.h weingarten.h
	$(call need_cc,$(CXX))
	@mkdir -p $(B)/bench
	$(CXX) -std=c++14 -O2 -DCGAL_EIGEN3_ENABLED -isystem $(EIGEN_DIR) $(POSIX) $(WARN) -o $@ $< -lm

$(B)/bench/%: tests/bench/%.c $(TEST_HDRS) tests/test_lm_nist.c
	$(call need_cc,$(CC))
	@mkdir -p $(B)/bench
	$(CC) -std=c99 -O2 -march=native $(POSIX) $(WARN) -o $@ $< -lm

# ---- fuzz -----------------------------------------------------------------
FUZZ_SRCS := $(wildcard tests/fuzz/fuzz_*.c)
FUZZ_TARGETS := $(patsubst tests/fuzz/%.c,%,$(FUZZ_SRCS))
fuzz:
	@command -v $(CLANG) > /dev/null || { echo "make fuzz needs clang: installing it (apt-get install clang)"; \
	  (apt-get update -qq && apt-get install -y -qq clang) > /dev/null || exit 1; }
	@if ! printf 'int LLVMFuzzerTestOneInput(const char*d,unsigned long n){(void)d;(void)n;return 0;}' | \
	    $(CLANG) -fsanitize=fuzzer -x c - -o /dev/null 2>/dev/null; then \
	  v=$$($(CLANG) -dumpversion | cut -d. -f1); \
	  echo "make fuzz needs clang's fuzzer runtime: installing it (apt-get install libclang-rt-$$v-dev)"; \
	  (apt-get update -qq && apt-get install -y -qq libclang-rt-$$v-dev) > /dev/null || exit 1; fi
	@mkdir -p $(B)/fuzz
	@for t in $(FUZZ_TARGETS); do \
	  $(CLANG) -std=c99 -O1 -g -fsanitize=fuzzer,address,undefined $(WARN) \
	    -o $(B)/fuzz/$$t tests/fuzz/$$t.c -lm || exit 1; \
	  mkdir -p $(B)/fuzz/corpus_$$t; cp tests/fuzz/corpus/$$t/* $(B)/fuzz/corpus_$$t/ 2>/dev/null; \
	  $(B)/fuzz/$$t -max_total_time=$(SECONDS) -max_len=4096 $(B)/fuzz/corpus_$$t || exit 1; \
	done

clean:
	rm -rf $(B) out
